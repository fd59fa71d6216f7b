#include <gtest/gtest.h>

#include <cmath>

#include "engine/eval/evaluation.h"

namespace locstudio {
namespace {

constexpr double kDeg = M_PI / 180.0;

GroundTruthPoint Point(const char* name, double t, double x, double y, double yaw_deg, bool has_yaw = true) {
  GroundTruthPoint p;
  p.name = name;
  p.stamp = SecondsToStamp(t);
  p.x_m = x;
  p.y_m = y;
  p.yaw_rad = yaw_deg * kDeg;
  p.has_yaw = has_yaw;
  return p;
}

// (0,0,0) at 0 s, (1,0,0) at 1 s, (2,0,0) at 2 s, (3,1,-179 deg) at 3 s.
Trajectory Estimate() {
  Trajectory t;
  t.Add(0, Pose2(0, 0, 0));
  t.Add(SecondsToStamp(1), Pose2(1, 0, 0));
  t.Add(SecondsToStamp(2), Pose2(2, 0, 0));
  t.Add(SecondsToStamp(3), Pose2(3, 1, -179 * kDeg));
  return t;
}

TEST(GtPointsTest, RmseOfThreeHandMadePointsWithAYawWrapAround) {
  const std::vector<GroundTruthPoint> points{
      Point("X1", 1.0, 1.1, -0.2, 0),   // dx -0.1, dy 0.2
      Point("X2", 1.5, 1.5, 0.3, 10),   // interpolated (1.5, 0, 0): dy -0.3, dyaw -10
      Point("X3", 3.0, 3.0, 1.0, 179),  // est -179 deg: +2 deg, not -358
  };
  EvaluationConfig c;
  c.gt_point_max_difference_s = 0.5;  // X2 lies halfway between two estimated poses 1 s apart
  const auto r = ComputeGtPointErrors(points, Estimate(), c);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->points.size(), 3u);
  EXPECT_EQ(r->matched, 3u);
  EXPECT_NEAR(r->points[0].dx_m, -0.1, 1e-12);
  EXPECT_NEAR(r->points[0].dy_m, 0.2, 1e-12);
  EXPECT_NEAR(r->points[1].est_x_m, 1.5, 1e-12);
  EXPECT_NEAR(r->points[1].dyaw_deg, -10.0, 1e-9);
  EXPECT_NEAR(r->points[2].dyaw_deg, 2.0, 1e-9);
  EXPECT_NEAR(r->points[2].est_yaw_rad, -179 * kDeg, 1e-12);
  EXPECT_EQ(r->points[2].name, "X3");
  EXPECT_NEAR(r->rmse_x_m, std::sqrt(0.01 / 3), 1e-12);
  EXPECT_NEAR(r->rmse_y_m, std::sqrt(0.13 / 3), 1e-12);
  EXPECT_NEAR(r->rmse_yaw_deg, std::sqrt(104.0 / 3), 1e-9);
  EXPECT_NEAR(r->rmse_xy_m, std::sqrt(0.14 / 3), 1e-12);
  // With the default 0.1 s, X2 has no estimated pose close enough.
  const auto strict = ComputeGtPointErrors(points, Estimate(), EvaluationConfig());
  ASSERT_TRUE(strict.ok());
  EXPECT_EQ(strict->matched, 2u);
  EXPECT_FALSE(strict->points[1].matched);
}

TEST(GtPointsTest, PointsWithoutANearbyEstimateAreUnmatchedAndLeftOut) {
  const std::vector<GroundTruthPoint> points{
      Point("start", 0.0, 0.0, 0.5, 0),
      Point("after the end", 3.05, 3.0, 1.0, 180),  // 0.05 s past the last pose: that pose
      Point("lost", 100.0, 50, 50, 0),
      Point("no heading", 2.0, 2.0, 0.0, 90, false),
  };
  const auto r = ComputeGtPointErrors(points, Estimate(), EvaluationConfig());
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->matched, 3u);
  EXPECT_FALSE(r->points[2].matched);
  EXPECT_NEAR(r->points[1].dyaw_deg, 1.0, 1e-9);
  EXPECT_EQ(r->points[3].dyaw_deg, 0.0);
  EXPECT_NEAR(r->rmse_y_m, std::sqrt(0.25 / 3), 1e-12);
  EXPECT_NEAR(r->rmse_yaw_deg, std::sqrt(1.0 / 2), 1e-9);  // over the two points with a heading
  EvaluationConfig strict;
  strict.gt_point_max_difference_s = 0.01;
  EXPECT_EQ(ComputeGtPointErrors(points, Estimate(), strict)->matched, 2u);
}

TEST(GtPointsTest, NoMatchNoPointsOrNoEstimateAreErrors) {
  const auto none = ComputeGtPointErrors({Point("far", 50, 0, 0, 0)}, Estimate(), EvaluationConfig());
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.status().message().find("gt_point_max_difference"), std::string::npos);
  EXPECT_FALSE(ComputeGtPointErrors({}, Estimate(), EvaluationConfig()).ok());
  EXPECT_FALSE(ComputeGtPointErrors({Point("a", 0, 0, 0, 0)}, Trajectory(), EvaluationConfig()).ok());
}

}  // namespace
}  // namespace locstudio
