#include "engine/eval/alignment.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/core/rng.h"

namespace locstudio {
namespace {

std::vector<Eigen::Vector3d> RandomPoints(std::uint64_t seed, std::size_t n = 50) {
  Rng rng(seed);
  std::vector<Eigen::Vector3d> p;
  for (std::size_t i = 0; i < n; ++i) p.emplace_back(rng.Uniform(-5, 5), rng.Uniform(-5, 5), rng.Uniform(-1, 1));
  return p;
}

Eigen::Quaterniond RandomRotation(Rng& rng) {
  Eigen::Quaterniond q(rng.Gaussian(0, 1), rng.Gaussian(0, 1), rng.Gaussian(0, 1), rng.Gaussian(0, 1));
  return q.normalized();
}

std::vector<Eigen::Vector3d> Transform(const std::vector<Eigen::Vector3d>& est, const Pose3& T, double scale) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : est) out.push_back(scale * (T.rotation() * p) + T.translation());
  return out;
}

double MaxResidual(const AlignmentResult& a, const std::vector<Eigen::Vector3d>& gt,
                   const std::vector<Eigen::Vector3d>& est) {
  double worst = 0.0;
  for (std::size_t i = 0; i < gt.size(); ++i) worst = std::max(worst, (ApplyAlignment(a, est[i]) - gt[i]).norm());
  return worst;
}

double RotationDistance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) { return a.angularDistance(b); }

TEST(AlignmentTest, Se3RecoversAKnownRigidTransform) {
  Rng rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const auto est = RandomPoints(100 + static_cast<std::uint64_t>(trial));
    const Pose3 T(RandomRotation(rng), Eigen::Vector3d(rng.Uniform(-10, 10), rng.Uniform(-10, 10), rng.Uniform(-3, 3)));
    const auto gt = Transform(est, T, 1.0);
    const auto a = Align(gt, est, AlignMode::kSE3);
    ASSERT_TRUE(a.ok()) << a.status().ToString();
    EXPECT_LT(MaxResidual(*a, gt, est), 1e-9);
    EXPECT_LT(RotationDistance(a->T_gt_est.rotation(), T.rotation()), 1e-10);
    EXPECT_LT((a->T_gt_est.translation() - T.translation()).norm(), 1e-9);
    EXPECT_EQ(a->scale, 1.0);
    EXPECT_EQ(a->points_used, est.size());
  }
}

TEST(AlignmentTest, Sim3RecoversScaleTwoAndAHalf) {
  Rng rng(11);
  const auto est = RandomPoints(5);
  const Pose3 T(RandomRotation(rng), Eigen::Vector3d(1.0, -2.0, 0.5));
  const auto gt = Transform(est, T, 2.5);
  const auto a = Align(gt, est, AlignMode::kSim3);
  ASSERT_TRUE(a.ok());
  EXPECT_NEAR(a->scale, 2.5, 1e-12);
  EXPECT_LT(MaxResidual(*a, gt, est), 1e-9);
  EXPECT_LT(RotationDistance(a->T_gt_est.rotation(), T.rotation()), 1e-10);
  EXPECT_LT((a->T_gt_est.translation() - T.translation()).norm(), 1e-9);
  // Without scale the same data cannot be fitted.
  const auto rigid = Align(gt, est, AlignMode::kSE3);
  ASSERT_TRUE(rigid.ok());
  EXPECT_GT(MaxResidual(*rigid, gt, est), 0.5);
}

TEST(AlignmentTest, Se2RecoversAPlanarTransformAndLeavesZAlone) {
  const auto est = RandomPoints(3);
  const Pose3 T = Pose3::FromPose2(Pose2(3.0, -1.5, 2.5));
  auto gt = Transform(est, T, 1.0);
  const auto a = Align(gt, est, AlignMode::kSE2);
  ASSERT_TRUE(a.ok());
  EXPECT_LT(MaxResidual(*a, gt, est), 1e-9);
  EXPECT_NEAR(a->T_gt_est.Yaw(), 2.5, 1e-12);
  EXPECT_NEAR(a->T_gt_est.translation().x(), 3.0, 1e-9);
  EXPECT_NEAR(a->T_gt_est.translation().y(), -1.5, 1e-9);
  // A height offset is not planar: se2 keeps it as error, se3 removes it.
  for (auto& p : gt) p.z() += 0.7;
  const auto planar = Align(gt, est, AlignMode::kSE2);
  ASSERT_TRUE(planar.ok());
  EXPECT_EQ(planar->T_gt_est.translation().z(), 0.0);
  EXPECT_NEAR(planar->T_gt_est.Yaw(), 2.5, 1e-12);
  for (std::size_t i = 0; i < gt.size(); ++i) EXPECT_NEAR(gt[i].z() - ApplyAlignment(*planar, est[i]).z(), 0.7, 1e-12);
  // A tilt is not recovered either: the rotation stays about z.
  const Eigen::Vector3d axis = planar->T_gt_est.rotation().vec().normalized();
  EXPECT_NEAR(std::abs(axis.z()), 1.0, 1e-12);
}

