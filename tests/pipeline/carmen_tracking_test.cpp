// Tracking on real CARMEN logs: the map is built from the corrected poses,
// the MCL family runs on the raw odometry increments from the first
// corrected pose with projects/carmen/params.yaml, and the trajectory is
// evaluated against the corrected poses (no alignment).

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "engine/core/config_io.h"
#include "engine/eval/evaluation.h"
#include "engine/io/format.h"
#include "engine/mapping/grid_mapper.h"
#include "engine/pipeline/default_registry.h"
#include "engine/pipeline/runner.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

struct Case {
  const char* log;
  const char* pipeline;
  double max_rmse_m;
  double max_rmse_deg;
};

class CarmenTrackingTest : public ::testing::TestWithParam<Case> {};

TEST_P(CarmenTrackingTest, TracksTheWholeLogAgainstTheCorrectedPoses) {
  const Case c = GetParam();
  LS_REQUIRE_DATA(c.log);
  auto log = LoadSensorLog(testing::DataPath(c.log));
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  const Trajectory gt = GroundTruthTrajectory(*log);
  ASSERT_GT(gt.size(), 100u);
  auto map = BuildGridMap(*log, gt, GridMapperConfig{});
  ASSERT_TRUE(map.ok()) << map.status().ToString();

  const LocalizerRegistry registry = MakeDefaultRegistry();
  auto factory = registry.MakeFactory(c.pipeline);
  ASSERT_TRUE(factory.ok());
  std::vector<ConfigView> views = (*factory)->Parameters();
  const char* source_dir = std::getenv("LOCSTUDIO_SOURCE_DIR");  // set by locstudio_add_test
  ASSERT_NE(source_dir, nullptr);
  const std::string params = std::string(source_dir) + "/projects/carmen/params.yaml";
  const Status loaded = LoadConfigYamlFile(params, views, /*allow_unknown_sections=*/true);
  ASSERT_TRUE(loaded.ok()) << loaded.ToString();
  auto localizer = (*factory)->Create(std::make_shared<const OccupancyGrid>(map->grid), 1);
  ASSERT_TRUE(localizer.ok()) << localizer.status().ToString();
  auto run = RunLocalizer(*log, **localizer, InitialPose::At(gt[0].pose.ToPose2(), gt[0].stamp));
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  ASSERT_EQ(run->trajectory.size(), gt.size());  // an estimate at every scan

  EvaluationConfig eval;
  eval.align = "none";
  auto result = Evaluate(gt, run->trajectory, eval);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  const double rmse_m = result->ate.translation_m.rmse;
  const double rmse_deg = result->ate.rotation_deg.rmse;
  std::printf("%s %s: ATE %.3f m, %.2f deg over %zu poses (max %.3f m); %.2f s CPU, median update %.3f ms\n", c.log,
              c.pipeline, rmse_m, rmse_deg, result->ate.pairs, result->ate.translation_m.max, run->timings.cpu_s,
              run->timings.update_median_ms);
  EXPECT_LT(rmse_m, c.max_rmse_m);
  EXPECT_LT(rmse_deg, c.max_rmse_deg);
}

// Bounds sit about 30 % above the figures measured with seed 1.
INSTANTIATE_TEST_SUITE_P(Logs, CarmenTrackingTest,
                         ::testing::Values(Case{"carmen/intel-corrected.log.gz", "mcl", 0.08, 1.2},
                                           Case{"carmen/intel-corrected.log.gz", "amcl", 0.08, 1.2},
                                           Case{"carmen/intel-corrected.log.gz", "emcl2", 0.18, 4.2},
                                           Case{"carmen/aces-corrected.log.gz", "mcl", 0.11, 0.7},
                                           Case{"carmen/aces-corrected.log.gz", "amcl", 0.12, 0.7},
                                           Case{"carmen/aces-corrected.log.gz", "emcl2", 0.2, 1.7}),
                         [](const auto& test_info) {
                           std::string log = test_info.param.log;
                           log = log.substr(log.find('/') + 1);
                           log = log.substr(0, log.find('-'));
                           return log + "_" + test_info.param.pipeline;
                         });

}  // namespace
}  // namespace locstudio
