// LiDAR odometry on real data: the Intel Research Lab (Seattle) log of the
// Radish repository, carmen/intel-corrected.log.gz (910 scans x 180 beams,
// ~500 m of travel with loops). Reference: the log's SLAM-corrected poses.
// Wheel odometry: its ODOM lines, which the reader chains across the
// correction tool's re-anchoring lines into raw odometry.

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "engine/core/config_io.h"
#include "engine/io/carmen_log.h"
#include "engine/io/format.h"
#include "engine/pipeline/lidar_odom_localizer.h"
#include "engine/pipeline/runner.h"
#include "tests/testing/test_data.h"

namespace locstudio {
namespace {

double PositionRmse(const Trajectory& estimate, const Trajectory& reference) {
  double se = 0.0;
  std::size_t n = 0;
  for (const StampedPose& p : estimate) {
    const auto ref = reference.At(p.stamp, InterpolationMode::kSE2);
    if (!ref) continue;
    se += (p.pose.ToPose2().translation() - ref->ToPose2().translation()).squaredNorm();
    ++n;
  }
  return n == 0 ? std::numeric_limits<double>::infinity() : std::sqrt(se / static_cast<double>(n));
}

TEST(LidarOdometryIntelTest, StartsAtTheFirstPoseAndStaysWithinTwentyFiveCentimetresRmse) {
  LS_REQUIRE_DATA("carmen/intel-corrected.log.gz");
  auto log = ReadCarmenLog(testing::DataPath("carmen/intel-corrected.log.gz").string());
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  const Trajectory corrected = GroundTruthTrajectory(*log);
  ASSERT_EQ(corrected.size(), 910u);

  auto factory = LidarOdomEntry().make_factory();  // default parameters
  auto localizer = factory->Create(nullptr, 1);
  ASSERT_TRUE(localizer.ok()) << localizer.status().ToString();
  const Pose2 start = corrected[0].pose.ToPose2();
  auto run = RunLocalizer(*log, **localizer, InitialPose::At(start));
  ASSERT_TRUE(run.ok()) << run.status().ToString();
  ASSERT_EQ(run->trajectory.size(), 910u);
  const Pose2 first = run->trajectory[0].pose.ToPose2();
  EXPECT_NEAR(first.x(), start.x(), 1e-9);
  EXPECT_NEAR(first.y(), start.y(), 1e-9);
  EXPECT_NEAR(first.yaw(), start.yaw(), 1e-9);

  // Measured: RMSE 0.21 m, largest error 0.45 m, final 0.12 m over 500 m.
  const double rmse = PositionRmse(run->trajectory, corrected);
  ::testing::Test::RecordProperty("position_rmse_m", std::to_string(rmse));
  EXPECT_LT(rmse, 0.25);
  double max_error = 0.0;
  for (const StampedPose& p : run->trajectory) {
    const auto ref = corrected.At(p.stamp, InterpolationMode::kSE2);
    if (ref) max_error = std::max(max_error, (p.pose.ToPose2().translation() - ref->ToPose2().translation()).norm());
  }
  EXPECT_LT(max_error, 0.6);

  // The same odometry alone (dead reckoning from the same start) is far off,
  // so the bound is the scan matcher's work.
  auto dead_reckoning = LidarOdomEntry().make_factory();
  auto dr_params = dead_reckoning->Parameters();
  ASSERT_TRUE(ApplyOverride("lidar_odom.min_points=100000", dr_params).ok());  // never match: prediction only
  auto dr = dead_reckoning->Create(nullptr, 1);
  ASSERT_TRUE(dr.ok());
  auto dr_run = RunLocalizer(*log, **dr, InitialPose::At(start));
  ASSERT_TRUE(dr_run.ok());
  EXPECT_GT(PositionRmse(dr_run->trajectory, corrected), 20.0 * rmse);

  // Diagnostics: scores mostly high, few scans degenerate in this building.
  std::size_t matched = 0, degenerate = 0, good = 0;
  for (const StepDiagnostics& d : run->diagnostics) {
    if (!d.updated) continue;
    ++matched;
    degenerate += d.degenerate ? 1 : 0;
    good += d.scan_match_score > 0.5 ? 1 : 0;
  }
  EXPECT_EQ(matched, 909u);
  EXPECT_LT(degenerate, 10u);
  EXPECT_GT(good, 9 * matched / 10);
}

}  // namespace
}  // namespace locstudio
