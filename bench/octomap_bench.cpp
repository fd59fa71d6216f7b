// Speed of the hybrid map's OctoMap build (engine/mapping/octomap_builder.h):
// the depth images of a 20 s static-corridor drive (RGB-D 640 x 480, 30 Hz,
// every 10th frame inserted: 60 images, the density of a keyframe library
// every ~0.3 m), at ground-truth poses. Arguments: resolution in cm, pixel
// stride, PCL voxel filter on (1) or off (0). Counters: images_per_s, the
// occupied voxels and points inserted per image. The simulation runs once,
// outside the timing. BM_ReadOctomapVoxels: reading the result back.

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>

#include "engine/io/format.h"
#include "engine/mapping/octomap_builder.h"
#include "engine/sim/simulator.h"
#include "maps/octomap_voxels.h"

namespace locstudio {
namespace {

struct Drive {
  std::shared_ptr<const LogSource> log;
  Trajectory gt;
};

const Drive& StaticCorridor20s() {
  static const Drive drive = [] {
    const char* env = std::getenv("LOCSTUDIO_SOURCE_DIR");
    const std::filesystem::path root = env != nullptr && *env != '\0' ? env : LOCSTUDIO_OCTOMAP_BENCH_SOURCE_DIR;
    auto sc = LoadScenarioFile((root / "projects" / "static-corridor" / "scenario.yaml").string());
    if (!sc.ok()) {
      std::fprintf(stderr, "%s\n", sc.status().ToString().c_str());
      std::exit(1);
    }
    sc->settings.duration_s = 20.0;
    auto r = Simulate(*sc);
    if (!r.ok()) {
      std::fprintf(stderr, "%s\n", r.status().ToString().c_str());
      std::exit(1);
    }
    Drive d;
    d.gt = GroundTruthTrajectory(r->log);
    d.log = InMemoryLogSource(std::make_shared<const SensorLog>(std::move(r->log)));
    return d;
  }();
  return drive;
}

void BM_OctomapStaticCorridor20s(benchmark::State& state) {
  const Drive& drive = StaticCorridor20s();
  OctomapConfig config;
  config.source = "frames";
  config.frame_stride = 10;
  config.resolution_m = static_cast<double>(state.range(0)) / 100.0;
  config.filter_leaf_m = state.range(2) != 0 ? config.resolution_m : 0.0;
  config.pixel_stride = static_cast<int>(state.range(1));
  OctomapResult last;
  for (auto _ : state) {
    auto r = BuildOctomap(*drive.log, drive.gt, config);
    if (!r.ok()) {
      state.SkipWithError(r.status().ToString().c_str());
      return;
    }
    last = std::move(*r);
    benchmark::DoNotOptimize(last.bt.data());
  }
  state.counters["images_per_s"] =
      benchmark::Counter(static_cast<double>(last.images), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["images"] = static_cast<double>(last.images);
  state.counters["points_per_image"] = static_cast<double>(last.points_inserted) / static_cast<double>(last.images);
  state.counters["occupied_voxels"] = static_cast<double>(last.occupied_leaves);
  state.counters["bt_bytes"] = static_cast<double>(last.bt.size());
}
// The defaults (5 cm, stride 4, filter on), then each changed alone.
BENCHMARK(BM_OctomapStaticCorridor20s)
    ->Args({5, 4, 1})
    ->Args({10, 4, 1})
    ->Args({5, 2, 1})
    ->Args({5, 8, 1})
    ->Args({5, 4, 0})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// Reading the .bt bytes of that OctoMap (at the defaults) into its occupied
// voxels (maps/octomap_voxels.h), as the 3-D view and the report do.
void BM_ReadOctomapVoxels(benchmark::State& state) {
  const Drive& drive = StaticCorridor20s();
  OctomapConfig config;
  config.source = "frames";
  config.frame_stride = 10;
  auto built = BuildOctomap(*drive.log, drive.gt, config);
  if (!built.ok()) {
    state.SkipWithError(built.status().ToString().c_str());
    return;
  }
  std::size_t voxels = 0;
  for (auto _ : state) {
    auto v = ReadOctomapVoxels(built->bt);
    if (!v.ok()) {
      state.SkipWithError(v.status().ToString().c_str());
      return;
    }
    voxels = v->occupied.size();
    benchmark::DoNotOptimize(v->occupied.data());
  }
  state.counters["voxels"] = static_cast<double>(voxels);
  state.counters["voxels_per_s"] =
      benchmark::Counter(static_cast<double>(voxels), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ReadOctomapVoxels)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace locstudio

BENCHMARK_MAIN();
