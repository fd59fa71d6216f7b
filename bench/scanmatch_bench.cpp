// Speed of the LiDAR odometry and the grid mapper.
//
//   BM_ScanMatch/<beams>: one scan matched against a 30-scan submap
//     (correlative search + refinement), 180 or 360 beams.
//   BM_LidarOdometryRun/<beams>: AddScan over a whole synthetic run (match,
//     motion filter, submap insertion and match-grid rebuilds); s_per_scan.
//   BM_BuildGridMap/synthetic, BM_BuildGridMapIntel: BuildGridMap of a log
//     (intel: carmen/intel-corrected.log.gz at 0.05 m, skipped without data).
//
// Medians: --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include "engine/io/carmen_log.h"
#include "engine/io/format.h"
#include "engine/mapping/grid_mapper.h"
#include "engine/pipeline/lidar_odom_localizer.h"
#include "engine/pipeline/runner.h"
#include "engine/scanmatch/scan_points.h"
#include "tests/scanmatch/odometry_scenes.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

testing::OdometryScene Scene(int beams) {
  testing::OdometryScene scene = testing::OfficeScene();
  scene.sim.beams = beams;
  scene.sim.fov_rad = beams == 180 ? M_PI : 2.0 * M_PI;  // a SICK's half circle, or a full turn
  scene.sim.max_range_m = 15.0;
  return scene;
}

void BM_ScanMatch(benchmark::State& state) {
  const int beams = static_cast<int>(state.range(0));
  const testing::OdometryScene scene = Scene(beams);
  Rng rng(1);
  LidarOdometryConfig config;
  LidarOdometry lo(config);
  lo.Reset(scene.path.front());
  for (std::size_t k = 0; k < 30; ++k) {
    lo.AddScan(testing::SimulateScan(scene.world, scene.path[k], scene.sim, &rng), std::nullopt);
  }
  MatchGridParams mp = config.match;
  mp.padding_cells = 2 * CorrelativeWindowCells(config.search, config.submap.resolution_m);
  MatchGrid grid;
  grid.Build(*lo.matching_submap(), mp);
  const Pose2 truth = scene.path[31];
  std::vector<Eigen::Vector2d> points;
  ScanToPoints(testing::SimulateScan(scene.world, truth, scene.sim, &rng), config.max_range_m, &points);
  const Pose2 predicted = truth * Pose2(0.05, 0.03, 0.02);
  CorrelativeScanMatcher matcher;
  for (auto _ : state) {
    const CorrelativeMatch m = matcher.Match(grid, points, predicted, config.search);
    const PoseRefineResult r = RefinePose(grid, points, m.T_map_base, predicted, config.refine);
    benchmark::DoNotOptimize(r.T_map_base);
  }
  state.counters["points"] = static_cast<double>(points.size());
}
BENCHMARK(BM_ScanMatch)->Arg(180)->Arg(360)->Unit(benchmark::kMillisecond);

void BM_LidarOdometryRun(benchmark::State& state) {
  const testing::OdometryScene scene = Scene(static_cast<int>(state.range(0)));
  testing::OdometryNoise noise;
  noise.scale_sigma = 0.05;
  noise.yaw_sigma_rad = 0.005;
  const SensorLog log = testing::SceneLog(scene, noise, 2);
  std::size_t scans = 0;
  for (auto _ : state) {
    const auto results = testing::RunOdometry(scene, log, LidarOdometryConfig{}, true);
    scans = results.size();
    benchmark::DoNotOptimize(results.back().T_map_base);
  }
  // CPU seconds per scan (printed with an SI prefix: 1.2m = 1.2 ms).
  state.counters["s_per_scan"] = benchmark::Counter(
      static_cast<double>(scans), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["scans"] = static_cast<double>(scans);
}
BENCHMARK(BM_LidarOdometryRun)->Arg(180)->Arg(360)->Unit(benchmark::kMillisecond);

void BM_BuildGridMap(benchmark::State& state) {
  const testing::OdometryScene scene = Scene(360);
  const SensorLog log = testing::SceneLog(scene, testing::OdometryNoise{}, 3);
  const Trajectory truth = GroundTruthTrajectory(log);
  for (auto _ : state) {
    auto r = BuildGridMap(log, truth, GridMapperConfig{});
    benchmark::DoNotOptimize(r.ok());
  }
  state.counters["scans"] = static_cast<double>(truth.size());
}
BENCHMARK(BM_BuildGridMap)->Unit(benchmark::kMillisecond);

void BM_BuildGridMapIntel(benchmark::State& state) {
  std::string why;
  if (!testing::DataAvailable("carmen/intel-corrected.log.gz", &why)) {
    state.SkipWithError(why.c_str());
    return;
  }
  auto log = ReadCarmenLog(testing::DataPath("carmen/intel-corrected.log.gz").string());
  if (!log.ok()) {
    state.SkipWithError(log.status().ToString().c_str());
    return;
  }
  const Trajectory corrected = GroundTruthTrajectory(*log);
  for (auto _ : state) {
    auto r = BuildGridMap(*log, corrected, GridMapperConfig{});
    benchmark::DoNotOptimize(r.ok());
  }
  state.counters["scans"] = static_cast<double>(log->Count(SensorKind::kLaserScan));
}
BENCHMARK(BM_BuildGridMapIntel)->Unit(benchmark::kMillisecond);

// LiDAR odometry over the whole intel log (default parameters).
void BM_LidarOdometryIntel(benchmark::State& state) {
  std::string why;
  if (!testing::DataAvailable("carmen/intel-corrected.log.gz", &why)) {
    state.SkipWithError(why.c_str());
    return;
  }
  auto log = ReadCarmenLog(testing::DataPath("carmen/intel-corrected.log.gz").string());
  if (!log.ok()) {
    state.SkipWithError(log.status().ToString().c_str());
    return;
  }
  const Trajectory corrected = GroundTruthTrajectory(*log);
  const LidarOdomPipelineConfig config;
  for (auto _ : state) {
    LidarOdomLocalizer localizer(config);
    auto run = RunLocalizer(*log, localizer, InitialPose::At(corrected[0].pose.ToPose2()));
    benchmark::DoNotOptimize(run.ok());
  }
  state.counters["s_per_scan"] =
      benchmark::Counter(static_cast<double>(corrected.size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_LidarOdometryIntel)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace locstudio

BENCHMARK_MAIN();
