// ComputeStats, ErrorTable, the evaluation config and ATE.
#include "engine/eval/evaluation.h"

#include <gtest/gtest.h>

#include <cmath>

namespace locstudio {
namespace {

Pose3 YawPose(double x, double y, double z, double yaw) {
  return {Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())), Eigen::Vector3d(x, y, z)};
}

// A wavy 3-D path with turning heading, 10 Hz for 10 s.
Trajectory Wavy() {
  Trajectory t;
  t.name = "gt";
  for (int i = 0; i <= 100; ++i) {
    const double s = 0.1 * i;
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3 * s, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(0.1 * std::sin(s), Eigen::Vector3d::UnitX()));
    t.Add(SecondsToStamp(s), Pose3(q, Eigen::Vector3d(std::cos(0.5 * s) * 3, std::sin(0.7 * s) * 2, 0.2 * s)));
  }
  return t;
}

// T * trajectory, stamps shifted by `shift_s`.
Trajectory Moved(const Trajectory& in, const Pose3& T, double shift_s) {
  Trajectory out;
  out.name = "est";
  for (const StampedPose& p : in) out.Add(p.stamp + SecondsToStamp(shift_s), T * p.pose);
  return out;
}

TEST(ErrorStatsTest, HandComputedFigures) {
  const ErrorStats s = ComputeStats({4.0, 1.0, 3.0, 2.0});
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);  // even count: mean of the middle two
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));  // population std, as numpy.std
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_DOUBLE_EQ(s.sse, 30.0);
  EXPECT_DOUBLE_EQ(ComputeStats({3.0, 1.0, 2.0}).median, 2.0);
  const ErrorStats none = ComputeStats({});
  EXPECT_EQ(none.count, 0u);
  EXPECT_EQ(none.rmse, 0.0);
}

