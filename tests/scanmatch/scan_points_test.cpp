#include "engine/scanmatch/scan_points.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "engine/scanmatch/pose_refiner.h"

namespace locstudio {
namespace {

TEST(ScanPointsTest, ValidReadingsBecomeBasePointsThroughTheMount) {
  LaserScan s;
  s.angle_min_rad = 0.0f;
  s.angle_increment_rad = static_cast<float>(M_PI / 2);
  s.range_min_m = 0.1f;
  s.range_max_m = 10.0f;
  s.ranges_m = {1.0f, 2.0f, 10.0f, 0.05f, std::numeric_limits<float>::quiet_NaN(), 6.0f};
  s.T_base_laser = Pose2(0.5, 0.0, M_PI);  // rear-facing laser 0.5 m ahead
  std::vector<Eigen::Vector2d> pts;
  ScanToPoints(s, 5.0, &pts);  // 6 m is beyond max_range, 10 m a no-return
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_NEAR(pts[0].x(), -0.5, 1e-6);  // beam 0 along laser +x = base -x
  EXPECT_NEAR(pts[0].y(), 0.0, 1e-6);
  EXPECT_NEAR(pts[1].x(), 0.5, 1e-6);  // beam 1 along laser +y = base -y
  EXPECT_NEAR(pts[1].y(), -2.0, 1e-6);
}

TEST(ScanPointsTest, RankRatioIsTheEigenvalueRatioOfThePointSpread) {
  std::vector<Eigen::Vector2d> line, square, ellipse;
  for (int i = 0; i < 100; ++i) line.emplace_back(0.1 * i, 2.0);
  EXPECT_NEAR(ComputePointSpread(line).rank_ratio, 0.0, 1e-12);
  for (int i = 0; i < 4; ++i) square.emplace_back(std::cos(i * M_PI / 2), std::sin(i * M_PI / 2));
  EXPECT_NEAR(ComputePointSpread(square).rank_ratio, 1.0, 1e-12);
  // Points (+-2, 0), (0, +-1): variances 2 and 0.5 -> 0.25.
  ellipse = {{2, 0}, {-2, 0}, {0, 1}, {0, -1}};
  const PointSpread e = ComputePointSpread(ellipse);
  EXPECT_NEAR(e.rank_ratio, 0.25, 1e-12);
  EXPECT_NEAR(e.eigenvalues(1), 2.0, 1e-12);
  EXPECT_EQ(ComputePointSpread({{1, 1}, {2, 2}}).rank_ratio, 0.0);  // too few points
}

TEST(DegeneracyRatioTest, IsTheSchurComplementEigenvalueRatio) {
  EXPECT_NEAR(DegeneracyRatio(Eigen::Matrix3d::Identity()), 1.0, 1e-12);
  EXPECT_NEAR(DegeneracyRatio(Eigen::Vector3d(4.0, 1.0, 9.0).asDiagonal()), 0.25, 1e-12);
  EXPECT_NEAR(DegeneracyRatio(Eigen::Vector3d(0.0, 1.0, 1.0).asDiagonal()), 0.0, 1e-12);
  // Heading coupled to y: [[1,0,0],[0,2,1],[0,1,1]] -> Schur diag(1, 2 - 1) = 1.
  Eigen::Matrix3d H;
  H << 1, 0, 0, 0, 2, 1, 0, 1, 1;
  EXPECT_NEAR(DegeneracyRatio(H), 1.0, 1e-12);
  H << 1, 0, 0, 0, 1, 1, 0, 1, 1;  // y only observable together with heading
  EXPECT_NEAR(DegeneracyRatio(H), 0.0, 1e-12);
}

}  // namespace
}  // namespace locstudio
