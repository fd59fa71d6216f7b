// Speed of the GIST descriptor and of keyframe retrieval (engine/vision).
//
//   BM_Gist/<image_size>/<boundary>: GistExtractor::Compute of one 640 x 480
//     RGB image (resize, pre-filter, 3 DFTs, 60 filtered inverses, tile
//     means), at the default 64 px with 8 px of padding (an 80-point DFT),
//     and at 64 / 16 (96) and 128 / 16 (160).
//   BM_TopN/<keyframes>, BM_TopNExact/<keyframes>: the 10 nearest of 1 000
//     or 10 000 random 960-value descriptors, by the two-pass TopN (7-bit
//     first pass, exact re-rank) and by the single exact pass it is tested
//     against.
//
// Medians: --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <vector>

#include <benchmark/benchmark.h>

#include "engine/core/rng.h"
#include "engine/vision/gist.h"
#include "engine/vision/gist_index.h"
#include "tests/vision/gist_images.h"

namespace locstudio {
namespace {

void BM_Gist(benchmark::State& state) {
  GistConfig config;
  config.image_size_px = static_cast<int>(state.range(0));
  config.boundary_px = static_cast<int>(state.range(1));
  const GistExtractor extractor = GistExtractor::Create(config).value();
  const Image image = testing::SceneImage(640, 480, 7);
  for (auto _ : state) {
    Expected<GistDescriptor> gist = extractor.Compute(image);
    benchmark::DoNotOptimize(gist.value().values.data());
  }
}
BENCHMARK(BM_Gist)->Args({64, 8})->Args({64, 16})->Args({128, 16})->Unit(benchmark::kMillisecond);

GistIndex RandomIndex(int keyframes, Rng& rng) {
  GistIndex index(kGistSize);
  index.Reserve(keyframes);
  std::vector<float> descriptor(kGistSize);
  for (int k = 0; k < keyframes; ++k) {
    for (float& value : descriptor) value = static_cast<float>(rng.Uniform(0.0, 0.3));
    (void)index.Add(descriptor, k);
  }
  return index;
}

std::vector<float> RandomQuery(Rng& rng) {
  std::vector<float> query(kGistSize);
  for (float& value : query) value = static_cast<float>(rng.Uniform(0.0, 0.3));
  return query;
}

void BM_TopN(benchmark::State& state) {
  Rng rng(3);
  const GistIndex index = RandomIndex(static_cast<int>(state.range(0)), rng);
  const std::vector<float> query = RandomQuery(rng);
  for (auto _ : state) benchmark::DoNotOptimize(index.TopN(query, 10).value().data());
  state.counters["fast_path"] = GistIndex::HasFastPath() ? 1 : 0;
}
BENCHMARK(BM_TopN)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);

void BM_TopNExact(benchmark::State& state) {
  Rng rng(3);
  const GistIndex index = RandomIndex(static_cast<int>(state.range(0)), rng);
  const std::vector<float> query = RandomQuery(rng);
  for (auto _ : state) benchmark::DoNotOptimize(index.TopNExact(query, 10).value().data());
}
BENCHMARK(BM_TopNExact)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace locstudio

BENCHMARK_MAIN();
