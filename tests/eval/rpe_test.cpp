#include <gtest/gtest.h>

#include <cmath>

#include "engine/eval/evaluation.h"

namespace locstudio {
namespace {

Pose3 At(double x, double y, double yaw = 0.0) { return Pose3::FromPose2(Pose2(x, y, yaw)); }

Trajectory Along(const std::vector<double>& stamps_s, const std::vector<double>& xs) {
  Trajectory t;
  for (std::size_t i = 0; i < stamps_s.size(); ++i) t.Add(SecondsToStamp(stamps_s[i]), At(xs[i], 0.0));
  return t;
}

EvaluationConfig Delta(double delta, const char* unit) {
  EvaluationConfig c;
  c.rpe_delta = delta;
  c.rpe_delta_unit = unit;
  return c;
}

TEST(RpeTest, SecondsPairEachPoseWithTheOneADeltaLaterAndDropPairsEndingAtTheLastPose) {
  // Steps of 1.1, 1.2, 1.3, 1.4 m against 1 m: errors 0.1, 0.2, 0.3; the
  // pair (3, 4) ends at the last pose and is dropped, as evaluate_rpe.py does.
  const Trajectory gt = Along({0, 1, 2, 3, 4}, {0, 1, 2, 3, 4});
  const Trajectory est = Along({0, 1, 2, 3, 4}, {0, 1.1, 2.3, 3.6, 5.0});
  const auto rpe = ComputeRpe(gt, est, Delta(1.0, "s"));
  ASSERT_TRUE(rpe.ok()) << rpe.status().ToString();
  ASSERT_EQ(rpe->pairs, 3u);
  EXPECT_NEAR(rpe->translation_errors_m[0], 0.1, 1e-12);
  EXPECT_NEAR(rpe->translation_errors_m[1], 0.2, 1e-12);
  EXPECT_NEAR(rpe->translation_errors_m[2], 0.3, 1e-12);
  EXPECT_NEAR(rpe->translation_m.rmse, std::sqrt(0.14 / 3.0), 1e-12);
  EXPECT_EQ(rpe->stamps[1], SecondsToStamp(1));
  EXPECT_EQ(rpe->rotation_deg.max, 0.0);
  // delta 2 s: pairs (0, 2) and (1, 3) only.
  const auto two = ComputeRpe(gt, est, Delta(2.0, "s"));
  ASSERT_TRUE(two.ok());
  ASSERT_EQ(two->pairs, 2u);
  EXPECT_NEAR(two->translation_errors_m[0], 0.3, 1e-12);
  EXPECT_NEAR(two->translation_errors_m[1], 0.5, 1e-12);
}

TEST(RpeTest, SecondsTakeTheClosestPoseToStampPlusDelta) {
  // Irregular estimate stamps: 0 + 1 s is closest to 0.9, 0.9 + 1 s to 2.0.
  const Trajectory gt = Along({0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0}, {0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0});
  const Trajectory est = Along({0, 0.9, 2.0, 3.0}, {0, 0.9, 2.0, 3.0});
  const auto rpe = ComputeRpe(gt, est, Delta(1.0, "s"));
  ASSERT_TRUE(rpe.ok());
  ASSERT_EQ(rpe->pairs, 2u);
  EXPECT_EQ(rpe->stamps[0], 0);
  EXPECT_EQ(rpe->stamps[1], SecondsToStamp(0.9));
  // gt 0.9 -> closest gt 1.0 (0.1 s away, within 2 x 0.5 s): the gt motion is
  // 1.0 m for an estimated 0.9 m, then 1.0 m (gt 1.0 -> 2.0) for 1.1 m.
  EXPECT_NEAR(rpe->translation_errors_m[0], 0.1, 1e-12);
  EXPECT_NEAR(rpe->translation_errors_m[1], 0.1, 1e-12);
}

TEST(RpeTest, ErrorIsComposedAsTheBenchmarkScriptComposesIt) {
  // est turns 90 deg while moving 1 m along x; gt only moves. evaluate_rpe.py
  // takes E = (est_i^-1 est_j) (gt_i^-1 gt_j)^-1: translation (1,0) - R90 (1,0)
  // = (1, -1), i.e. sqrt(2) m, and a 90 deg rotation.
  Trajectory gt, est;
  for (int i = 0; i < 3; ++i) gt.Add(SecondsToStamp(i), At(i, 0));
  est.Add(0, At(0, 0));
  est.Add(SecondsToStamp(1), At(1, 0, M_PI / 2));
  est.Add(SecondsToStamp(2), At(1, 1, M_PI / 2));
  const auto rpe = ComputeRpe(gt, est, Delta(1.0, "s"));
  ASSERT_TRUE(rpe.ok());
  ASSERT_EQ(rpe->pairs, 1u);
  EXPECT_NEAR(rpe->translation_errors_m[0], std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(rpe->rotation_errors_deg[0], 90.0, 1e-9);
}

TEST(RpeTest, FramesPairPosesDeltaFramesApart) {
  const std::vector<double> stamps{0, 0.1, 0.2, 0.3, 0.4, 0.5};
  const Trajectory gt = Along(stamps, {0, 1, 2, 3, 4, 5});
  const Trajectory est = Along(stamps, {0, 1, 2, 3.5, 4, 5});
  // Pairs (0,2) (1,3) (2,4); (3,5) ends at the last pose.
  const auto rpe = ComputeRpe(gt, est, Delta(2, "f"));
  ASSERT_TRUE(rpe.ok());
  ASSERT_EQ(rpe->pairs, 3u);
  EXPECT_NEAR(rpe->translation_errors_m[0], 0.0, 1e-12);
  EXPECT_NEAR(rpe->translation_errors_m[1], 0.5, 1e-12);
  EXPECT_NEAR(rpe->translation_errors_m[2], 0.0, 1e-12);
  EXPECT_EQ(rpe->stamps[2], SecondsToStamp(0.2));
  EXPECT_EQ(ComputeRpe(gt, est, Delta(1, "f"))->pairs, 4u);
}

TEST(RpeTest, MetresPairEachPoseWithTheFirstOneADeltaOfPathLater) {
  // Path lengths 0, 0.5, 0.75, 1.5, 1.75, 2.75 (exact in binary); gt moves
  // twice as far, so each error is the estimated segment length.
  const std::vector<double> stamps{0, 1, 2, 3, 4, 5};
  const Trajectory est = Along(stamps, {0, 0.5, 0.75, 1.5, 1.75, 2.75});
  const Trajectory gt = Along(stamps, {0, 1.0, 1.5, 3.0, 3.5, 5.5});
  const auto rpe = ComputeRpe(gt, est, Delta(1.0, "m"));
  ASSERT_TRUE(rpe.ok()) << rpe.status().ToString();
  // (0,3) 1.5 m, (1,3) 1.0 m, (2,4) 1.0 m, (3,5) 1.25 m, (4,5) 1.0 m.
  const std::vector<double> expected{1.5, 1.0, 1.0, 1.25, 1.0};
  ASSERT_EQ(rpe->pairs, expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) EXPECT_NEAR(rpe->translation_errors_m[k], expected[k], 1e-12) << k;
  EXPECT_EQ(rpe->stamps[4], SecondsToStamp(4));
  EXPECT_FALSE(ComputeRpe(gt, est, Delta(10.0, "m")).ok());  // no pose is 10 m along
}

TEST(RpeTest, PairsWithoutGroundTruthNearbyAreDropped) {
  // gt at 10 Hz up to 2 s (gap limit 0.2 s), estimate every 0.5 s up to 3 s:
  // (1.5 s, 2.5 s) has no gt near 2.5 s.
  std::vector<double> gs, gx;
  for (int i = 0; i <= 20; ++i) {
    gs.push_back(0.1 * i);
    gx.push_back(0.1 * i);
  }
  const Trajectory gt = Along(gs, gx);
  const Trajectory est = Along({0, 0.5, 1, 1.5, 2, 2.5, 3}, {0, 0.5, 1, 1.5, 2, 2.5, 3});
  const auto rpe = ComputeRpe(gt, est, Delta(1.0, "s"));
  ASSERT_TRUE(rpe.ok());
  EXPECT_EQ(rpe->pairs, 3u);
  EXPECT_LT(rpe->translation_m.max, 1e-9);
  const Trajectory far = Along({100, 101, 102}, {0, 1, 2});
  const auto none = ComputeRpe(gt, far, Delta(1.0, "s"));
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.status().message().find("median ground-truth period"), std::string::npos);
  EXPECT_FALSE(ComputeRpe(gt, Along({0}, {0}), Delta(1.0, "s")).ok());
}

TEST(RpeTest, Sim3ScalesTheEstimatedMotionFirst) {
  std::vector<double> s, x, half;
  for (int i = 0; i <= 10; ++i) {
    s.push_back(i);
    x.push_back(i * i * 0.1);
    half.push_back(i * i * 0.05);
  }
  const Trajectory gt = Along(s, x);
  const Trajectory est = Along(s, half);
  EvaluationConfig c;
  EXPECT_GT(ComputeRpe(gt, est, c)->translation_m.max, 0.5);
  c.align = "sim3";
  const auto rpe = ComputeRpe(gt, est, c);
  ASSERT_TRUE(rpe.ok());
  EXPECT_LT(rpe->translation_m.max, 1e-9);
}

}  // namespace
}  // namespace locstudio