TEST(AlignmentTest, NoneLeavesTheEstimateWhereItIs) {
  const auto est = RandomPoints(4);
  const auto gt = Transform(est, Pose3::FromPose2(Pose2(1, 2, 0.3)), 1.0);
  const auto a = Align(gt, est, AlignMode::kNone);
  ASSERT_TRUE(a.ok());
  EXPECT_EQ(a->T_gt_est.translation(), Eigen::Vector3d::Zero());
  EXPECT_EQ(a->T_gt_est.rotation().coeffs(), Eigen::Quaterniond::Identity().coeffs());
  EXPECT_EQ(ApplyAlignment(*a, est[0]), est[0]);
}

TEST(AlignmentTest, FirstPoseAlignmentMakesTheFirstPosesCoincide) {
  const Pose3 gt0(Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized())),
                  Eigen::Vector3d(1, 2, 3));
  const Pose3 est0(Eigen::Quaterniond(Eigen::AngleAxisd(-1.0, Eigen::Vector3d::UnitZ())), Eigen::Vector3d(-4, 0, 1));
  const AlignmentResult se3 = AlignFirstPose(gt0, est0, AlignMode::kSE3);
  const Pose3 aligned = ApplyAlignment(se3, est0);
  EXPECT_LT((aligned.translation() - gt0.translation()).norm(), 1e-12);
  EXPECT_LT(aligned.rotation().angularDistance(gt0.rotation()), 1e-12);
  EXPECT_EQ(se3.points_used, 1u);
  // se2: the planar part only; x, y and yaw coincide, z is left as it is.
  const Pose3 gt_planar = Pose3::FromPose2(Pose2(5, 6, 1.0));
  const Pose3 est_planar(Eigen::Quaterniond(Eigen::AngleAxisd(-0.5, Eigen::Vector3d::UnitZ())),
                         Eigen::Vector3d(1, 1, 2));
  const Pose3 a2 = ApplyAlignment(AlignFirstPose(gt_planar, est_planar, AlignMode::kSE2), est_planar);
  EXPECT_NEAR(a2.translation().x(), 5.0, 1e-12);
  EXPECT_NEAR(a2.translation().y(), 6.0, 1e-12);
  EXPECT_NEAR(a2.translation().z(), 2.0, 1e-12);
  EXPECT_NEAR(a2.Yaw(), 1.0, 1e-12);
  const Pose3 a0 = ApplyAlignment(AlignFirstPose(gt0, est0, AlignMode::kNone), est0);
  EXPECT_EQ(a0.translation(), est0.translation());
}

TEST(AlignmentTest, BadInputsAreErrors) {
  const auto p = RandomPoints(1, 5);
  EXPECT_EQ(Align(p, {p.begin(), p.begin() + 4}, AlignMode::kSE3).status().code(), StatusCode::kInvalidArgument);
  EXPECT_FALSE(Align({}, {}, AlignMode::kSE3).ok());
  const std::vector<Eigen::Vector3d> same(5, Eigen::Vector3d(1, 1, 1));
  const auto sim = Align(p, same, AlignMode::kSim3);
  ASSERT_FALSE(sim.ok());
  EXPECT_NE(sim.status().message().find("sim3"), std::string::npos);
  // A single pair is a pure translation for se3.
  const auto one = Align({Eigen::Vector3d(1, 2, 3)}, {Eigen::Vector3d(0, 0, 0)}, AlignMode::kSE3);
  ASSERT_TRUE(one.ok());
  EXPECT_LT((one->T_gt_est.translation() - Eigen::Vector3d(1, 2, 3)).norm(), 1e-12);
}

TEST(AlignmentTest, ModesParseFromTheirNames) {
  for (AlignMode m : {AlignMode::kSE3, AlignMode::kSim3, AlignMode::kSE2, AlignMode::kNone}) {
    const auto parsed = ParseAlignMode(AlignModeName(m));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, m);
  }
  const auto bad = ParseAlignMode("SE3");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("se3, sim3, se2, none"), std::string::npos);
}

}  // namespace
}  // namespace locstudio
