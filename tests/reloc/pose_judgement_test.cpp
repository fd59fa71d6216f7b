// The pose-update judgement, Eq. 5 of the relocalization paper (Sec. 6.3),
// on hand-computed cases: T_pose at the curve's ends and inside it, the
// linear case n = 1, the normalization of the GIST distances, and the
// accept / refuse decisions.

#include <gtest/gtest.h>

#include "engine/reloc/pose_judgement.h"

namespace locstudio {
namespace {

TEST(PoseJudgementTest, ThresholdFollowsEquationFive) {
  PoseJudgementConfig c;  // l_nrs 0.7, n 20: the paper's Fig. 7-8
  // s_map / (1 - l) * (d^n - l d^(n-1)) with s_map = 1000 m:
  EXPECT_NEAR(PoseThreshold(1.0, 1000.0, c), 1000.0, 1e-9);    // the whole map at d_nrs = 1
  EXPECT_NEAR(PoseThreshold(0.85, 1000.0, c), 22.7997, 1e-3);  // 1000/0.3 * 0.85^19 * 0.15
  EXPECT_NEAR(PoseThreshold(0.9, 1000.0, c), 90.0568, 1e-3);   // 1000/0.3 * 0.9^19 * 0.2
  EXPECT_EQ(PoseThreshold(0.7, 1000.0, c), 0.0);               // l_nrs itself
  EXPECT_EQ(PoseThreshold(0.5, 1000.0, c), 0.0);               // below: nothing
  EXPECT_NEAR(PoseThreshold(1.5, 1000.0, c), 1000.0, 1e-9);    // clamped to 1
  c.exponent = 1;                                              // linear
  EXPECT_NEAR(PoseThreshold(0.85, 1000.0, c), 500.0, 1e-9);    // 1000/0.3 * 0.15
  c.least_similarity = 0.0;
  EXPECT_NEAR(PoseThreshold(0.25, 80.0, c), 20.0, 1e-9);  // s_map * d
}

TEST(PoseJudgementTest, SimilaritiesAreOneMinusTheDistanceOverTheWorst) {
  const std::vector<double> d = NormalizedSimilarities({2.0, 4.0, 8.0});
  ASSERT_EQ(d.size(), 3u);
  EXPECT_DOUBLE_EQ(d[0], 0.75);
  EXPECT_DOUBLE_EQ(d[1], 0.5);
  EXPECT_DOUBLE_EQ(d[2], 0.0);
  EXPECT_DOUBLE_EQ(NormalizedSimilarities({0.0, 3.0})[0], 1.0);  // an identical image
  EXPECT_EQ(NormalizedSimilarities({0.0, 0.0}), (std::vector<double>{0.0, 0.0}));
  EXPECT_TRUE(NormalizedSimilarities({}).empty());
}

TEST(PoseJudgementTest, AcceptsOnlyJumpsBelowTheThreshold) {
  const PoseJudgementConfig c;
  const Pose2 candidate(3.0, 4.0, 0.0), here(0.0, 0.0, 1.0);  // 5 m apart
  // d_nrs 0.85: T_pose 22.8 m on a 1000 m map, 2.28 m on a 100 m one.
  PoseJudgement j = JudgePoseUpdate(candidate, &here, 0.85, 1000.0, c);
  EXPECT_TRUE(j.judged);
  EXPECT_NEAR(j.d_pose_m, 5.0, 1e-12);
  EXPECT_NEAR(j.t_pose_m, 22.7997, 1e-3);
  EXPECT_TRUE(j.accepted);
  j = JudgePoseUpdate(candidate, &here, 0.85, 100.0, c);
  EXPECT_NEAR(j.t_pose_m, 2.27997, 1e-4);
  EXPECT_FALSE(j.accepted);
  EXPECT_FALSE(j.below_least);
  // At or below l_nrs nothing is accepted, not even without a current pose.
  j = JudgePoseUpdate(candidate, nullptr, 0.7, 1000.0, c);
  EXPECT_TRUE(j.below_least);
  EXPECT_FALSE(j.accepted);
  // Without a current pose there is no judgement to make.
  j = JudgePoseUpdate(candidate, nullptr, 0.9, 1000.0, c);
  EXPECT_FALSE(j.judged);
  EXPECT_TRUE(j.accepted);
}

TEST(PoseJudgementTest, BadConfigsAreRefused) {
  PoseJudgementConfig c;
  EXPECT_TRUE(c.Validate().ok());
  c.least_similarity = 1.0;
  EXPECT_FALSE(c.Validate().ok());
  c = {};
  c.exponent = 0;
  EXPECT_FALSE(c.Validate().ok());
}

}  // namespace
}  // namespace locstudio
