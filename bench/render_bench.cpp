// Offscreen rendering speed on llvmpipe: a 2048 x 2048 report image of a
// 4000 x 4000-cell map with 5 trajectories of 10 000 poses each.
//   BM_RenderFrame/<msaa>: Render + read back, grid already uploaded (the
//     batch tool's per-image cost with a kept context, and the GUI's frame).
//   BM_RenderToImageCold: context + renderer + grid upload + render + read
//     back (RenderToImage from scratch).
// Wall-clock time: llvmpipe rasterizes on its own threads (LP_NUM_THREADS).
// The counter proc_cpu_ms is the CPU time of all the process's threads per
// iteration: the work, independent of what else loads the machine.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <ctime>

#include "engine/core/check.h"
#include "engine/io/image_io.h"
#include "bench/large_grid.h"
#include "engine/render/offscreen_context.h"
#include "engine/render/render_to_image.h"
#include "engine/render/renderer.h"

namespace locstudio {
namespace {

constexpr int kSide = 2048;

using bench::LargeGrid;

RenderScene LargeScene() {
  RenderScene s;
  s.grid = &LargeGrid();
  s.title = "4000 x 4000 cells, 5 x 10 000 poses";
  for (int k = 0; k < 5; ++k) {
    RenderScene::TrajectoryLayer t;
    t.name = "run " + std::to_string(k + 1);
    t.color = PaletteColor(static_cast<std::size_t>(k));
    for (int i = 0; i < 10000; ++i) {
      const double u = 2.0 * M_PI * i / 10000.0;
      t.points.emplace_back(100.0 + (70.0 - 8.0 * k) * std::cos(u) + 3.0 * std::sin(37.0 * u + k),
                            100.0 + (60.0 - 6.0 * k) * std::sin(2.0 * u) + 3.0 * std::cos(23.0 * u + k));
    }
    s.trajectories.push_back(std::move(t));
  }
  s.view_2d = FitView2D(s, kSide, kSide);
  return s;
}

double ProcCpuMsPerIteration(std::clock_t c0, const benchmark::State& state) {
  return 1000.0 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC /
         static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations()));
}

// With LOCSTUDIO_BENCH_PNG_DIR set, the last frame goes there for a look.
void SavePng(const std::string& dir, const Image& image) {
  const Status s = WritePng(dir + "/render_bench_2048.png", image);
  LS_CHECK(s.ok()) << s.ToString();
}

void BM_RenderFrame(benchmark::State& state) {
  auto ctx = OffscreenContext::Create(kSide, kSide);
  LS_CHECK(ctx.ok()) << ctx.status().ToString();
  RendererOptions options;
  options.msaa_samples = static_cast<int>(state.range(0));
  auto renderer = Renderer::Create(OffscreenContext::GetProcFn(), options);
  LS_CHECK(renderer.ok()) << renderer.status().ToString();
  const RenderScene scene = LargeScene();
  for (int warm = 0; warm < 2; ++warm) {  // grid upload, llvmpipe's shader variants
    LS_CHECK((*renderer)->Render(scene, kSide, kSide).ok());
    LS_CHECK((*ctx)->ReadPixels().ok());
  }
  const std::clock_t c0 = std::clock();
  for (auto _ : state) {
    LS_CHECK((*renderer)->Render(scene, kSide, kSide).ok());
    auto image = (*ctx)->ReadPixels();
    benchmark::DoNotOptimize(image.value().data.data());
  }
  state.counters["proc_cpu_ms"] = ProcCpuMsPerIteration(c0, state);
  if (const char* out = std::getenv("LOCSTUDIO_BENCH_PNG_DIR")) SavePng(out, (*ctx)->ReadPixels().value());
}
BENCHMARK(BM_RenderFrame)->Arg(0)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(4)->Repetitions(5);

void BM_RenderToImageCold(benchmark::State& state) {
  const RenderScene scene = LargeScene();
  const std::clock_t c0 = std::clock();
  for (auto _ : state) {
    auto image = RenderToImage(scene, kSide, kSide);
    LS_CHECK(image.ok()) << image.status().ToString();
    benchmark::DoNotOptimize(image.value().data.data());
  }
  state.counters["proc_cpu_ms"] = ProcCpuMsPerIteration(c0, state);
}
BENCHMARK(BM_RenderToImageCold)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1)->Repetitions(5);

}  // namespace
}  // namespace locstudio

BENCHMARK_MAIN();
