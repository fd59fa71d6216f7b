#include "engine/fusion/vio_ekf_config.h"

#include <sstream>

namespace locstudio {

Expected<StateMask> ParseStateMask(const std::string& text, const std::string& what) {
  StateMask mask{};
  std::istringstream in(text);
  std::string token;
  int n = 0;
  while (in >> token) {
    if (token != "0" && token != "1") {
      return InvalidArgument(what + ": '" + token + "' at position " + std::to_string(n + 1) +
                             " is not 0 or 1 (expected 15 digits 0/1: x y z roll pitch yaw vx vy vz "
                             "vroll vpitch vyaw ax ay az)");
    }
    if (n < kEkfStateSize) mask[static_cast<std::size_t>(n)] = token == "1";
    ++n;
  }
  if (n != kEkfStateSize) {
    return InvalidArgument(what + ": " + std::to_string(n) +
                           " entries, expected 15 digits 0/1 (x y z roll pitch "
                           "yaw vx vy vz vroll vpitch vyaw ax ay az)");
  }
  return mask;
}

const FieldTable<VioEkfConfig>& VioEkfConfig::Fields() {
  using C = VioEkfConfig;
  static const auto table =
      FieldTable<C>()
          .Double("q_position", &C::q_position, "m^2/s", 0, 1e6, "process noise density of x, y, z")
          .Double("q_orientation", &C::q_orientation, "rad^2/s", 0, 1e6, "process noise density of roll, pitch, yaw")
          .Double("q_linear_velocity", &C::q_linear_velocity, "m^2/s^3", 0, 1e6, "process noise density of vx, vy, vz")
          .Double("q_angular_velocity", &C::q_angular_velocity, "rad^2/s^3", 0, 1e6,
                  "process noise density of the angular rates")
          .Double("q_linear_acceleration", &C::q_linear_acceleration, "m^2/s^5", 0, 1e6,
                  "process noise density of ax, ay, az")
          .Double("vo_position_sigma", &C::vo_position_sigma_m, "m", 1e-6, 100, "VO position noise (R)")
          .Double("vo_orientation_sigma", &C::vo_orientation_sigma_rad, "rad", 1e-6, 10, "VO orientation noise (R)")
          .Double("vo_velocity_sigma", &C::vo_velocity_sigma_mps, "m/s", 1e-6, 100,
                  "noise of the velocity from consecutive VO poses (R)")
          .Double("vo_acceleration_sigma", &C::vo_acceleration_sigma_mps2, "m/s^2", 1e-6, 1000,
                  "noise of the acceleration from consecutive VO velocities (R)")
          .Double("imu_gyro_sigma", &C::imu_gyro_sigma_rps, "rad/s", 1e-6, 10, "gyro rate noise (R)")
          .Double("imu_accel_sigma", &C::imu_accel_sigma_mps2, "m/s^2", 1e-6, 1000,
                  "accelerometer noise, gravity removed (R; used only when imu_mask selects ax ay az)")
          .Double("initial_position_sigma", &C::initial_position_sigma_m, "m", 0, 1e3,
                  "initial sigma of z (and of x, y on a global start)")
          .Double("initial_orientation_sigma", &C::initial_orientation_sigma_rad, "rad", 0, 10,
                  "initial sigma of roll, pitch (and of yaw on a global start)")
          .Double("initial_velocity_sigma", &C::initial_velocity_sigma_mps, "m/s", 0, 100,
                  "initial sigma of vx, vy, vz")
          .Double("initial_angular_velocity_sigma", &C::initial_angular_velocity_sigma_rps, "rad/s", 0, 100,
                  "initial sigma of the angular rates")
          .Double("initial_acceleration_sigma", &C::initial_acceleration_sigma_mps2, "m/s^2", 0, 1000,
                  "initial sigma of ax, ay, az")
          .Double("acceleration_time_constant", &C::acceleration_time_constant_s, "s", 0, 1e4,
                  "the acceleration states decay toward zero with this time constant between updates, so a VO "
                  "loss coasts on the velocity (0: constant acceleration)")
          .Double("vo_gate_probability", &C::vo_gate_probability, "", 0, 0.999999,
                  "a VO update whose NIS is above the chi-square quantile of this probability (for its dimension) "
                  "is an outlier and not applied; the VO is then re-anchored as after a loss (0: no gate)")
          .Bool("two_d_mode", &C::two_d_mode, "planar robot: hold z, roll, pitch, their rates and az at zero")
          .String("vo_mask", &C::vo_mask,
                  "states the VO measures, 15 digits 0/1: x y z roll pitch yaw vx vy vz vroll vpitch vyaw ax ay az "
                  "(Table I)")
          .String("imu_mask", &C::imu_mask, "states the IMU measures, 15 digits 0/1 (Table I: the angular rates)");
  return table;
}

Status VioEkfConfig::Validate() const {
  LS_RETURN_IF_ERROR(ParseStateMask(vo_mask, "vo_mask").status());
  LS_ASSIGN_OR_RETURN(const StateMask imu, ParseStateMask(imu_mask, "imu_mask"));
  for (int i = 0; i < kImuFirstMeasurable; ++i) {
    if (imu[static_cast<std::size_t>(i)]) {
      return InvalidArgument("imu_mask: entry " + std::to_string(i + 1) +
                             " is 1, but an IMU measures only the angular rates and accelerations (entries 10-15)");
    }
  }
  return Status::Ok();
}

}  // namespace locstudio
