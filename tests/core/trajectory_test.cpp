#include "engine/core/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>

namespace locstudio {
namespace {

TEST(TrajectoryTest, KeepsPosesSortedWhateverTheInsertOrder) {
  Trajectory t;
  t.Add(30, Pose2(3, 0, 0));
  t.Add(10, Pose2(1, 0, 0));
  t.Add(20, Pose2(2, 0, 0));
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].stamp, 10);
  EXPECT_EQ(t[1].stamp, 20);
  EXPECT_EQ(t[2].stamp, 30);
  EXPECT_DOUBLE_EQ(t.PathLength(), 2.0);
}

TEST(TrajectoryTest, InterpolatesHandComputedCases) {
  Trajectory t;
  t.Add(0, Pose3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, 0)));
  t.Add(kNanosPerSecond,
        Pose3(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ())), Eigen::Vector3d(1, 1, 0)));
  const auto se3 = t.At(kNanosPerSecond / 2);
  ASSERT_TRUE(se3);
  EXPECT_NEAR(se3->translation().x(), 0.5, 1e-12);  // chord
  EXPECT_NEAR(se3->translation().y(), 0.5, 1e-12);
  EXPECT_NEAR(se3->Yaw(), M_PI / 4, 1e-12);
  const auto se2 = t.At(kNanosPerSecond / 2, InterpolationMode::kSE2);
  ASSERT_TRUE(se2);
  EXPECT_NEAR(se2->translation().x(), std::sin(M_PI / 4), 1e-12);  // arc
  EXPECT_NEAR(se2->translation().y(), 1 - std::cos(M_PI / 4), 1e-12);
  EXPECT_FALSE(t.At(-1));
  EXPECT_FALSE(t.At(kNanosPerSecond + 1));
  EXPECT_TRUE(t.At(kNanosPerSecond));
}

TEST(TrajectoryTest, ClosestIndexPrefersEarlierOnTies) {
  Trajectory t;
  t.Add(0, Pose2());
  t.Add(10, Pose2());
  t.Add(20, Pose2());
  EXPECT_EQ(t.ClosestIndex(-5), 0u);
  EXPECT_EQ(t.ClosestIndex(4), 0u);
  EXPECT_EQ(t.ClosestIndex(5), 0u);
  EXPECT_EQ(t.ClosestIndex(6), 1u);
  EXPECT_EQ(t.ClosestIndex(100), 2u);
}

}  // namespace
}  // namespace locstudio
