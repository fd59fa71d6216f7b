#include "engine/core/pose.h"

#include <gtest/gtest.h>

#include <cmath>

namespace locstudio {
namespace {

TEST(PoseTest, NormalizeAngleIsHalfOpen) {
  EXPECT_DOUBLE_EQ(NormalizeAngle(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(NormalizeAngle(-M_PI), M_PI);
  EXPECT_NEAR(NormalizeAngle(3 * M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_NEAR(AngleDiff(0.1, -0.1), 0.2, 1e-12);
  EXPECT_NEAR(AngleDiff(M_PI - 0.1, -M_PI + 0.1), -0.2, 1e-12);
}

TEST(PoseTest, Pose2ComposeAndInverseByHand) {
  const Pose2 a(1.0, 2.0, M_PI / 2);
  const Pose2 b(1.0, 0.0, 0.0);
  const Pose2 ab = a * b;  // moving 1 m forward while facing +y
  EXPECT_NEAR(ab.x(), 1.0, 1e-12);
  EXPECT_NEAR(ab.y(), 3.0, 1e-12);
  EXPECT_NEAR(ab.yaw(), M_PI / 2, 1e-12);
  const Pose2 id = a * a.Inverse();
  EXPECT_NEAR(id.x(), 0.0, 1e-12);
  EXPECT_NEAR(id.y(), 0.0, 1e-12);
  EXPECT_NEAR(id.yaw(), 0.0, 1e-12);
  const Eigen::Vector2d p = a * Eigen::Vector2d(1.0, 0.0);
  EXPECT_NEAR(p.x(), 1.0, 1e-12);
  EXPECT_NEAR(p.y(), 3.0, 1e-12);
}

TEST(PoseTest, Pose2ExpLogRoundTrip) {
  const Pose2 p(0.7, -1.3, 2.1);
  const Pose2 q = Pose2::Exp(p.Log());
  EXPECT_NEAR(q.x(), p.x(), 1e-12);
  EXPECT_NEAR(q.y(), p.y(), 1e-12);
  EXPECT_NEAR(q.yaw(), p.yaw(), 1e-12);
}

TEST(PoseTest, Pose2InterpolationFollowsTheArc) {
  // A quarter circle of radius 1 from (0,0,0) to (1,1,pi/2): the midpoint is
  // on the arc, not on the chord.
  const Pose2 a(0, 0, 0), b(1, 1, M_PI / 2);
  const Pose2 m = Pose2::Interpolate(a, b, 0.5);
  EXPECT_NEAR(m.x(), std::sin(M_PI / 4), 1e-12);
  EXPECT_NEAR(m.y(), 1 - std::cos(M_PI / 4), 1e-12);
  EXPECT_NEAR(m.yaw(), M_PI / 4, 1e-12);
}

TEST(PoseTest, Pose3MatchesMatrixAlgebra) {
  const Pose3 a(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized())),
                Eigen::Vector3d(1, -2, 0.5));
  const Pose3 b(Eigen::Quaterniond(Eigen::AngleAxisd(-1.1, Eigen::Vector3d(0, 1, 1).normalized())),
                Eigen::Vector3d(0.2, 0.1, -3));
  const Eigen::Matrix4d m = a.Matrix() * b.Matrix();
  EXPECT_TRUE((a * b).Matrix().isApprox(m, 1e-12));
  EXPECT_TRUE((a * a.Inverse()).Matrix().isApprox(Eigen::Matrix4d::Identity(), 1e-12));
  EXPECT_NEAR(Pose3::FromPose2(Pose2(1, 2, 0.4)).Yaw(), 0.4, 1e-12);
  EXPECT_NEAR(a.RotationAngle(), 0.3, 1e-9);
}

TEST(PoseTest, Pose3InterpolationIsSlerpPlusLerp) {
  const Pose3 a(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 0));
  const Pose3 b(Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ())), Eigen::Vector3d(2, 0, 4));
  const Pose3 m = Pose3::Interpolate(a, b, 0.25);
  EXPECT_NEAR(m.translation().x(), 0.5, 1e-12);
  EXPECT_NEAR(m.translation().z(), 1.0, 1e-12);
  EXPECT_NEAR(m.Yaw(), 0.25, 1e-12);
}

}  // namespace
}  // namespace locstudio
