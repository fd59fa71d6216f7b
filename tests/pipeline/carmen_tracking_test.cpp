// The MCL family on real CARMEN logs. The map is built from the corrected
// poses, the filters run on the raw odometry increments, and the trajectory
// is evaluated against the corrected poses (no alignment).
// - Tracking from the first corrected pose with projects/carmen/params.yaml.
// - Global localization from a uniform cloud over the free space with
//   projects/carmen/global.yaml, over 10 seeds.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <cstdlib>
#include <memory>
#include <string>

#include "engine/core/config_io.h"
#include "engine/eval/evaluation.h"
#include "engine/eval/odometry_check.h"
#include "engine/io/format.h"
#include "engine/mapping/grid_mapper.h"
#include "engine/pipeline/default_registry.h"
#include "engine/pipeline/runner.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

struct LoadedLog {
  SensorLog log;
  Trajectory gt;
  std::shared_ptr<const OccupancyGrid> map;
};

// Loads a log and builds its map once per test binary run.
const LoadedLog& Load(const std::string& rel) {
  static std::map<std::string, std::unique_ptr<LoadedLog>> cache;
  auto& slot = cache[rel];
  if (!slot) {
    slot = std::make_unique<LoadedLog>();
    auto log = LoadSensorLog(testing::DataPath(rel));
    EXPECT_TRUE(log.ok()) << log.status().ToString();
    if (!log.ok()) return *slot;
    slot->log = std::move(log).value();
    slot->gt = GroundTruthTrajectory(slot->log);
    auto map = BuildGridMap(slot->log, slot->gt, GridMapperConfig{});
    EXPECT_TRUE(map.ok()) << map.status().ToString();
    if (map.ok()) slot->map = std::make_shared<const OccupancyGrid>(std::move(map->grid));
  }
  return *slot;
}

Expected<RunResult> RunWithParams(const LoadedLog& data, const std::string& pipeline, const std::string& params_file,
                                  const InitialPose& initial, std::uint64_t seed) {
  const LocalizerRegistry registry = MakeDefaultRegistry();
  LS_ASSIGN_OR_RETURN(auto factory, registry.MakeFactory(pipeline));
  std::vector<ConfigView> views = factory->Parameters();
  const char* source_dir = std::getenv("LOCSTUDIO_SOURCE_DIR");  // set by locstudio_add_test
  if (source_dir == nullptr) return InvalidArgument("LOCSTUDIO_SOURCE_DIR is not set");
  LS_RETURN_IF_ERROR(LoadConfigYamlFile(std::string(source_dir) + "/projects/carmen/" + params_file, views,
                                        /*allow_unknown_sections=*/true));
  LS_ASSIGN_OR_RETURN(auto localizer, factory->Create(data.map, seed));
  return RunLocalizer(data.log, *localizer, initial);
}

struct Case {
  const char* log;
  const char* pipeline;
  double max_rmse_m;
  double max_rmse_deg;
  const char* params = "params.yaml";  // in projects/carmen
};

class CarmenTrackingTest : public ::testing::TestWithParam<Case> {};

TEST_P(CarmenTrackingTest, TracksTheWholeLogAgainstTheCorrectedPoses) {
  const Case c = GetParam();
  LS_REQUIRE_DATA(c.log);
  const LoadedLog& data = Load(c.log);
  ASSERT_GT(data.gt.size(), 100u);
  ASSERT_TRUE(data.map);
  const Trajectory& gt = data.gt;
  auto run = RunWithParams(data, c.pipeline, c.params, InitialPose::At(gt[0].pose.ToPose2(), gt[0].stamp), 1);
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  ASSERT_EQ(run->trajectory.size(), gt.size());  // an estimate at every scan

  EvaluationConfig eval;
  eval.align = "none";
  auto result = Evaluate(gt, run->trajectory, eval);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  const double rmse_m = result->ate.translation_m.rmse;
  const double rmse_deg = result->ate.rotation_deg.rmse;
  std::printf("%s %s (%s): ATE %.3f m, %.2f deg over %zu poses (max %.3f m); %.2f s CPU, median update %.3f ms\n",
              c.log, c.pipeline, c.params, rmse_m, rmse_deg, result->ate.pairs, result->ate.translation_m.max,
              run->timings.cpu_s, run->timings.update_median_ms);
  EXPECT_LT(rmse_m, c.max_rmse_m);
  EXPECT_LT(rmse_deg, c.max_rmse_deg);
}

