// The VO + IMU EKF of "Accurate 3D Localization Using RGB-TOF Camera and IMU
// for Industrial Mobile Robots", Sec. 4: Table I's masks, the Joseph form of
// Eq. 32, the process model's Jacobian, the 2-D mode, and the filter's
// consistency (NIS within chi-square bounds, Bar-Shalom et al., "Estimation
// with Applications to Tracking and Navigation", Sec. 5.4).

#include "engine/fusion/vio_ekf.h"

#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "engine/core/config.h"
#include "engine/core/pose.h"
#include "engine/core/rng.h"

namespace locstudio {
namespace {

using State = VioEkf::State;
using Covariance = VioEkf::Covariance;

// Chi-square quantile by the Wilson-Hilferty approximation (relative error
// well below 1e-3 for the hundreds of degrees of freedom used here).
double ChiSquareQuantile(double dof, double z_score) {
  const double h = 2.0 / (9.0 * dof);
  return dof * std::pow(1.0 - h + z_score * std::sqrt(h), 3);
}
constexpr double kZ975 = 1.959963985;

StateMask MaskOf(std::initializer_list<int> ones) {
  StateMask m{};
  for (int i : ones) m[static_cast<std::size_t>(i)] = true;
  return m;
}

TEST(VioEkfMasksTest, DefaultsAreTableI) {
  // Table I of the paper: the VO measures x y z roll pitch yaw, vx vy vz and
  // ax ay az; the IMU the three angular rates.
  const VioEkfConfig config;
  auto vo = ParseStateMask(config.vo_mask, "vo_mask");
  auto imu = ParseStateMask(config.imu_mask, "imu_mask");
  ASSERT_TRUE(vo.ok() && imu.ok());
  const StateMask vo_expected = {1, 1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 1, 1, 1};
  const StateMask imu_expected = {0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 0, 0, 0};
  EXPECT_EQ(*vo, vo_expected);
  EXPECT_EQ(*imu, imu_expected);
  EXPECT_EQ(config.vo_mask, "1 1 1 1 1 1 1 1 1 0 0 0 1 1 1");
  EXPECT_EQ(config.imu_mask, "0 0 0 0 0 0 0 0 0 1 1 1 0 0 0");
  EXPECT_TRUE(ValidateConfig(config, "vio_ekf").ok());
}

TEST(VioEkfMasksTest, MalformedMasksAreRejectedNamingTheField) {
  VioEkfConfig config;
  config.vo_mask = "1 1 1 1 1 1 1 1 1 0 0 0 1 1";  // 14 entries
  Status s = ValidateConfig(config, "vio_ekf");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("vio_ekf.vo_mask"), std::string::npos) << s.message();
  config.vo_mask = "1 1 1 1 1 1 1 1 1 0 0 0 1 1 2";
  EXPECT_FALSE(ValidateConfig(config, "vio_ekf").ok());
  config = VioEkfConfig{};
  config.imu_mask = "1 0 0 0 0 0 0 0 0 1 1 1 0 0 0";  // an IMU does not measure x
  s = ValidateConfig(config, "vio_ekf");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("imu_mask"), std::string::npos) << s.message();
  // The field table reaches the masks for --set.
  config = VioEkfConfig{};
  ConfigView view = Bind("vio_ekf", config);
  ASSERT_TRUE(view.SetFromText("imu_mask", "0 0 0 0 0 0 0 0 0 0 0 1 0 0 0").ok());
  EXPECT_EQ(config.imu_mask, "0 0 0 0 0 0 0 0 0 0 0 1 0 0 0");
}

Covariance RandomSpd(Rng& rng, double scale) {
  Covariance a;
  for (int i = 0; i < a.size(); ++i) a.data()[i] = rng.Gaussian(0.0, scale);
  return a * a.transpose() + 0.01 * Covariance::Identity();
}