TEST(ErrorTableTest, TakesMaxMeanRmsAndSseFromTheStats) {
  const ErrorTable t = FromStats(ComputeStats({1.0, 2.0, 3.0, 4.0}));
  EXPECT_DOUBLE_EQ(t.max, 4.0);
  EXPECT_DOUBLE_EQ(t.mean, 2.5);
  EXPECT_DOUBLE_EQ(t.rms, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(t.sse, 30.0);
  EXPECT_EQ(t.count, 4u);
  EXPECT_EQ(ErrorTable::FromStats(ComputeStats({0.5})).sse, 0.25);
}

TEST(EvaluationConfigTest, RangesAndCrossFieldChecksNameTheField) {
  EvaluationConfig c;
  EXPECT_TRUE(ValidateConfig(c, "evaluate").ok());
  c.align = "affine";
  EXPECT_NE(ValidateConfig(c, "evaluate").message().find("evaluate.align"), std::string::npos);
  c = EvaluationConfig();
  c.rpe_delta_unit = "f";
  c.rpe_delta = 1.5;
  const Status frames = ValidateConfig(c, "evaluate");
  ASSERT_FALSE(frames.ok());
  EXPECT_NE(frames.message().find("evaluate.rpe_delta"), std::string::npos) << frames.message();
  c = EvaluationConfig();
  c.rpe_delta = 0.0;
  EXPECT_FALSE(ValidateConfig(c, "evaluate").ok());
  c = EvaluationConfig();
  c.align_first_n = -1;
  EXPECT_FALSE(ValidateConfig(c, "evaluate").ok());
  // The computations refuse a bad config too.
  const Trajectory gt = Wavy();
  EXPECT_EQ(ComputeAte(gt, gt, c).status().code(), StatusCode::kInvalidArgument);
  EXPECT_FALSE(ComputeRpe(gt, gt, c).ok());
  EXPECT_FALSE(Evaluate(gt, gt, c).ok());
}

TEST(AteTest, NoAlignmentGivesThePlainDistances) {
  // Estimates 1, 2, 3, 4 m beside the ground truth: the stats of {1, 2, 3, 4}.
  Trajectory gt, est;
  for (int i = 0; i < 4; ++i) {
    gt.Add(SecondsToStamp(i), YawPose(i, 0, 0, 0));
    est.Add(SecondsToStamp(i + 0.01), YawPose(i, i + 1.0, 0, 0));
  }
  EvaluationConfig c;
  c.align = "none";
  const auto ate = ComputeAte(gt, est, c);
  ASSERT_TRUE(ate.ok()) << ate.status().ToString();
  EXPECT_EQ(ate->pairs, 4u);
  EXPECT_NEAR(ate->translation_m.rmse, std::sqrt(7.5), 1e-12);
  EXPECT_NEAR(ate->translation_m.median, 2.5, 1e-12);
  EXPECT_NEAR(ate->translation_m.std, std::sqrt(1.25), 1e-12);
  ASSERT_EQ(ate->errors_m.size(), 4u);
  EXPECT_NEAR(ate->errors_m[2], 3.0, 1e-12);
  EXPECT_EQ(ate->stamps[2], SecondsToStamp(2));  // the gt stamp of the pair
  EXPECT_EQ(ate->rotation_deg.max, 0.0);
}

TEST(AteTest, Se3AlignmentRemovesAKnownRigidMotion) {
  const Trajectory gt = Wavy();
  const Pose3 T(Eigen::Quaterniond(Eigen::AngleAxisd(1.2, Eigen::Vector3d(1, -2, 0.5).normalized())),
                Eigen::Vector3d(4, -3, 2));
  const Trajectory est = Moved(gt, T, 0.005);
  const auto ate = ComputeAte(gt, est, EvaluationConfig());
  ASSERT_TRUE(ate.ok()) << ate.status().ToString();
  EXPECT_EQ(ate->pairs, gt.size());
  EXPECT_LT(ate->translation_m.max, 1e-9);
  EXPECT_LT(ate->rotation_deg.max, 1e-6);
  EXPECT_LT((ate->alignment.T_gt_est * T).translation().norm(), 1e-9);  // T_gt_est = T^-1
  EvaluationConfig none;
  none.align = "none";
  EXPECT_GT(ComputeAte(gt, est, none)->translation_m.min, 1.0);
}

TEST(AteTest, Sim3RemovesScaleAndSe3CannotAsWell) {
  const Trajectory gt = Wavy();
  Trajectory est;
  for (const StampedPose& p : gt) est.Add(p.stamp, Pose3(p.pose.rotation(), 0.4 * p.pose.translation()));
  EvaluationConfig c;
  c.align = "sim3";
  const auto sim = ComputeAte(gt, est, c);
  ASSERT_TRUE(sim.ok());
  EXPECT_NEAR(sim->alignment.scale, 2.5, 1e-9);
  EXPECT_LT(sim->translation_m.max, 1e-9);
  EXPECT_GT(ComputeAte(gt, est, EvaluationConfig())->translation_m.rmse, 0.1);
}

TEST(AteTest, OriginOnlyAlignsTheFirstPoseExactly) {
  const Trajectory gt = Wavy();
  const Pose3 T = YawPose(1, 2, 3, 0.8);
  // The estimate is T * gt, then drifts sideways after the first pose.
  Trajectory est;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    est.Add(gt[i].stamp, T * (YawPose(0, 0.01 * static_cast<double>(i), 0, 0) * gt[i].pose));
  }
  EvaluationConfig c;
  c.align_first_n = 1;
  const auto ate = ComputeAte(gt, est, c);
  ASSERT_TRUE(ate.ok());
  EXPECT_EQ(ate->alignment.points_used, 1u);
  EXPECT_LT(ate->errors_m.front(), 1e-12);
  EXPECT_GT(ate->errors_m.back(), 0.5);
  EXPECT_LT(ate->rotation_deg.max, 1e-6);  // the drift is a translation only
  // Aligning on all pairs spreads the drift instead.
  EXPECT_GT(ComputeAte(gt, est, EvaluationConfig())->errors_m.front(), 1e-3);
}

