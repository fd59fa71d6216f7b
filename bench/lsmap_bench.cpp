// Speed of the .lsmap file (maps/lsmap_file.h) on a map of 2 000 keyframes.
//
//   BM_LsmapSave/<keyframes>: WriteLsmap over an existing file (one
//     transaction, the fsync of the temporary and the rename included).
//   BM_LsmapOpen/<keyframes>: ReadLsmap of the whole map (header check,
//     quick_check of every page, every row's CRC, blobs unpacked; images
//     stay PNG bytes).
//   BM_LsmapInfo/<keyframes>: ReadLsmapInfo (counts and provenance only).
//
// Each keyframe holds the same 640 x 480 RGB PNG of a synthetic textured
// scene (smooth shading, edges and sensor noise, so that it compresses as a
// camera frame does) and a 16-bit depth PNG of sloped planes with noise,
// encoded once; plus a GIST, 500 ORB keypoints with descriptors and 3-D
// points for 70 % of them. The file's size is the `file_bytes` counter.
// The file lives in $TMPDIR (the page cache makes the open a memory read
// after the save) and is removed at exit.
//
// Medians: --benchmark_repetitions=3 --benchmark_report_aggregates_only=true

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include <benchmark/benchmark.h>

#include "engine/core/rng.h"
#include "maps/lsmap_file.h"
#include "tests/maps/lsmap_test_maps.h"

namespace locstudio {
namespace {

std::string TexturedRgbPng(Rng& rng) {
  Image im;
  im.width = 640;
  im.height = 480;
  im.channels = 3;
  im.data.resize(640 * 480 * 3);
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) {
      const double wall = x < 220 ? 150.0 : (x < 470 ? 95.0 + 0.1 * y : 180.0 - 0.05 * x);
      const double texture = 18.0 * std::sin(0.21 * x + 0.05 * y) * std::sin(0.13 * y);
      for (int c = 0; c < 3; ++c) {
        const double v = wall * (0.8 + 0.15 * c) + texture + rng.Gaussian(0.0, 4.0);
        im.data[(static_cast<std::size_t>(y) * 640 + x) * 3 + c] = static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0));
      }
    }
  }
  return EncodePng(im).value();
}

std::string DepthPng(Rng& rng) {
  Image im;
  im.width = 640;
  im.height = 480;
  im.channels = 1;
  im.type = PixelType::kU16;
  im.data.resize(640 * 480 * 2);
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) {
      const double metres = y > 300 ? 1.5 + 2.0 * (480 - y) / 180.0 : (x < 220 ? 2.0 + 0.004 * x : 5.0);
      const double raw = metres * 5000.0 + rng.Gaussian(0.0, 3.0 * metres * metres);
      const auto v = static_cast<std::uint16_t>(x % 97 == 0 ? 0 : std::clamp(raw, 0.0, 65535.0));
      im.data[(static_cast<std::size_t>(y) * 640 + x) * 2] = static_cast<std::uint8_t>(v & 0xff);
      im.data[(static_cast<std::size_t>(y) * 640 + x) * 2 + 1] = static_cast<std::uint8_t>(v >> 8);
    }
  }
  return EncodePng(im).value();
}

const HybridMap& BenchMap(int keyframes) {
  static std::map<int, HybridMap> maps;
  auto it = maps.find(keyframes);
  if (it != maps.end()) return it->second;
  Rng rng(42);
  HybridMap map = testing::SyntheticHybridMap(1, 0);
  const std::string rgb = TexturedRgbPng(rng);
  const std::string depth = DepthPng(rng);
  for (int i = 0; i < keyframes; ++i) {
    Keyframe k = testing::SyntheticKeyframe(rng, i, rgb, depth);
    k.keypoints.resize(500, k.keypoints.empty() ? OrbKeypoint{} : k.keypoints.front());
    k.descriptors.resize(500);
    k.points_map.resize(500);
    for (std::size_t j = 0; j < 500; ++j) {
      if (j % 10 < 7) k.points_map[j] = Eigen::Vector3d(0.01 * j, 0.02 * i, 1.0);
    }
    map.keyframes.push_back(std::move(k));
  }
  return maps.emplace(keyframes, std::move(map)).first->second;
}

std::string BenchPath(int keyframes) {
  return (std::filesystem::temp_directory_path() /
          ("locstudio-bench-" + std::to_string(::getpid()) + "-" + std::to_string(keyframes) + ".lsmap"))
      .string();
}

void SetFileBytes(benchmark::State& state, const std::string& path) {
  state.counters["file_bytes"] = static_cast<double>(std::filesystem::file_size(path));
  const Keyframe& k = BenchMap(static_cast<int>(state.range(0))).keyframes.front();
  state.counters["rgb_png_bytes"] = static_cast<double>(k.rgb_png.size());
  state.counters["depth_png_bytes"] = static_cast<double>(k.depth_png.size());
}

void BM_LsmapSave(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const HybridMap& map = BenchMap(n);
  const std::string path = BenchPath(n);
  for (auto _ : state) {
    const Status s = WriteLsmap(path, map);
    if (!s.ok()) state.SkipWithError(s.ToString().c_str());
  }
  SetFileBytes(state, path);
}

void BM_LsmapOpen(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::string path = BenchPath(n);
  if (!std::filesystem::exists(path) && !WriteLsmap(path, BenchMap(n)).ok()) state.SkipWithError("save failed");
  for (auto _ : state) {
    const Expected<HybridMap> map = ReadLsmap(path);
    if (!map.ok()) state.SkipWithError(map.status().ToString().c_str());
    benchmark::DoNotOptimize(map.ok());
  }
  SetFileBytes(state, path);
}

void BM_LsmapInfo(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::string path = BenchPath(n);
  if (!std::filesystem::exists(path) && !WriteLsmap(path, BenchMap(n)).ok()) state.SkipWithError("save failed");
  for (auto _ : state) {
    const Expected<LsmapInfo> info = ReadLsmapInfo(path);
    if (!info.ok()) state.SkipWithError(info.status().ToString().c_str());
    benchmark::DoNotOptimize(info.ok());
  }
  SetFileBytes(state, path);
}

BENCHMARK(BM_LsmapSave)->Arg(2000)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_LsmapOpen)->Arg(2000)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_LsmapInfo)->Arg(2000)->Iterations(20)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace locstudio

// The benchmarks share one file per size; it goes when they are done, whichever ran.
int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::error_code ec;
  std::filesystem::remove(locstudio::BenchPath(2000), ec);
  return 0;
}