TEST(VioEkfUpdateTest, JosephFormEqualsTheStandardFormForTheOptimalGainAndStaysPositiveDefinite) {
  Rng rng(7);
  const Covariance P0 = RandomSpd(rng, 0.3);
  State x0 = State::Zero();
  x0(VioEkf::kYaw) = 3.1;
  VioEkf ekf(State::Constant(0.01), false);
  ekf.Reset(x0, P0);
  const StateMask mask = MaskOf({0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 13, 14});
  const Covariance R = RandomSpd(rng, 0.1);
  State z = x0;
  z(VioEkf::kYaw) = -3.1;  // 0.083 rad away across the wrap
  z(VioEkf::kX) = 0.5;
  const EkfUpdateResult r = ekf.Update(z, mask, R);
  ASSERT_TRUE(r.applied);
  EXPECT_EQ(r.dim, 12);

  // By hand: H selects the mask's rows; K = P H^T (H P H^T + R)^-1;
  // the standard form (I - K H) P.
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(12, 15);
  std::vector<int> idx;
  for (int i = 0; i < 15; ++i) {
    if (mask[static_cast<std::size_t>(i)]) idx.push_back(i);
  }
  Eigen::MatrixXd Rm(12, 12);
  for (int a = 0; a < 12; ++a) {
    H(a, idx[static_cast<std::size_t>(a)]) = 1.0;
    for (int b = 0; b < 12; ++b) Rm(a, b) = R(idx[static_cast<std::size_t>(a)], idx[static_cast<std::size_t>(b)]);
  }
  const Eigen::MatrixXd S = H * P0 * H.transpose() + Rm;
  const Eigen::MatrixXd K = P0 * H.transpose() * S.inverse();
  const Eigen::MatrixXd standard = (Eigen::MatrixXd::Identity(15, 15) - K * H) * P0;
  EXPECT_LT((ekf.covariance() - standard).norm(), 1e-9 * P0.norm());
  Eigen::VectorXd y = H * (z - x0);
  y(5) = 2.0 * M_PI - 6.2;  // the wrapped yaw innovation
  EXPECT_NEAR(r.nis, y.dot(S.ldlt().solve(y)), 1e-9);
  EXPECT_NEAR(ekf.state()(VioEkf::kYaw), NormalizeAngle(3.1 + (K * y)(5)), 1e-12);

  // Many precise updates: P stays symmetric and positive definite.
  const Covariance tiny = Covariance::Identity() * 1e-10;
  for (int k = 0; k < 200; ++k) {
    ekf.Predict(0.01);
    ekf.Update(ekf.state(), mask, tiny);
  }
  const Covariance& P = ekf.covariance();
  EXPECT_EQ((P - P.transpose()).norm(), 0.0);
  Eigen::SelfAdjointEigenSolver<Covariance> eig(P);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
}

TEST(VioEkfPredictTest, JacobianMatchesFiniteDifferencesOfTheProcessModel) {
  State x;
  x << 1.0, -2.0, 0.3, 0.2, -0.3, 2.5, 0.7, -0.2, 0.1, 0.3, -0.4, 0.6, 0.5, -0.6, 0.2;
  const double dt = 0.05;
  const Covariance F = VioEkf::Jacobian(x, dt);
  for (int j = 0; j < kEkfStateSize; ++j) {
    const double h = 1e-6;
    State xp = x, xm = x;
    xp(j) += h;
    xm(j) -= h;
    const State col = (VioEkf::Propagate(xp, dt) - VioEkf::Propagate(xm, dt)) / (2.0 * h);
    EXPECT_LT((F.col(j) - col).norm(), 1e-7) << "column " << j;
  }
}

TEST(VioEkfTwoDTest, HoldsZRollPitchAndTheirRatesAtZero) {
  VioEkf ekf(State::Constant(0.1), /*two_d_mode=*/true);
  State x0 = State::Constant(0.2);
  ekf.Reset(x0, Covariance::Identity());
  for (int i = 0; i < kEkfStateSize; ++i) {
    if (VioEkf::HeldIn2d(i)) {
      EXPECT_EQ(ekf.state()(i), 0.0) << i;
    }
  }
  const auto vo = ParseStateMask(kTableIVoMask, "vo");
  State z = State::Constant(1.0);  // claims z, roll, pitch of 1
  for (int k = 0; k < 20; ++k) {
    ekf.Predict(0.1);
    const EkfUpdateResult r = ekf.Update(z, *vo, Covariance::Identity() * 0.01);
    EXPECT_EQ(r.dim, 7);  // x y yaw vx vy ax ay
  }
  const int held[] = {VioEkf::kZ,     VioEkf::kRoll,   VioEkf::kPitch, VioEkf::kVz,
                      VioEkf::kVRoll, VioEkf::kVPitch, VioEkf::kAz};
  for (int i : held) {
    EXPECT_EQ(ekf.state()(i), 0.0) << i;
    EXPECT_EQ(ekf.covariance().row(i).norm(), 0.0) << i;
  }
  EXPECT_NEAR(ekf.state()(VioEkf::kX), 1.0, 0.2);  // the planar states did follow
  EXPECT_NEAR(ekf.state()(VioEkf::kYaw), 1.0, 0.05);
}

// Constant-velocity motion (forward speed and yaw rate constant, so the
// truth follows the process model exactly) measured with known Gaussian
// noise by a 10 Hz VO (Table I's 12 components) and a 100 Hz gyro; the
// filter starts at the truth plus a draw from its own P_0, with a negligible
// process noise. For each VO step k, N * mean NIS_k ~ chi-square(N * 12).
struct NisRun {
  std::vector<double> vo_mean_nis;  // per VO step, over the runs
  double vo_total = 0.0;            // sum over every VO update
  double imu_total = 0.0;
  int vo_updates = 0;
  int imu_updates = 0;
};