std::string CaseName(const Case& c) {
  std::string name = c.log;
  name = name.substr(name.find('/') + 1);
  name = name.substr(0, name.find('-')) + "_" + c.pipeline;
  if (std::string(c.params) != "params.yaml") name += "_lidar_odom";
  return name;
}

// Bounds sit about 30 % above the figures measured with seed 1.
INSTANTIATE_TEST_SUITE_P(
    Logs, CarmenTrackingTest,
    ::testing::Values(Case{"carmen/intel-corrected.log.gz", "mcl", 0.08, 1.2},
                      Case{"carmen/intel-corrected.log.gz", "amcl", 0.08, 1.2},
                      Case{"carmen/intel-corrected.log.gz", "emcl2", 0.18, 4.2},
                      Case{"carmen/aces-corrected.log.gz", "mcl", 0.11, 0.7},
                      Case{"carmen/aces-corrected.log.gz", "amcl", 0.12, 0.7},
                      Case{"carmen/aces-corrected.log.gz", "emcl2", 0.2, 1.7},
                      // All three leave the reference for about 40 s (303-342 s)
                      // and rejoin it after: the robot reverses 3.3 m there while
                      // the raw odometry reports forward motion (see
                      // Freiburg079OdometryReportsReversingAsForwardMotion).
                      Case{"carmen/freiburg-079-corrected.log.gz", "mcl", 0.9, 13.0},
                      Case{"carmen/freiburg-079-corrected.log.gz", "amcl", 1.0, 15.0},
                      Case{"carmen/freiburg-079-corrected.log.gz", "emcl2", 0.9, 15.0},
                      // Moved by LiDAR odometry (params_lidar_odom.yaml), all three
                      // track freiburg-079 too, and MCL and AMCL reach 0.05 m on intel.
                      Case{"carmen/intel-corrected.log.gz", "mcl", 0.055, 0.85, "params_lidar_odom.yaml"},
                      Case{"carmen/intel-corrected.log.gz", "amcl", 0.056, 0.9, "params_lidar_odom.yaml"},
                      Case{"carmen/intel-corrected.log.gz", "emcl2", 0.12, 1.3, "params_lidar_odom.yaml"},
                      Case{"carmen/aces-corrected.log.gz", "mcl", 0.095, 0.6, "params_lidar_odom.yaml"},
                      Case{"carmen/aces-corrected.log.gz", "amcl", 0.1, 0.65, "params_lidar_odom.yaml"},
                      Case{"carmen/aces-corrected.log.gz", "emcl2", 0.33, 0.8, "params_lidar_odom.yaml"},
                      Case{"carmen/freiburg-079-corrected.log.gz", "mcl", 0.12, 1.4, "params_lidar_odom.yaml"},
                      Case{"carmen/freiburg-079-corrected.log.gz", "amcl", 0.12, 1.4, "params_lidar_odom.yaml"},
                      Case{"carmen/freiburg-079-corrected.log.gz", "emcl2", 0.12, 2.1, "params_lidar_odom.yaml"}),
    [](const auto& test_info) { return CaseName(test_info.param); });

// Why the filters lose freiburg-079 for a while: its raw odometry carries
// no sign. It never reports a backward step, while the corrected poses
// reverse, and the scans agree with the corrected poses: of the endpoints
// of the scan 0.2 s (0.5 s) after 302.0 s, 97 % (83 %) land within 5 cm of
// the 302.0 s scan's when placed by the corrected motion, 51 % (26 %) when
// placed by the odometry's. The longest such run is
// 29 steps, 302.2-308.4 s from the start, 3.3 m.
TEST(CarmenOdometryTest, Freiburg079OdometryReportsReversingAsForwardMotion) {
  LS_REQUIRE_DATA("carmen/freiburg-079-corrected.log.gz");
  const LoadedLog& l = Load("carmen/freiburg-079-corrected.log.gz");
  const OdometryCheck c = CheckOdometry(l.log, l.gt);
  EXPECT_EQ(c.steps, 4790u);
  EXPECT_EQ(c.odometry_backward_steps, 0u);
  EXPECT_GT(c.ground_truth_backward_steps, 200u);
  EXPECT_GT(c.opposite_direction_steps, 100u);
  EXPECT_EQ(c.longest_opposite_run_steps, 29u);
  EXPECT_NEAR(StampToSeconds(c.longest_opposite_run_start - l.log.StartStamp()), 302.2, 0.1);
  EXPECT_NEAR(c.longest_opposite_run_distance_m, 3.25, 0.05);
  // Elsewhere the odometry is good: a few centimetres per step.
  EXPECT_LT(c.translation_error_median_m, 0.03);
}

