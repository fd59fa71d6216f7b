#pragma once
// The 15-state extended Kalman filter that fuses visual odometry with an IMU
// in "Accurate 3D Localization Using RGB-TOF Camera and IMU for Industrial
// Mobile Robots", Sec. 4.1 (Eqs. 10-32) and Table I.
//
// State, in the order of Table I (indices in VioEkf::Index):
//   x y z           position of the base in the map frame (m)
//   roll pitch yaw  orientation, R = Rz(yaw) Ry(pitch) Rx(roll) (rad)
//   vx vy vz        linear velocity in the base frame (m/s)
//   vroll vpitch vyaw  angular velocity in the base frame (rad/s), what a
//                   gyro measures
//   ax ay az        linear acceleration in the base frame (m/s^2)
//
// The paper is silent on the process model f of Eq. 10; we choose the
// constant-acceleration kinematic model robot_localization uses (the paper
// runs that package's EKF), with velocities and accelerations in the body
// frame. Over a step of dt seconds:
//   p'     = p + R(rpy) (v dt + a dt^2 / 2)
//   rpy'   = rpy + E(roll, pitch) w dt     (E maps body rates to Euler rates)
//   v'     = v + a dt,  w' = w,  a' = exp(-dt / tau) a
// so `a` is the rate of change of the body-frame velocity components (no
// Coriolis term, as in robot_localization): on a circle at constant speed
// v and a stay constant. The acceleration decays with the time constant
// tau (a first-order Gauss-Markov process; tau = 0: constant, as
// robot_localization): without it, an acceleration estimated just before
// the VO loses track would be integrated twice for as long as the loss
// lasts (metres after a few seconds); with it, the filter coasts on its
// velocity and the gyro's rates, which is what bridges the paper's fast
// turns and white walls. Pitch near +-90 degrees is singular (E), which a
// ground robot never reaches.
//
// Steps (Sec. 4.1's summary):
//  1. Reset: x_0^+, P_0^+ (Eq. 30).
//  2. Predict(dt): x_k^- = f(x_{k-1}^+) and P_k^- = F P F^T + L Q L^T
//     (Eq. 31), F the Jacobian of f (Eq. 13), L = I and Q = diag(q) dt.
//  3. Update(z, mask, R): the measurement is the masked part of the state
//     (h(x) = H x, H a selection of the Table I columns, S_k = I). Innovation
//     y = z - H x^- with the angle components wrapped to (-pi, pi]; gain
//     K = P^- H^T (H P^- H^T + R)^-1 and x^+ = x^- + K y, then the Joseph
//     form P^+ = (I - K H) P^- (I - K H)^T + K R K^T (Eq. 32), which stays
//     symmetric positive semi-definite under rounding.
//  4. Each update reports the normalized innovation squared
//     NIS = y^T (H P^- H^T + R)^-1 y and its dimension: for a consistent
//     filter NIS ~ chi-square(dim), a health signal of the sensors.
//
// Two-dimensional mode (planar robots): z, roll, pitch, vz, vroll, vpitch
// and az are held at zero with zero covariance after every step, and are
// left out of every update's mask.

#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/fusion/vio_ekf_config.h"

namespace locstudio {

struct EkfUpdateResult {
  bool applied = false;   // false: empty mask, S not positive definite, or gated out
  bool rejected = false;  // its NIS was above the gate: an outlier, not applied
  int dim = 0;            // measured components (after the 2-D mode removed its states)
  double nis = 0.0;       // y^T S^-1 y
};

// The p-quantile of the chi-square distribution with `dof` degrees of
// freedom, by the Wilson-Hilferty cube-root normal approximation (within
// 1 % of the exact value for dof >= 3 at p = 0.999): the NIS gate.
double ChiSquareQuantile(int dof, double p);

class VioEkf {
 public:
  using State = Eigen::Matrix<double, kEkfStateSize, 1>;
  using Covariance = Eigen::Matrix<double, kEkfStateSize, kEkfStateSize>;
  enum Index : int { kX = 0, kY, kZ, kRoll, kPitch, kYaw, kVx, kVy, kVz, kVRoll, kVPitch, kVYaw, kAx, kAy, kAz };

  // `process_noise` is the diagonal q of Q = diag(q) dt, per state.
  // `accel_time_constant_s`: tau of the acceleration's decay (0: none).
  VioEkf(const State& process_noise, bool two_d_mode, double accel_time_constant_s = 0.0);

  void Reset(const State& x0, const Covariance& P0);
  // No-op for dt <= 0.
  void Predict(double dt_s);
  // `z`: measured values at the mask's indices (others ignored); `R`: their
  // covariance (rows and columns of the mask's indices used).
  // With `gate_probability` in (0, 1), an update whose NIS exceeds the
  // chi-square quantile of that probability for its dimension is not
  // applied (rejected: the Mahalanobis gate against outliers, as
  // robot_localization's rejection thresholds); 0: no gate.
  EkfUpdateResult Update(const State& z, const StateMask& mask, const Covariance& R, double gate_probability = 0.0);

  const State& state() const { return x_; }
  const Covariance& covariance() const { return P_; }
  bool two_d_mode() const { return two_d_mode_; }
  // exp(-dt / tau), 1 without decay.
  double AccelDecay(double dt_s) const;
  // Whether the 2-D mode holds state i at zero.
  static bool HeldIn2d(int i);

  // The Jacobian F of the process model at `x` over dt (Eq. 13).
  static Covariance Jacobian(const State& x, double dt_s);
  // f(x) over dt (Eq. 10 without noise); angles wrapped.
  static State Propagate(const State& x, double dt_s);

 private:
  void HoldPlanar();

  State q_;
  bool two_d_mode_ = false;
  double accel_tau_s_ = 0.0;
  State x_ = State::Zero();
  Covariance P_ = Covariance::Identity();
};

// R = Rz(yaw) Ry(pitch) Rx(roll), the state's orientation, and back
// (pitch in [-pi/2, pi/2]).
Eigen::Matrix3d RotationOfRpy(double roll_rad, double pitch_rad, double yaw_rad);
Eigen::Vector3d RpyOf(const Eigen::Matrix3d& R);

// The filter's inputs from a config.
VioEkf::State ProcessNoiseOf(const VioEkfConfig& config);
// R of a VO update: position, orientation, velocity, acceleration sigmas^2.
VioEkf::Covariance VoCovarianceOf(const VioEkfConfig& config);
// R of a VO update also holds the gyro sigma on the angular rates (which
// Table I's VO row does not measure).
// R of an IMU update: gyro sigma^2 on the angular rates, accelerometer
// sigma^2 on the accelerations.
VioEkf::Covariance ImuCovarianceOf(const VioEkfConfig& config);
// P_0 from the initial sigmas (no correlations).
VioEkf::Covariance InitialCovarianceOf(const VioEkfConfig& config);

}  // namespace locstudio