NisRun RunConsistency(int runs, double r_scale) {
  VioEkfConfig config;
  config.q_position = config.q_orientation = config.q_linear_velocity = 1e-9;
  config.q_angular_velocity = config.q_linear_acceleration = 1e-9;
  const Covariance R_vo = VoCovarianceOf(config);
  const Covariance R_imu = ImuCovarianceOf(config);
  const Covariance P0 = InitialCovarianceOf(config);
  const StateMask vo_mask = *ParseStateMask(config.vo_mask, "vo");
  const StateMask imu_mask = *ParseStateMask(config.imu_mask, "imu");
  const Eigen::LLT<Covariance> p0_chol(P0);
  constexpr int kVoSteps = 40, kImuPerVo = 10;
  constexpr double kDt = 0.01;
  NisRun out;
  out.vo_mean_nis.assign(kVoSteps, 0.0);
  Rng rng(2024);
  for (int run = 0; run < runs; ++run) {
    State truth = State::Zero();
    truth(VioEkf::kVx) = 0.8;
    truth(VioEkf::kVYaw) = 0.3;
    State e;
    for (int i = 0; i < kEkfStateSize; ++i) e(i) = rng.Gaussian(0.0, 1.0);
    VioEkf ekf(ProcessNoiseOf(config), false);
    ekf.Reset(truth + p0_chol.matrixL() * e, P0);
    for (int k = 0; k < kVoSteps; ++k) {
      for (int j = 0; j < kImuPerVo; ++j) {
        truth = VioEkf::Propagate(truth, kDt);
        ekf.Predict(kDt);
        State z = truth;
        for (int i = VioEkf::kVRoll; i <= VioEkf::kVYaw; ++i) z(i) += rng.Gaussian(0.0, std::sqrt(R_imu(i, i)));
        const EkfUpdateResult r = ekf.Update(z, imu_mask, R_imu * r_scale);
        out.imu_total += r.nis;
        ++out.imu_updates;
      }
      State z = truth;
      for (int i = 0; i < kEkfStateSize; ++i) z(i) += rng.Gaussian(0.0, std::sqrt(R_vo(i, i)));
      const EkfUpdateResult r = ekf.Update(z, vo_mask, R_vo * r_scale);
      EXPECT_EQ(r.dim, 12);
      out.vo_mean_nis[static_cast<std::size_t>(k)] += r.nis / runs;
      out.vo_total += r.nis;
      ++out.vo_updates;
    }
  }
  return out;
}

TEST(VioEkfConsistencyTest, AverageNisLiesWithinTheChiSquare95PercentBounds) {
  constexpr int kRuns = 50;
  const NisRun run = RunConsistency(kRuns, 1.0);
  // Per VO step (Bar-Shalom's N-run average): about 95 % of the steps inside.
  const double lo = ChiSquareQuantile(kRuns * 12, -kZ975) / kRuns;
  const double hi = ChiSquareQuantile(kRuns * 12, kZ975) / kRuns;
  int inside = 0;
  for (double nis : run.vo_mean_nis) inside += nis >= lo && nis <= hi ? 1 : 0;
  EXPECT_GE(inside, static_cast<int>(0.85 * static_cast<double>(run.vo_mean_nis.size())))
      << "bounds [" << lo << ", " << hi << "]";
  std::printf(
      "mean NIS: VO %.3f (dim 12, %d updates), gyro %.3f (dim 3, %d updates); %d of %zu VO steps within "
      "[%.2f, %.2f]\n",
      run.vo_total / run.vo_updates, run.vo_updates, run.imu_total / run.imu_updates, run.imu_updates, inside,
      run.vo_mean_nis.size(), lo, hi);
  // Over every update: the mean NIS of the VO (12-d) and of the gyro (3-d).
  const double vo_dof = 12.0 * run.vo_updates;
  EXPECT_GE(run.vo_total, ChiSquareQuantile(vo_dof, -kZ975));
  EXPECT_LE(run.vo_total, ChiSquareQuantile(vo_dof, kZ975));
  const double imu_dof = 3.0 * run.imu_updates;
  EXPECT_GE(run.imu_total, ChiSquareQuantile(imu_dof, -kZ975));
  EXPECT_LE(run.imu_total, ChiSquareQuantile(imu_dof, kZ975));
}

TEST(VioEkfConsistencyTest, AnOverconfidentFilterFailsTheSameBounds) {
  // R a quarter of the true noise: NIS about four times its dimension.
  constexpr int kRuns = 10;
  const NisRun run = RunConsistency(kRuns, 0.25);
  const double vo_dof = 12.0 * run.vo_updates;
  EXPECT_GT(run.vo_total, 2.0 * ChiSquareQuantile(vo_dof, kZ975));
}

}  // namespace
}  // namespace locstudio
