// The map-change layer (engine/mapping/map_change.h) over the dynamic
// corridor's first 30 s (300 scans of 360 beams, 14 people walking) against
// its rasterized walls, at the ground truth's poses: the whole-log pass the
// report and the studio's "map changes" layer make.

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "engine/io/format.h"
#include "engine/mapping/map_change.h"
#include "engine/sim/simulator.h"

namespace locstudio {
namespace {

std::string ScenarioPath() {
  const char* env = std::getenv("LOCSTUDIO_SOURCE_DIR");
  const std::filesystem::path root = env != nullptr && *env != '\0' ? env : LOCSTUDIO_MAP_CHANGE_BENCH_SOURCE_DIR;
  return (root / "projects/dynamic-corridor/scenario.yaml").string();
}

void BM_MapChangeDynamicCorridor30s(benchmark::State& state) {
  auto sc = LoadScenarioFile(ScenarioPath());
  if (!sc.ok()) {
    state.SkipWithError(sc.status().ToString().c_str());
    return;
  }
  sc->settings.duration_s = 30.0;
  sc->camera.enabled = false;
  const auto sim = Simulate(*sc);
  if (!sim.ok()) {
    state.SkipWithError(sim.status().ToString().c_str());
    return;
  }
  const Trajectory gt = GroundTruthTrajectory(sim->log);
  std::size_t scans = 0, changed = 0;
  for (auto _ : state) {
    auto change = DetectMapChanges(*StreamOf(sim->log), sim->world_grid, gt, MapChangeConfig{});
    if (!change.ok()) state.SkipWithError(change.status().ToString().c_str());
    scans = change.ok() ? change->scans : 0;
    changed = change.ok() ? change->cells.size() : 0;
    benchmark::DoNotOptimize(changed);
  }
  state.counters["scans_per_s"] =
      benchmark::Counter(static_cast<double>(scans), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["changed_cells"] = static_cast<double>(changed);
}

}  // namespace
}  // namespace locstudio

BENCHMARK(locstudio::BM_MapChangeDynamicCorridor30s)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
