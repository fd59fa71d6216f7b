#pragma once
// Settings of the VO + IMU extended Kalman filter (vio_ekf.h), after
// "Accurate 3D Localization Using RGB-TOF Camera and IMU for Industrial
// Mobile Robots", Sec. 4.1 and Table I.
//
// The paper gives no noise values; the defaults are ours. Process noise is a
// diagonal spectral density per group of states (the discrete Q_{k-1} of
// Eq. 31 is diag(q) * dt, L_{k-1} = I); the measurement covariances R_k of
// Eq. 32 are diagonal from the sigmas below (S_k = I).
//
// The update masks are text, 15 digits 0/1 in the state order of Table I
// (x y z roll pitch yaw vx vy vz vroll vpitch vyaw ax ay az), so a user can
// try other sensor configurations (the paper says it tried several).

#include <array>
#include <string>

#include "engine/core/config.h"
#include "engine/core/status.h"

namespace locstudio {

inline constexpr int kEkfStateSize = 15;
using StateMask = std::array<bool, kEkfStateSize>;

// Table I of the paper, row "VO" and row "IMU".
inline constexpr const char* kTableIVoMask = "1 1 1 1 1 1 1 1 1 0 0 0 1 1 1";
inline constexpr const char* kTableIImuMask = "0 0 0 0 0 0 0 0 0 1 1 1 0 0 0";

// The IMU measures states kImuFirstMeasurable.. only: the angular rates
// (gyro) and the linear accelerations (accelerometer, gravity removed).
inline constexpr int kImuFirstMeasurable = 9;

// Parses 15 digits 0/1 separated by spaces; the message names `what`.
Expected<StateMask> ParseStateMask(const std::string& text, const std::string& what);

struct VioEkfConfig {
  // Process noise spectral densities (Q = diag(q) * dt, per second).
  double q_position = 0.01;             // m^2/s
  double q_orientation = 0.01;          // rad^2/s
  double q_linear_velocity = 0.01;      // (m/s)^2/s: 0.1 m/s per sqrt(s), a ground robot
  double q_angular_velocity = 0.05;     // (rad/s)^2/s
  double q_linear_acceleration = 0.25;  // (m/s^2)^2/s
  // Measurement sigmas (R diagonal).
  double vo_position_sigma_m = 0.02;
  double vo_orientation_sigma_rad = 0.01;
  double vo_velocity_sigma_mps = 0.3;  // a 33 ms difference of poses good to ~7 mm
  double vo_acceleration_sigma_mps2 = 1.0;
  double imu_gyro_sigma_rps = 0.01;
  double imu_accel_sigma_mps2 = 0.2;  // only used when imu_mask selects ax ay az
  // Initial covariance (square of these) of the states InitialPose does not
  // give; x, y, yaw come from InitialPose::covariance.
  double initial_position_sigma_m = 0.1;        // z (and x, y on a global start)
  double initial_orientation_sigma_rad = 0.05;  // roll, pitch (and yaw on a global start)
  double initial_velocity_sigma_mps = 0.5;
  double initial_angular_velocity_sigma_rps = 0.5;
  double initial_acceleration_sigma_mps2 = 1.0;
  // Planar robot: z, roll, pitch, their rates and az held at zero.
  bool two_d_mode = false;
  double acceleration_time_constant_s = 1.0;
  double vo_gate_probability =
      0.999;  // NIS gate of the VO updates (0: none)  // decay of ax ay az between updates (0: none)
  std::string vo_mask = kTableIVoMask;
  std::string imu_mask = kTableIImuMask;

  static const FieldTable<VioEkfConfig>& Fields();
  Status Validate() const;  // the masks: 15 digits 0/1; the IMU's only on rates and accelerations
};

}  // namespace locstudio
