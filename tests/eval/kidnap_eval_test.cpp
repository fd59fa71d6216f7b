// EvaluateKidnaps on hand-made trajectories: the recovery time, the hold,
// the 2 s deadline, false relocalizations and triggers while tracking.

#include "engine/eval/kidnap_eval.h"

#include <gtest/gtest.h>

namespace locstudio {
namespace {

// Ground truth: the robot at (0, 0) until 10 s, then at (5, 0), 10 Hz.
Trajectory Truth() {
  Trajectory gt;
  for (int i = 0; i <= 300; ++i) {
    const double t = i * 0.1;
    gt.Add(SecondsToStamp(t), t < 10.0 ? Pose2(0, 0, 0) : Pose2(5, 0, 0));
  }
  return gt;
}

// An estimate at (0, 0) until `back_s`, then at (5 + offset, 0).
Trajectory Estimate(double back_s, double offset = 0.0) {
  Trajectory est;
  for (int i = 0; i <= 300; ++i) {
    const double t = i * 0.1;
    est.Add(SecondsToStamp(t), t < back_s ? Pose2(0, 0, 0) : Pose2(5 + offset, 0, 0));
  }
  return est;
}

const std::vector<Kidnap> kKidnaps = {{SecondsToStamp(10.0), Pose2(0, 0, 0), Pose2(5, 0, M_PI / 2)}};

TEST(KidnapEvalTest, RecoveryTimeFromTheKidnapToTheEstimateThatHolds) {
  const KidnapEvaluation e = EvaluateKidnaps(Truth(), Estimate(11.5), kKidnaps, {});
  ASSERT_EQ(e.kidnaps.size(), 1u);
  EXPECT_TRUE(e.kidnaps[0].recovered);
  EXPECT_NEAR(e.kidnaps[0].recovery_s, 1.5, 1e-6);
  EXPECT_TRUE(e.kidnaps[0].true_positive);
  EXPECT_NEAR(e.kidnaps[0].kidnap.translation_m(), 5.0, 1e-9);
  EXPECT_NEAR(e.kidnaps[0].kidnap.rotation_deg(), 90.0, 1e-9);
  EXPECT_EQ(e.true_positives(), 1);
}

TEST(KidnapEvalTest, LateRecoveryIsNoTruePositive) {
  const KidnapEvaluation e = EvaluateKidnaps(Truth(), Estimate(12.5), kKidnaps, {});
  EXPECT_TRUE(e.kidnaps[0].recovered);
  EXPECT_NEAR(e.kidnaps[0].recovery_s, 2.5, 1e-6);
  EXPECT_FALSE(e.kidnaps[0].true_positive);
}

TEST(KidnapEvalTest, AnEstimateOutsideTheToleranceNeverRecovers) {
  // 0.35 m off: outside 0.3 m.
  const KidnapEvaluation e = EvaluateKidnaps(Truth(), Estimate(11.0, 0.35), kKidnaps, {});
  EXPECT_FALSE(e.kidnaps[0].recovered);
  EXPECT_FALSE(e.kidnaps[0].true_positive);
  // 0.25 m off: inside.
  EXPECT_TRUE(EvaluateKidnaps(Truth(), Estimate(11.0, 0.25), kKidnaps, {}).kidnaps[0].true_positive);
}

TEST(KidnapEvalTest, APassThroughTheToleranceShorterThanTheHoldDoesNotCount) {
  Trajectory est;
  for (int i = 0; i <= 300; ++i) {
    const double t = i * 0.1;
    // Right for 0.5 s at 10.5-11.0 s, wrong again, right from 13.0 s on.
    const bool right = (t >= 10.5 && t < 11.0) || t >= 13.0;
    est.Add(SecondsToStamp(t), t < 10.0 ? Pose2(0, 0, 0) : right ? Pose2(5, 0, 0) : Pose2(2, 0, 0));
  }
  const KidnapEvaluation e = EvaluateKidnaps(Truth(), est, kKidnaps, {});
  EXPECT_NEAR(e.kidnaps[0].recovery_s, 3.0, 1e-6);
}

TEST(KidnapEvalTest, AttemptsJudgedAgainstTheTruth) {
  const std::vector<RelocEventRecord> attempts = {
      {SecondsToStamp(5.0), false, Pose2(3, 0, 0)},    // while tracking, refused
      {SecondsToStamp(10.4), true, Pose2(1, 1, 0)},    // accepted, wrong: a false relocalization
      {SecondsToStamp(10.8), true, Pose2(5.1, 0, 0)},  // accepted, right
  };
  const KidnapEvaluation e = EvaluateKidnaps(Truth(), Estimate(10.9), kKidnaps, attempts);
  EXPECT_EQ(e.attempts, 3);
  EXPECT_EQ(e.accepted, 2);
  EXPECT_EQ(e.false_relocalizations, 1);
  EXPECT_EQ(e.triggers_while_tracking, 1);  // the one at 5 s: the estimate was right
  EXPECT_NEAR(e.kidnaps[0].accepted_s, 0.8, 1e-6);
}

TEST(KidnapEvalTest, GlobalStartTimedFromTheFirstEstimate) {
  Trajectory est;
  for (int i = 0; i <= 90; ++i) {
    const double t = i * 0.1;
    est.Add(SecondsToStamp(t), t < 3.0 ? Pose2(4, 4, 0) : Pose2(0, 0, 0));
  }
  const KidnapOutcome o = EvaluateGlobalStart(Truth(), est, kKidnaps);
  EXPECT_TRUE(o.recovered);
  EXPECT_NEAR(o.recovery_s, 3.0, 1e-6);
}

}  // namespace
}  // namespace locstudio
