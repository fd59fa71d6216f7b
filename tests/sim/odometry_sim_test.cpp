#include "engine/sim/odometry_sim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "engine/sim/simulator.h"
#include "tests/sim/sim_test_util.h"

namespace locstudio {
namespace {

constexpr int kSamples = 10000;

struct Stats {
  double mean = 0.0;
  double sigma = 0.0;
};

Stats StatsOf(const std::vector<double>& v) {
  double s = 0, s2 = 0;
  for (double x : v) s += x;
  const double n = static_cast<double>(v.size());
  const double mean = s / n;
  for (double x : v) s2 += (x - mean) * (x - mean);
  return {mean, std::sqrt(s2 / (n - 1))};
}

// The three parts of Table 5.6 recovered from a (noisy) increment.
struct Parts {
  double rot1, trans, rot2;
};
Parts Decompose(const Pose2& d) {
  const double trans = d.translation().norm();
  const double rot1 = std::atan2(d.y(), d.x());
  return {rot1, trans, AngleDiff(d.yaw(), rot1)};
}

void ExpectSigma(const std::vector<double>& errors, double expected, const char* what) {
  const Stats st = StatsOf(errors);
  EXPECT_NEAR(st.sigma, expected, 0.05 * expected) << what;
  EXPECT_NEAR(st.mean, 0.0, 4 * expected / std::sqrt(static_cast<double>(errors.size()))) << what;
}

OdometrySettings Alphas() {
  OdometrySettings s;
  s.alpha1 = 0.01;
  s.alpha2 = 0.02;
  s.alpha3 = 0.03;
  s.alpha4 = 0.04;
  return s;
}

TEST(OdometrySimTest, NoiseOfAGeneralIncrementFollowsTable56) {
  const OdometrySettings s = Alphas();
  OdometrySim sim(s, 3);
  // Large enough a step that the noisy translation stays positive (so the
  // parts can be recovered from the noisy pose).
  const Pose2 truth(0.2, 0.02, 0.1);
  const Parts t = Decompose(truth);
  std::vector<double> e_rot1, e_trans, e_rot2;
  for (int i = 0; i < kSamples; ++i) {
    const Parts n = Decompose(sim.SampleIncrement(truth));
    e_rot1.push_back(n.rot1 - t.rot1);
    e_trans.push_back(n.trans - t.trans);
    e_rot2.push_back(n.rot2 - t.rot2);
  }
  ExpectSigma(e_rot1, std::sqrt(s.alpha1 * t.rot1 * t.rot1 + s.alpha2 * t.trans * t.trans), "rot1");
  ExpectSigma(e_trans, std::sqrt(s.alpha3 * t.trans * t.trans + s.alpha4 * (t.rot1 * t.rot1 + t.rot2 * t.rot2)),
              "trans");
  ExpectSigma(e_rot2, std::sqrt(s.alpha1 * t.rot2 * t.rot2 + s.alpha2 * t.trans * t.trans), "rot2");
}

TEST(OdometrySimTest, TurningInPlaceGivesRotationNoiseAndTranslationFromAlpha4) {
  const OdometrySettings s = Alphas();
  OdometrySim sim(s, 4);
  const Pose2 truth(0.0, 0.0, 0.1);
  std::vector<double> e_x, e_y, e_yaw;
  for (int i = 0; i < kSamples; ++i) {
    const Pose2 n = sim.SampleIncrement(truth);
    e_x.push_back(n.x());  // rot1 = 0 exactly, so all translation noise lies along x
    e_y.push_back(n.y());
    e_yaw.push_back(n.yaw() - 0.1);
  }
  ExpectSigma(e_x, std::sqrt(s.alpha4) * 0.1, "translation");
  ExpectSigma(e_yaw, std::sqrt(s.alpha1) * 0.1, "rotation");
  EXPECT_EQ(StatsOf(e_y).sigma, 0.0);
}

TEST(OdometrySimTest, NoiseFreeOdometryChainsTheTrueIncrements) {
  OdometrySettings s;
  s.alpha1 = s.alpha2 = s.alpha3 = s.alpha4 = 0.0;
  OdometrySim sim(s, 1);
  const Odometry a = sim.Step(10, Pose2(1.0, 0.0, M_PI / 2), 0.5);
  const Odometry b = sim.Step(20, Pose2(1.0, 0.0, 0.0), 0.5);
  EXPECT_NEAR(b.T_odom_base.x(), 1.0, 1e-12);
  EXPECT_NEAR(b.T_odom_base.y(), 1.0, 1e-12);
  EXPECT_NEAR(b.T_odom_base.yaw(), M_PI / 2, 1e-12);
  EXPECT_NEAR(a.v_mps, 2.0, 1e-12);
  EXPECT_NEAR(a.omega_rps, M_PI, 1e-12);
}

TEST(OdometrySimTest, LoggedOdometryDriftsAsConfiguredAlongAStraightCorridor) {
  // 120 m of corridor driven at 1 m/s, odometry and ground truth at 100 Hz:
  // >10 000 increments of 1 cm at cruise speed.
  Scenario sc;
  sc.settings.duration_s = 125.0;
  sc.walls = {{{-1, -1}, {122, -1}, ""}, {{-1, 1}, {122, 1}, ""}};
  sc.waypoints = {{0, 0, 1.0, 0}, {121, 0, 1.0, 0}};
  sc.robot.max_accel_mps2 = 1.0;
  sc.lidar.enabled = false;
  sc.imu.enabled = false;
  sc.odometry = Alphas();
  sc.odometry.rate_hz = 100.0;
  sc.settings.ground_truth_rate_hz = 100.0;
  auto r = Simulate(sc);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const auto odom = r->log.All<Odometry>();
  const auto truth = r->log.All<GroundTruthPose>();
  ASSERT_EQ(odom.size(), truth.size());
  std::vector<double> e_trans, e_yaw;
  for (std::size_t i = 1; i < odom.size(); ++i) {
    ASSERT_EQ(odom[i]->stamp, truth[i]->stamp);
    const Pose2 t = truth[i - 1]->T_world_base.ToPose2().Inverse() * truth[i]->T_world_base.ToPose2();
    if (std::abs(t.x() - 0.01) > 1e-9) continue;  // accelerating, braking or standing
    const Pose2 o = odom[i - 1]->T_odom_base.Inverse() * odom[i]->T_odom_base;
    e_trans.push_back(o.translation().norm() - t.translation().norm());
    e_yaw.push_back(AngleDiff(o.yaw(), t.yaw()));
  }
  ASSERT_GE(e_trans.size(), 10000u);
  ExpectSigma(e_trans, std::sqrt(sc.odometry.alpha3) * 0.01, "translation");
  ExpectSigma(e_yaw, std::sqrt(2 * sc.odometry.alpha2) * 0.01, "heading (rot1 + rot2)");
  // The odometry frame starts at the robot's start pose.
  EXPECT_EQ(odom.front()->T_odom_base.x(), 0.0);
}

}  // namespace
}  // namespace locstudio
