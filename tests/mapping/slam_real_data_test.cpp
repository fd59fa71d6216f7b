// SLAM on real data: CARMEN "-corrected" logs of the Radish repository run
// from their raw odometry only (the reader rebuilds it from the ODOM
// increments); the reference is the log's corrected poses. ATE after an
// SE(2) alignment (engine/eval/evaluation.h). Measured with the defaults:
// intel 0.070 m (447 loop closures), aces 0.071 m (78); freiburg-079
// (0.107 m, 2254) runs in bench/slam_bench.cpp, about 30 s here.

#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "engine/eval/evaluation.h"
#include "engine/io/format.h"
#include "engine/mapping/slam/slam.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

struct SlamFigures {
  double ate_rmse_m = 0.0;
  SlamResult result;
};

SlamFigures RunOn(const std::string& relative, const SlamConfig& config = SlamConfig{}) {
  SlamFigures f;
  auto log = OpenLogSource(testing::DataPath(relative).string());
  EXPECT_TRUE(log.ok()) << log.status().ToString();
  if (!log.ok()) return f;
  auto reference = GroundTruthTrajectory(**log);
  EXPECT_TRUE(reference.ok()) << reference.status().ToString();
  auto result = RunSlam(**log, config);
  EXPECT_TRUE(result.ok()) << result.status().ToString();
  if (!result.ok() || !reference.ok()) return f;
  EvaluationConfig eval;
  eval.align = "se2";
  auto ate = ComputeAte(*reference, result->trajectory, eval);
  EXPECT_TRUE(ate.ok()) << ate.status().ToString();
  if (!ate.ok()) return f;
  f.ate_rmse_m = ate->translation_m.rmse;
  f.result = std::move(*result);
  std::printf(
      "%s: %zu scans, %zu submaps, %zu loop closures of %zu searches, ATE RMSE %.3f m (max %.3f), %.1f s "
      "(front end %.1f, loops %.1f, optimization %.2f), real-time factor %.0f\n",
      relative.c_str(), f.result.scans, f.result.submaps, f.result.loop_closures, f.result.loop_attempts, f.ate_rmse_m,
      ate->translation_m.max, f.result.total_s, f.result.front_end_s, f.result.loop_closure_s, f.result.optimization_s,
      f.result.log_duration_s / f.result.total_s);
  ::testing::Test::RecordProperty("ate_rmse_m", std::to_string(f.ate_rmse_m));
  ::testing::Test::RecordProperty("loop_closures", std::to_string(f.result.loop_closures));
  return f;
}

TEST(SlamRealDataTest, IntelWithinTenCentimetresAte) {
  LS_REQUIRE_DATA("carmen/intel-corrected.log.gz");
  const SlamFigures f = RunOn("carmen/intel-corrected.log.gz");
  EXPECT_EQ(f.result.scans, 910u);
  EXPECT_GT(f.result.loop_closures, 10u);
  EXPECT_LE(f.ate_rmse_m, 0.10);

  // The loop closures do the work: the front end alone (no loop search)
  // drifts to several times the error (measured 0.36 m against 0.07 m).
  SlamConfig no_loops;
  no_loops.loop.every_n_nodes = 1000000;
  const SlamFigures front_end = RunOn("carmen/intel-corrected.log.gz", no_loops);
  EXPECT_EQ(front_end.result.loop_closures, 0u);
  EXPECT_GT(front_end.ate_rmse_m, 3.0 * f.ate_rmse_m);
}

TEST(SlamRealDataTest, AcesWithinTenCentimetresAte) {
  LS_REQUIRE_DATA("carmen/aces-corrected.log.gz");
  const SlamFigures f = RunOn("carmen/aces-corrected.log.gz");
  EXPECT_EQ(f.result.scans, 440u);
  EXPECT_GT(f.result.loop_closures, 5u);
  EXPECT_LE(f.ate_rmse_m, 0.10);
}

}  // namespace
}  // namespace locstudio
