#include <gtest/gtest.h>

#include <cmath>

#include "engine/eval/odometry_check.h"
#include "engine/sensors/sensor_types.h"

namespace locstudio {
namespace {

// A robot on the x axis, one pose per second: ground truth at `gt_x`, and
// odometry events at the same stamps at `odom_x`.
struct LogAndTruth {
  SensorLog log;
  Trajectory gt;
};

LogAndTruth Make(const std::vector<double>& gt_x, const std::vector<double>& odom_x) {
  LogAndTruth r;
  for (std::size_t i = 0; i < gt_x.size(); ++i) {
    const Timestamp t = SecondsToStamp(static_cast<double>(i));
    r.gt.Add(t, Pose2(gt_x[i], 0.0, 0.0));
    Odometry o;
    o.stamp = t;
    o.T_odom_base = Pose2(odom_x[i], 0.0, 0.0);
    r.log.Add(o);
  }
  return r;
}

TEST(OdometryCheckTest, OdometryThatReportsReversingAsForwardMotionIsCountedAndItsLongestRunLocated) {
  // Forward 3 steps of 0.1 m, back 4 steps, forward 2; the odometry reports
  // every step as 0.1 m forward (a speed without its sign).
  const std::vector<double> gt = {0.0, 0.1, 0.2, 0.3, 0.2, 0.1, 0.0, -0.1, 0.0, 0.1};
  std::vector<double> odom;
  for (std::size_t i = 0; i < gt.size(); ++i) odom.push_back(0.1 * static_cast<double>(i));
  const LogAndTruth r = Make(gt, odom);
  const OdometryCheck c = CheckOdometry(r.log, r.gt);
  EXPECT_EQ(c.steps, 9u);
  EXPECT_EQ(c.ground_truth_backward_steps, 4u);
  EXPECT_EQ(c.odometry_backward_steps, 0u);
  EXPECT_EQ(c.opposite_direction_steps, 4u);
  EXPECT_EQ(c.longest_opposite_run_steps, 4u);
  EXPECT_EQ(c.longest_opposite_run_start, SecondsToStamp(3.0));
  EXPECT_EQ(c.longest_opposite_run_end, SecondsToStamp(7.0));
  EXPECT_NEAR(c.longest_opposite_run_distance_m, 0.4, 1e-9);
  // 5 steps agree (error 0), 4 are off by 0.2 m: median 0, p95 0.2.
  EXPECT_NEAR(c.translation_error_median_m, 0.0, 1e-9);
  EXPECT_NEAR(c.translation_error_p95_m, 0.2, 1e-9);
  EXPECT_NEAR(c.rotation_error_p95_deg, 0.0, 1e-9);
}

TEST(OdometryCheckTest, OdometryWithADriftingScaleAgreesInDirectionAndShowsItsPerStepError) {
  // Odometry 10 % long on 0.2 m steps and turning 1 degree per step that
  // the ground truth does not.
  LogAndTruth r;
  for (int i = 0; i <= 10; ++i) {
    r.gt.Add(SecondsToStamp(i), Pose2(0.2 * i, 0.0, 0.0));
  }
  Pose2 odom(0.0, 0.0, 0.0);
  for (int k = 0; k <= 40; ++k) {  // 4 Hz odometry: 0.055 m and 0.25 degrees per event
    Odometry o;
    o.stamp = SecondsToStamp(0.25 * k);
    o.T_odom_base = odom;
    r.log.Add(o);
    odom = odom * Pose2(0.055, 0.0, 0.25 * M_PI / 180.0);
  }
  const OdometryCheck c = CheckOdometry(r.log, r.gt);
  EXPECT_EQ(c.steps, 10u);
  EXPECT_EQ(c.opposite_direction_steps, 0u);
  EXPECT_EQ(c.longest_opposite_run_steps, 0u);
  EXPECT_NEAR(c.rotation_error_median_deg, 1.0, 1e-6);
  // Per step the odometry moves 0.22 m along a heading that turns by 0.75
  // degrees on the way: (0.2198, 0.0014) against (0.2, 0).
  EXPECT_NEAR(c.translation_error_median_m, 0.02005, 0.0002);
}

TEST(OdometryCheckTest, ALogWithoutOdometryOrOutsideItsSpanComparesNothing) {
  LogAndTruth none;
  none.gt.Add(0, Pose2(0, 0, 0));
  none.gt.Add(SecondsToStamp(1.0), Pose2(1, 0, 0));
  EXPECT_EQ(CheckOdometry(none.log, none.gt).steps, 0u);
  // Ground truth after the odometry's last event: nothing to interpolate.
  LogAndTruth later = Make({0.0, 0.1}, {0.0, 0.1});
  Trajectory gt;
  gt.Add(SecondsToStamp(5.0), Pose2(0, 0, 0));
  gt.Add(SecondsToStamp(6.0), Pose2(1, 0, 0));
  EXPECT_EQ(CheckOdometry(later.log, gt).steps, 0u);
}

}  // namespace
}  // namespace locstudio
