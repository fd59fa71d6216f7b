#include "engine/sim/imu_sim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "engine/sim/robot_motion.h"
#include "engine/sim/simulator.h"
#include "tests/sim/sim_test_util.h"

namespace locstudio {
namespace {

double Sigma(const std::vector<double>& v, double* mean_out = nullptr) {
  double s = 0, s2 = 0;
  for (double x : v) s += x;
  const double mean = s / static_cast<double>(v.size());
  for (double x : v) s2 += (x - mean) * (x - mean);
  if (mean_out != nullptr) *mean_out = mean;
  return std::sqrt(s2 / static_cast<double>(v.size() - 1));
}

// 10 001 IMU samples of a robot standing still for 100 s at 100 Hz.
std::vector<const Imu*> StandingStill(SensorLog& storage, const ImuSettings& imu) {
  Scenario sc = sim_testing::RoomScenario(4, 4);
  sc.settings.duration_s = 100.0;
  sc.lidar.enabled = false;
  sc.odometry.enabled = false;
  sc.imu = imu;
  auto r = Simulate(sc);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  if (!r.ok()) return {};
  storage = std::move(r->log);
  return storage.All<Imu>();
}

TEST(ImuSimTest, WhiteNoiseHasSigmaDensityOverRootDt) {
  ImuSettings s;
  s.rate_hz = 100.0;
  s.gyro_noise_density = 0.001;
  s.accel_noise_density = 0.02;
  s.gyro_bias_random_walk = 0.0;
  s.accel_bias_random_walk = 0.0;
  SensorLog log;
  const auto imu = StandingStill(log, s);
  ASSERT_GE(imu.size(), 10000u);
  std::vector<double> gz, ax, ay, az;
  for (const Imu* m : imu) {
    gz.push_back(m->gyro_rps.z());
    ax.push_back(m->accel_mps2.x());
    ay.push_back(m->accel_mps2.y());
    az.push_back(m->accel_mps2.z());
  }
  const double gyro_sigma = 0.001 * std::sqrt(100.0), accel_sigma = 0.02 * std::sqrt(100.0);
  double mean = 0;
  EXPECT_NEAR(Sigma(gz, &mean), gyro_sigma, 0.05 * gyro_sigma);
  EXPECT_NEAR(mean, 0.0, 4 * gyro_sigma / 100);
  EXPECT_NEAR(Sigma(ax), accel_sigma, 0.05 * accel_sigma);
  EXPECT_NEAR(Sigma(ay), accel_sigma, 0.05 * accel_sigma);
  EXPECT_NEAR(Sigma(az, &mean), accel_sigma, 0.05 * accel_sigma);
  EXPECT_NEAR(mean, s.gravity_mps2, 4 * accel_sigma / 100);  // specific force +g on z at rest
}

TEST(ImuSimTest, BiasRandomWalkStepsHaveSigmaWalkTimesRootDt) {
  ImuSettings s;
  s.rate_hz = 100.0;
  s.gyro_noise_density = 0.0;
  s.accel_noise_density = 0.0;
  s.gyro_bias_random_walk = 0.0005;
  s.accel_bias_random_walk = 0.004;
  SensorLog log;
  const auto imu = StandingStill(log, s);
  std::vector<double> dgz, dax;
  for (std::size_t i = 1; i < imu.size(); ++i) {
    dgz.push_back(imu[i]->gyro_rps.z() - imu[i - 1]->gyro_rps.z());
    dax.push_back(imu[i]->accel_mps2.x() - imu[i - 1]->accel_mps2.x());
  }
  ASSERT_GE(dgz.size(), 10000u);
  EXPECT_NEAR(Sigma(dgz), 0.0005 * 0.1, 0.05 * 0.0005 * 0.1);
  EXPECT_NEAR(Sigma(dax), 0.004 * 0.1, 0.05 * 0.004 * 0.1);
}

// Second difference of the mount point's world position, in the IMU frame.
Eigen::Vector2d FiniteDifferenceAccel(const RobotMotion& m, const Pose2& T_base_imu, double t, double h) {
  auto p = [&](double s) { return m.PoseAt(s) * T_base_imu.translation(); };
  const Eigen::Vector2d a_world = (p(t + h) - 2 * p(t) + p(t - h)) / (h * h);
  const double yaw = m.PoseAt(t).yaw() + T_base_imu.yaw();
  return Eigen::Rotation2Dd(-yaw) * a_world;
}

TEST(ImuSimTest, AccelerometerFollowsThePathsAccelerationAtAnOffCentreMount) {
  Scenario sc = sim_testing::RoomScenario(20, 20);
  sc.waypoints = {{2, 2, 0, 0}, {15, 2, 1.2, 0}, {15, 12, 0.6, 0}, {5, 12, 0, 1.0}, {2, 4, 0, 0}};
  sc.robot.turn = "smooth";
  sc.robot.turn_radius_m = 1.5;
  sc.imu.x_m = 0.3;
  sc.imu.y_m = -0.1;
  sc.imu.yaw_rad = 0.4;
  sc.imu.gyro_noise_density = sc.imu.accel_noise_density = 0.0;
  sc.imu.gyro_bias_random_walk = sc.imu.accel_bias_random_walk = 0.0;
  const RobotMotion motion = RobotMotion::Plan(sc);
  ImuSim imu(sc.imu, 1);
  const double h = 1e-3;
  int checked = 0;
  double max_lateral = 0.0;
  for (double t = 0.01; t < motion.PathEndTime(); t += 0.01) {
    const MotionState st = motion.StateAt(t);
    const MotionState before = motion.StateAt(t - h), after = motion.StateAt(t + h);
    // Only where the acceleration is continuous over [t - h, t + h].
    if (before.accel_mps2 != after.accel_mps2 || before.alpha_rps2 != after.alpha_rps2 ||
        std::abs(before.omega_rps - after.omega_rps) > 2 * h * std::abs(st.alpha_rps2) + 1e-9) {
      continue;
    }
    const Imu m = imu.Sample(0, st, 0.01);
    const Eigen::Vector2d fd = FiniteDifferenceAccel(motion, imu.T_base_imu(), t, h);
    ASSERT_NEAR(m.accel_mps2.x(), fd.x(), 1e-4) << "t = " << t;
    ASSERT_NEAR(m.accel_mps2.y(), fd.y(), 1e-4) << "t = " << t;
    ASSERT_EQ(m.accel_mps2.z(), sc.imu.gravity_mps2);
    ASSERT_NEAR(m.gyro_rps.z(), AngleDiff(motion.PoseAt(t + h).yaw(), motion.PoseAt(t - h).yaw()) / (2 * h), 1e-6);
    max_lateral = std::max(max_lateral, std::abs(st.v_mps * st.omega_rps));
    ++checked;
  }
  EXPECT_GT(checked, 3000);
  EXPECT_GT(max_lateral, 0.2);  // the smooth turns were exercised (0.6 m/s on 1.5 m arcs)
}

}  // namespace
}  // namespace locstudio