// Converged at scan i: the next 10 estimates are within 0.3 m and 10 deg of
// the corrected pose, and at least 95 % of all estimates from i on are.
std::optional<std::size_t> ConvergedAt(const RunResult& run, const Trajectory& gt) {
  std::vector<char> ok;
  for (const auto& s : run.trajectory.poses()) {
    const auto truth = gt.At(s.stamp);
    if (!truth) {
      ok.push_back(0);
      continue;
    }
    const Pose2 t = truth->ToPose2(), e = s.pose.ToPose2();
    ok.push_back((e.translation() - t.translation()).norm() < 0.3 &&
                 std::abs(AngleDiff(e.yaw(), t.yaw())) < 10 * M_PI / 180);
  }
  std::vector<std::size_t> good_from(ok.size() + 1, 0);  // suffix counts
  for (std::size_t i = ok.size(); i-- > 0;) good_from[i] = good_from[i + 1] + (ok[i] ? 1 : 0);
  for (std::size_t i = 0; i + 10 <= ok.size(); ++i) {
    if (good_from[i] - good_from[i + 10] == 10 &&
        static_cast<double>(good_from[i]) >= 0.95 * static_cast<double>(ok.size() - i)) {
      return i;
    }
  }
  return std::nullopt;
}

struct GlobalCase {
  const char* log;
  const char* pipeline;
};

class CarmenGlobalTest : public ::testing::TestWithParam<GlobalCase> {};

TEST_P(CarmenGlobalTest, ConvergesFromAUniformCloudInNineOfTenSeeds) {
  const GlobalCase c = GetParam();
  LS_REQUIRE_DATA(c.log);
  const LoadedLog& data = Load(c.log);
  ASSERT_TRUE(data.map);
  int converged = 0;
  std::vector<double> steps, seconds;
  for (int seed = 1; seed <= 10; ++seed) {
    auto run = RunWithParams(data, c.pipeline, "global.yaml", InitialPose::Global(), static_cast<std::uint64_t>(seed));
    ASSERT_TRUE(run.ok()) << run.status().ToString();
    const auto at = ConvergedAt(*run, data.gt);
    if (!at) continue;
    ++converged;
    steps.push_back(static_cast<double>(*at));
    seconds.push_back(StampToSeconds(run->trajectory[*at].stamp - run->trajectory[0].stamp));
  }
  std::sort(steps.begin(), steps.end());
  std::sort(seconds.begin(), seconds.end());
  auto median = [](const std::vector<double>& v) {
    return v.empty() ? std::nan("") : (v[(v.size() - 1) / 2] + v[v.size() / 2]) / 2;
  };
  std::printf("%s %s global: %d/10 converged, median %.1f scans / %.1f s (max %.0f scans / %.0f s)\n", c.log,
              c.pipeline, converged, median(steps), median(seconds), steps.empty() ? std::nan("") : steps.back(),
              seconds.empty() ? std::nan("") : seconds.back());
  EXPECT_GE(converged, 9);
}

INSTANTIATE_TEST_SUITE_P(Logs, CarmenGlobalTest,
                         ::testing::Values(GlobalCase{"carmen/intel-corrected.log.gz", "amcl"},
                                           GlobalCase{"carmen/intel-corrected.log.gz", "emcl2"},
                                           GlobalCase{"carmen/aces-corrected.log.gz", "amcl"},
                                           GlobalCase{"carmen/aces-corrected.log.gz", "emcl2"}),
                         [](const auto& test_info) {
                           return CaseName(Case{test_info.param.log, test_info.param.pipeline, 0.0, 0.0});
                         });

}  // namespace
}  // namespace locstudio
