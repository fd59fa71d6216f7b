#include "engine/eval/association.h"

#include <gtest/gtest.h>

#include <initializer_list>

#include "engine/core/config.h"

namespace locstudio {
namespace {

Trajectory AtSeconds(std::initializer_list<double> seconds) {
  Trajectory t;
  for (double s : seconds) t.Add(SecondsToStamp(s), Pose3());
  return t;
}

AssociationConfig Config(double max_difference_s, double offset_s = 0.0) {
  AssociationConfig c;
  c.max_difference_s = max_difference_s;
  c.offset_s = offset_s;
  return c;
}

TEST(AssociationTest, GreedyOnTheSmallestDifferenceNotNearestPerGroundTruthPose) {
  // gt 0.0 is closest to est 0.2 (0.2 s), but gt 0.3 is closer still (0.1 s)
  // and takes it first; gt 0.0 is left without a partner.
  const auto pairs = Associate(AtSeconds({0.0, 0.3}), AtSeconds({0.2}), Config(0.5));
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].gt_index, 1u);
  EXPECT_EQ(pairs[0].est_index, 0u);
}

TEST(AssociationTest, EachPoseIsUsedOnceAndTheResultIsInGroundTruthOrder) {
  // Candidates by difference: (gt 1, est 1) 0.1, (gt 0, est 0) 0.4, then
  // pairs that reuse a pose. Result sorted by gt stamp.
  const auto pairs = Associate(AtSeconds({0.0, 1.0}), AtSeconds({0.4, 0.9}), Config(1.0));
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].gt_index, 0u);
  EXPECT_EQ(pairs[0].est_index, 0u);
  EXPECT_EQ(pairs[1].gt_index, 1u);
  EXPECT_EQ(pairs[1].est_index, 1u);
  // Two estimates around one gt pose: only the closer one is taken.
  const auto one = Associate(AtSeconds({1.0}), AtSeconds({0.75, 1.125}), Config(0.5));
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].est_index, 1u);
}

TEST(AssociationTest, TiesGoToTheEarlierGroundTruthStamp) {
  // est 1.25 is exactly 0.25 s from gt 1.0 and from gt 1.5 (exact in binary).
  const auto pairs = Associate(AtSeconds({1.0, 1.5}), AtSeconds({1.25}), Config(0.5));
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].gt_index, 0u);
  // And of two estimates equally far from one gt pose, the earlier one.
  const auto est_tie = Associate(AtSeconds({2.0}), AtSeconds({1.75, 2.25}), Config(0.5));
  ASSERT_EQ(est_tie.size(), 1u);
  EXPECT_EQ(est_tie[0].est_index, 0u);
}

TEST(AssociationTest, MaxDifferenceIsExclusive) {
  EXPECT_TRUE(Associate(AtSeconds({1.0}), AtSeconds({1.5}), Config(0.5)).empty());
  EXPECT_TRUE(Associate(AtSeconds({1.0}), AtSeconds({0.5}), Config(0.5)).empty());
  EXPECT_EQ(Associate(AtSeconds({1.0}), AtSeconds({1.5}), Config(0.5001)).size(), 1u);
  EXPECT_EQ(Associate(AtSeconds({1.0}), AtSeconds({1.0199}), Config(0.02)).size(), 1u);
  EXPECT_TRUE(Associate(AtSeconds({1.0}), AtSeconds({1.0201}), Config(0.02)).empty());
}

TEST(AssociationTest, OffsetIsAddedToTheEstimateStamps) {
  const Trajectory gt = AtSeconds({10.0, 11.0, 12.0});
  const Trajectory est = AtSeconds({0.0, 1.0, 2.005});
  EXPECT_TRUE(Associate(gt, est, Config(0.02)).empty());
  const auto pairs = Associate(gt, est, Config(0.02, 10.0));
  ASSERT_EQ(pairs.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(pairs[k].gt_index, k);
    EXPECT_EQ(pairs[k].est_index, k);
  }
  // A negative offset the other way round.
  EXPECT_EQ(Associate(est, gt, Config(0.02, -10.0)).size(), 3u);
}

TEST(AssociationTest, EmptyInputsGiveNoPairs) {
  EXPECT_TRUE(Associate(Trajectory(), AtSeconds({1.0}), Config(0.02)).empty());
  EXPECT_TRUE(Associate(AtSeconds({1.0}), Trajectory(), Config(0.02)).empty());
}

TEST(AssociationTest, ConfigRejectsANonPositiveOrHugeMaxDifference) {
  AssociationConfig c;
  EXPECT_TRUE(ValidateConfig(c, "associate").ok());
  c.max_difference_s = 0.0;
  const Status zero = ValidateConfig(c, "associate");
  EXPECT_FALSE(zero.ok());
  EXPECT_NE(zero.message().find("associate.max_difference"), std::string::npos) << zero.message();
  c.max_difference_s = 11.0;
  EXPECT_FALSE(ValidateConfig(c, "associate").ok());
}

}  // namespace
}  // namespace locstudio
