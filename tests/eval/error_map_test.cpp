// The spatial error heat map on hand-built trajectories: a known error at a
// known place lands in its bin, with the right mean and max.

#include <gtest/gtest.h>

#include <cmath>

#include "engine/eval/error_map.h"

namespace locstudio {
namespace {

// Ground truth along +x at 1 m/s, 10 Hz, for `seconds`; y = 0.25.
Trajectory StraightGroundTruth(double seconds) {
  Trajectory gt;
  for (int i = 0; i <= static_cast<int>(seconds * 10); ++i) gt.Add(SecondsToStamp(0.1 * i), Pose2(0.1 * i, 0.25, 0.0));
  return gt;
}

TEST(ErrorMapTest, AKnownErrorAtAKnownPlaceLandsInItsBin) {
  const Trajectory gt = StraightGroundTruth(10.0);
  // The estimate is exact except between x = 6.0 and 6.4 m (all in bin
  // ix = 12 of 0.5 m bins), where it is 0.3 m off sideways, and one pose at
  // x = 6.1 m 0.8 m off.
  Trajectory est;
  for (const auto& p : gt) {
    const double x = p.pose.translation().x();
    double dy = x > 5.99 && x < 6.41 ? 0.3 : 0.0;
    if (std::abs(x - 6.1) < 1e-6) dy = 0.8;
    est.Add(p.stamp, Pose2(x, 0.25 + dy, 0.0));
  }
  ErrorMapConfig config;
  config.bin_m = 0.5;
  const auto map = ComputeErrorMap(gt, est, Pose2(), config, AssociationConfig{});
  ASSERT_TRUE(map.ok()) << map.status().ToString();
  EXPECT_EQ(map->pairs, gt.size());
  ASSERT_EQ(map->bins.size(), 21u);  // x = 0 .. 10 m: bins 0 .. 20, all at iy = 0
  const ErrorMapBin* hot = map->BinAt({6.2, 0.3});
  ASSERT_NE(hot, nullptr);
  EXPECT_EQ(hot->ix, 12);
  EXPECT_EQ(hot->iy, 0);
  EXPECT_EQ(hot->count, 5u);  // x = 6.0, 6.1, 6.2, 6.3, 6.4
  EXPECT_NEAR(hot->mean_m, (4 * 0.3 + 0.8) / 5.0, 1e-9);
  EXPECT_NEAR(hot->max_m, 0.8, 1e-9);
  EXPECT_NEAR(hot->value_m, hot->mean_m, 1e-12);
  EXPECT_NEAR(map->max_value_m, hot->mean_m, 1e-9);
  EXPECT_NEAR(map->ramp_max_m, hot->mean_m, 1e-9);  // auto: the largest bin's
  for (const ErrorMapBin& b : map->bins) {
    if (b.ix != 12) {
      EXPECT_NEAR(b.max_m, 0.0, 1e-9) << "bin " << b.ix;
    }
  }
  EXPECT_TRUE((map->BinCenter(*hot) - Eigen::Vector2d(6.25, 0.25)).norm() < 1e-9);
  EXPECT_EQ(map->BinAt({6.2, 3.0}), nullptr);  // the robot never was there

  config.statistic = "max";
  const auto by_max = ComputeErrorMap(gt, est, Pose2(), config, AssociationConfig{});
  ASSERT_TRUE(by_max.ok());
  EXPECT_NEAR(by_max->BinAt({6.2, 0.3})->value_m, 0.8, 1e-9);
  EXPECT_NEAR(by_max->max_value_m, 0.8, 1e-9);
  config.ramp_max_m = 2.0;
  EXPECT_NEAR(ComputeErrorMap(gt, est, Pose2(), config, AssociationConfig{})->ramp_max_m, 2.0, 1e-12);
}

TEST(ErrorMapTest, BinsFollowTheGridOriginAndTheGroundTruthPosition) {
  const Trajectory gt = StraightGroundTruth(2.0);
  Trajectory est;  // 1 m off sideways everywhere: binned where the robot was, not where it was thought to be
  for (const auto& p : gt) est.Add(p.stamp, Pose2(p.pose.translation().x(), 1.25, 0.0));
  ErrorMapConfig config;
  config.bin_m = 1.0;
  // A grid whose origin is at (-0.5, -10): bin ix = floor((x + 0.5) / 1).
  const auto map = ComputeErrorMap(gt, est, Pose2(-0.5, -10.0, 0.0), config, AssociationConfig{});
  ASSERT_TRUE(map.ok());
  ASSERT_EQ(map->bins.size(), 3u);  // x in [0, 0.5), [0.5, 1.5), [1.5, 2.0]
  EXPECT_NEAR(map->ramp_max_m, 1.0, 1e-9);
  for (const ErrorMapBin& b : map->bins) {
    EXPECT_EQ(b.iy, 10);
    EXPECT_NEAR(b.mean_m, 1.0, 1e-9);
  }
  EXPECT_EQ(map->bins[0].count, 5u);
  EXPECT_EQ(map->bins[1].count, 10u);
  EXPECT_EQ(map->BinAt({0.0, 1.25}), nullptr);
}

TEST(ErrorMapTest, NoAssociatedPairIsAnErrorAndBadConfigsAreNamed) {
  const Trajectory gt = StraightGroundTruth(1.0);
  Trajectory late;
  late.Add(SecondsToStamp(100.0), Pose2());
  late.name = "amcl";
  const auto none = ComputeErrorMap(gt, late, Pose2(), ErrorMapConfig{}, AssociationConfig{});
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.status().message().find("'amcl' within 0.02 s"), std::string::npos) << none.status().message();
  ErrorMapConfig bad;
  bad.statistic = "median";
  EXPECT_NE(bad.Validate().message().find("statistic"), std::string::npos);
  bad = ErrorMapConfig{};
  bad.bin_m = 0.0;
  EXPECT_NE(bad.Validate().message().find("bin"), std::string::npos);
}

}  // namespace
}  // namespace locstudio