TEST(AteTest, FirstNPositionsAlignOnTheStartOnly) {
  const Trajectory gt = Wavy();
  const Pose3 T = YawPose(-2, 5, 1, -2.0);
  Trajectory est;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    const double off = i < 10 ? 0.0 : 0.5;  // exact for the first 10, then 0.5 m off in z
    est.Add(gt[i].stamp, T * YawPose(0, 0, off, 0) * gt[i].pose);
  }
  EvaluationConfig c;
  c.align_first_n = 10;
  const auto ate = ComputeAte(gt, est, c);
  ASSERT_TRUE(ate.ok());
  EXPECT_EQ(ate->alignment.points_used, 10u);
  for (std::size_t i = 0; i < 10; ++i) EXPECT_LT(ate->errors_m[i], 1e-9) << i;
  EXPECT_NEAR(ate->errors_m.back(), 0.5, 1e-9);
  c.align_first_n = 100000;  // more than there are pairs: all of them
  EXPECT_EQ(ComputeAte(gt, est, c)->alignment.points_used, gt.size());
}

TEST(AteTest, DisjointClocksAndEmptyTrajectoriesAreErrors) {
  const Trajectory gt = Wavy();
  const Trajectory late = Moved(gt, Pose3(), 1000.0);
  const auto ate = ComputeAte(gt, late, EvaluationConfig());
  ASSERT_FALSE(ate.ok());
  EXPECT_NE(ate.status().message().find("offset"), std::string::npos) << ate.status().message();
  EvaluationConfig shifted;
  shifted.offset_s = -1000.0;
  EXPECT_TRUE(ComputeAte(gt, late, shifted).ok());
  EXPECT_FALSE(ComputeAte(gt, Trajectory(), EvaluationConfig()).ok());
  EXPECT_FALSE(ComputeAte(Trajectory(), gt, EvaluationConfig()).ok());
}

TEST(AteTest, OfPosesWithTheSameStampTheLastCounts) {
  // As the benchmark scripts, which read a file into a dict keyed by stamp.
  Trajectory gt, est;
  gt.Add(0, YawPose(0, 0, 0, 0));
  gt.Add(SecondsToStamp(1.0), YawPose(5, 5, 5, 0));
  gt.Add(SecondsToStamp(1.0), YawPose(1, 0, 0, 0));
  est.Add(0, YawPose(0, 1, 0, 0));
  est.Add(SecondsToStamp(1.0), YawPose(1, 1, 0, 0));
  EvaluationConfig c;
  c.align = "none";
  const auto ate = ComputeAte(gt, est, c);
  ASSERT_TRUE(ate.ok());
  EXPECT_EQ(ate->pairs, 2u);
  EXPECT_NEAR(ate->translation_m.max, 1.0, 1e-12);
}

}  // namespace
}  // namespace locstudio

namespace locstudio {
namespace {

// 30 m straight at 1 m/s, the estimate 1 % long: every 10 m of path its
// endpoint is 0.1 m ahead, whatever rpe_delta is set to.
TEST(DriftTest, DriftPer10MetresOfPath) {
  Trajectory gt, est;
  for (int i = 0; i <= 300; ++i) {
    const double x = 0.1 * i;
    gt.Add(SecondsToStamp(0.1 * i), YawPose(0, x, 0, 0));
    est.Add(SecondsToStamp(0.1 * i), YawPose(0, 1.01 * x, 0, 0));
  }
  EvaluationConfig config;
  config.align = "none";
  auto r = Evaluate(gt, est, config);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_GT(r->drift_10m_m.count, 150u);
  EXPECT_NEAR(r->drift_10m_m.mean, 0.1, 0.002);
  EXPECT_NEAR(r->drift_10m_m.max, 0.1, 0.002);
  // Shorter than 10 m: no drift figure.
  Trajectory short_gt, short_est;
  for (int i = 0; i <= 50; ++i) {
    short_gt.Add(SecondsToStamp(0.1 * i), YawPose(0, 0.1 * i, 0, 0));
    short_est.Add(SecondsToStamp(0.1 * i), YawPose(0, 0.1 * i, 0, 0));
  }
  auto s = Evaluate(short_gt, short_est, config);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->drift_10m_m.count, 0u);
}

}  // namespace
}  // namespace locstudio
