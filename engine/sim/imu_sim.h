#pragma once
// A planar-robot IMU: gyro and accelerometer at their own rate, each axis
// with white noise and a bias random walk (the discrete form of the Kalibr
// IMU noise model: white sigma = density / sqrt(dt), bias step sigma =
// random_walk * sqrt(dt)). The accelerometer reads the specific force of the
// IMU's mount point in the IMU frame: the path's acceleration (tangential and
// centripetal, plus the lever-arm terms of an off-centre mount) and +g on z.

#include <Eigen/Core>
#include <cstdint>

#include "engine/core/pose.h"
#include "engine/core/rng.h"
#include "engine/sensors/sensor_types.h"
#include "engine/sim/motion_plan.h"
#include "engine/sim/scenario.h"

namespace locstudio {

class ImuSim {
 public:
  ImuSim(const ImuSettings& settings, std::uint64_t seed);

  // Noise-free angular rate and specific force for a base state.
  Eigen::Vector3d TrueGyro(const MotionState& state) const;
  Eigen::Vector3d TrueAccel(const MotionState& state) const;

  // The next sample: advances the biases by one step of dt_s, then adds bias
  // and white noise (12 Gaussians per sample, always).
  Imu Sample(Timestamp stamp, const MotionState& state, double dt_s);

  const Eigen::Vector3d& gyro_bias() const { return gyro_bias_; }
  const Eigen::Vector3d& accel_bias() const { return accel_bias_; }
  const Pose2& T_base_imu() const { return T_base_imu_; }

 private:
  ImuSettings settings_;
  Rng rng_;
  Pose2 T_base_imu_;
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_ = Eigen::Vector3d::Zero();
};

}  // namespace locstudio
