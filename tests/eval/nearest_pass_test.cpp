#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/eval/nearest_pass.h"

namespace locstudio {
namespace {

constexpr double kPi = std::numbers::pi;

// A 4 m x 2 m rectangle driven counter-clockwise from (0, 0) at 1 m/s, one
// pose a second, twice round: it passes every point of the loop twice, 12 s
// apart. Each pose faces the way it drives next.
Trajectory TwoLaps() {
  const double corners[][3] = {{0, 0, 0}, {4, 0, kPi / 2}, {4, 2, kPi}, {0, 2, -kPi / 2}};
  const int sides[] = {4, 2, 4, 2};
  Trajectory t;
  int second = 0;
  for (int lap = 0; lap < 2; ++lap) {
    for (int c = 0; c < 4; ++c) {
      const double* a = corners[c];
      const double* b = corners[(c + 1) % 4];
      for (int k = 0; k < sides[c]; ++k) {
        const double f = static_cast<double>(k) / sides[c];
        t.Add(SecondsToStamp(second++), Pose2(a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2]));
      }
    }
  }
  t.Add(SecondsToStamp(second), Pose2(0, 0, 0));  // back at the start after 24 s
  return t;
}

TEST(NearestPassTest, APointBetweenTwoPosesIsTimedAlongTheSegmentNotAtAVertex) {
  // 0.3 m beside the bottom side, at x = 1.25: between the poses of 1 s and 2 s.
  const auto pass = FindNearestPass(TwoLaps(), {1.25, -0.3});
  ASSERT_TRUE(pass.ok()) << pass.status().ToString();
  EXPECT_NEAR(StampToSeconds(pass->stamp), 1.25, 1e-9) << "the first lap: the earliest of two equal passes";
  EXPECT_NEAR(pass->distance_m, 0.3, 1e-12);
  EXPECT_NEAR(pass->p_world.x(), 1.25, 1e-12);
  EXPECT_NEAR(pass->p_world.y(), 0.0, 1e-12);
  EXPECT_NEAR(pass->yaw_rad, 0.0, 1e-12) << "driving east";
  EXPECT_EQ(pass->segment, 1u);
}

TEST(NearestPassTest, OfTwoPassesTheNearerWinsEvenWhenItIsTheLaterOne) {
  // Second lap bent 0.2 m outwards along the top side: a point above the
  // top side is nearer to the second pass than to the first.
  Trajectory bent;
  for (const StampedPose& p : TwoLaps()) {
    Pose2 q = p.pose.ToPose2();
    if (p.stamp > SecondsToStamp(12) && std::abs(q.y() - 2.0) < 1e-9) q = Pose2(q.x(), 2.2, q.yaw());
    bent.Add(p.stamp, q);
  }
  const auto pass = FindNearestPass(bent, {2.0, 2.5});
  ASSERT_TRUE(pass.ok());
  // First lap: (2, 2) at 8 s; second lap: (2, 2.2) at 20 s.
  EXPECT_NEAR(StampToSeconds(pass->stamp), 20.0, 1e-9);
  EXPECT_NEAR(pass->distance_m, 0.3, 1e-9);
  EXPECT_NEAR(std::abs(pass->yaw_rad), kPi, 1e-9) << "driving west on the top side";
}

TEST(NearestPassTest, APointOffThePathGetsItsDistanceToTheNearestCorner) {
  // Beyond the corner (4, 0), diagonally: the nearest point is the corner, reached at 4 s.
  const auto pass = FindNearestPass(TwoLaps(), {5.0, -1.0});
  ASSERT_TRUE(pass.ok());
  EXPECT_NEAR(StampToSeconds(pass->stamp), 4.0, 1e-9);
  EXPECT_NEAR(pass->distance_m, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(pass->yaw_rad, kPi / 2, 1e-12) << "the corner's pose already faces north";
}

TEST(NearestPassTest, TheHeadingIsInterpolatedAcrossTheWrapAtPi) {
  Trajectory t;
  t.Add(0, Pose2(0, 0, 170 * kPi / 180));
  t.Add(SecondsToStamp(2), Pose2(2, 0, -170 * kPi / 180));
  const auto pass = FindNearestPass(t, {1.5, 0.1});
  ASSERT_TRUE(pass.ok());
  EXPECT_NEAR(StampToSeconds(pass->stamp), 1.5, 1e-9);
  // 170 deg + 0.75 * 20 deg = 185 deg = -175 deg, not 170 - 0.75 * 340.
  EXPECT_NEAR(pass->yaw_rad, -175 * kPi / 180, 1e-9);
}

TEST(NearestPassTest, AStandingStillTrajectoryCountsAtItsFirstStamp) {
  Trajectory t;
  t.Add(SecondsToStamp(3), Pose2(1, 1, 0.5));
  auto one = FindNearestPass(t, {1, 2});
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(one->stamp, SecondsToStamp(3));
  EXPECT_NEAR(one->distance_m, 1.0, 1e-12);
  EXPECT_NEAR(one->yaw_rad, 0.5, 1e-12);
  t.Add(SecondsToStamp(5), Pose2(1, 1, 0.5));
  auto still = FindNearestPass(t, {1, 2});
  ASSERT_TRUE(still.ok());
  EXPECT_EQ(still->stamp, SecondsToStamp(3));
}

TEST(NearestPassTest, AnEmptyTrajectoryIsAnError) {
  const auto pass = FindNearestPass(Trajectory{}, {0, 0});
  ASSERT_FALSE(pass.ok());
  EXPECT_EQ(pass.status().code(), StatusCode::kDataError);
  EXPECT_NE(pass.status().message().find("empty"), std::string::npos);
}

}  // namespace
}  // namespace locstudio
