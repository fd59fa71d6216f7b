#include "engine/sim/imu_sim.h"

#include <cmath>

namespace locstudio {

ImuSim::ImuSim(const ImuSettings& settings, std::uint64_t seed)
    : settings_(settings), rng_(seed), T_base_imu_(settings.x_m, settings.y_m, settings.yaw_rad) {}

Eigen::Vector3d ImuSim::TrueGyro(const MotionState& state) const { return {0.0, 0.0, state.omega_rps}; }

Eigen::Vector3d ImuSim::TrueAccel(const MotionState& state) const {
  // Acceleration of the mount point r (base frame): a + alpha x r + omega x (omega x r).
  const Eigen::Vector2d r = T_base_imu_.translation();
  const double w = state.omega_rps, alpha = state.alpha_rps2;
  const Eigen::Vector2d a_base = state.BodyAcceleration() + alpha * Eigen::Vector2d(-r.y(), r.x()) - w * w * r;
  const Eigen::Vector2d a_imu = T_base_imu_.rotation().transpose() * a_base;
  return {a_imu.x(), a_imu.y(), settings_.gravity_mps2};
}

Imu ImuSim::Sample(Timestamp stamp, const MotionState& state, double dt_s) {
  const double dt = dt_s > 0.0 ? dt_s : 1.0 / settings_.rate_hz;
  const double gyro_white = settings_.gyro_noise_density / std::sqrt(dt);
  const double accel_white = settings_.accel_noise_density / std::sqrt(dt);
  const double gyro_walk = settings_.gyro_bias_random_walk * std::sqrt(dt);
  const double accel_walk = settings_.accel_bias_random_walk * std::sqrt(dt);
  Imu imu;
  imu.stamp = stamp;
  imu.gyro_rps = TrueGyro(state);
  imu.accel_mps2 = TrueAccel(state);
  for (int i = 0; i < 3; ++i) {
    gyro_bias_[i] += rng_.Gaussian(0.0, gyro_walk);
    accel_bias_[i] += rng_.Gaussian(0.0, accel_walk);
  }
  for (int i = 0; i < 3; ++i) {
    imu.gyro_rps[i] += gyro_bias_[i] + rng_.Gaussian(0.0, gyro_white);
    imu.accel_mps2[i] += accel_bias_[i] + rng_.Gaussian(0.0, accel_white);
  }
  return imu;
}

}  // namespace locstudio
