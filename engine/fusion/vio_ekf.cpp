#include "engine/fusion/vio_ekf.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "engine/core/pose.h"

namespace locstudio {

namespace {

using State = VioEkf::State;
using Covariance = VioEkf::Covariance;
// Sized at run time up to the state size, on the stack: no heap allocation.
using MatX = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kEkfStateSize, kEkfStateSize>;
using VecX = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kEkfStateSize, 1>;

bool IsAngle(int i) { return i >= VioEkf::kRoll && i <= VioEkf::kYaw; }

void WrapAngles(State& x) {
  for (int i = VioEkf::kRoll; i <= VioEkf::kYaw; ++i) x(i) = NormalizeAngle(x(i));
}

// Elementary rotations and their derivatives by the angle.
Eigen::Matrix3d Rx(double a, bool derivative) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d m;
  if (derivative) {
    m << 0, 0, 0, 0, -s, -c, 0, c, -s;
  } else {
    m << 1, 0, 0, 0, c, -s, 0, s, c;
  }
  return m;
}
Eigen::Matrix3d Ry(double a, bool derivative) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d m;
  if (derivative) {
    m << -s, 0, c, 0, 0, 0, -c, 0, -s;
  } else {
    m << c, 0, s, 0, 1, 0, -s, 0, c;
  }
  return m;
}
Eigen::Matrix3d Rz(double a, bool derivative) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d m;
  if (derivative) {
    m << -s, -c, 0, c, -s, 0, 0, 0, 0;
  } else {
    m << c, -s, 0, s, c, 0, 0, 0, 1;
  }
  return m;
}

// E(roll, pitch): body rates -> Euler angle rates.
Eigen::Matrix3d EulerRateMatrix(double roll, double pitch) {
  const double sr = std::sin(roll), cr = std::cos(roll);
  const double tp = std::tan(pitch), cp = std::cos(pitch);
  Eigen::Matrix3d e;
  e << 1, sr * tp, cr * tp, 0, cr, -sr, 0, sr / cp, cr / cp;
  return e;
}

}  // namespace

VioEkf::VioEkf(const State& process_noise, bool two_d_mode, double accel_time_constant_s)
    : q_(process_noise), two_d_mode_(two_d_mode), accel_tau_s_(accel_time_constant_s) {}

double VioEkf::AccelDecay(double dt_s) const { return accel_tau_s_ > 0.0 ? std::exp(-dt_s / accel_tau_s_) : 1.0; }

bool VioEkf::HeldIn2d(int i) {
  return i == kZ || i == kRoll || i == kPitch || i == kVz || i == kVRoll || i == kVPitch || i == kAz;
}

void VioEkf::Reset(const State& x0, const Covariance& P0) {
  // Eq. 30: x_0^+ = E(x_0), P_0^+ its covariance.
  x_ = x0;
  WrapAngles(x_);
  P_ = P0;
  HoldPlanar();
}

State VioEkf::Propagate(const State& x, double dt) {
  const Eigen::Matrix3d R = RotationOfRpy(x(kRoll), x(kPitch), x(kYaw));
  const Eigen::Vector3d v = x.segment<3>(kVx);
  const Eigen::Vector3d w = x.segment<3>(kVRoll);
  const Eigen::Vector3d a = x.segment<3>(kAx);
  State out = x;
  out.segment<3>(kX) += R * (v * dt + 0.5 * a * dt * dt);
  out.segment<3>(kRoll) += EulerRateMatrix(x(kRoll), x(kPitch)) * w * dt;
  out.segment<3>(kVx) += a * dt;
  WrapAngles(out);
  return out;
}

Covariance VioEkf::Jacobian(const State& x, double dt) {
  const double roll = x(kRoll), pitch = x(kPitch), yaw = x(kYaw);
  const Eigen::Vector3d d = x.segment<3>(kVx) * dt + 0.5 * x.segment<3>(kAx) * dt * dt;
  const Eigen::Matrix3d rx = Rx(roll, false), ry = Ry(pitch, false), rz = Rz(yaw, false);
  const Eigen::Matrix3d R = rz * ry * rx;
  Covariance F = Covariance::Identity();
  // d p' / d rpy, d v, d a.
  F.block<3, 1>(kX, kRoll) = rz * ry * Rx(roll, true) * d;
  F.block<3, 1>(kX, kPitch) = rz * Ry(pitch, true) * rx * d;
  F.block<3, 1>(kX, kYaw) = Rz(yaw, true) * ry * rx * d;
  F.block<3, 3>(kX, kVx) = R * dt;
  F.block<3, 3>(kX, kAx) = R * (0.5 * dt * dt);
  // d rpy' / d (roll, pitch) of E(roll, pitch) w, and d rpy' / d w.
  const double sr = std::sin(roll), cr = std::cos(roll);
  const double tp = std::tan(pitch), cp = std::cos(pitch), sp = std::sin(pitch);
  const double wy = x(kVPitch), wz = x(kVYaw);
  const double along = sr * wy + cr * wz;   // appears in the roll and yaw rates
  const double across = cr * wy - sr * wz;  // d along / d roll
  F(kRoll, kRoll) += tp * across * dt;
  F(kPitch, kRoll) += (-sr * wy - cr * wz) * dt;
  F(kYaw, kRoll) += across / cp * dt;
  F(kRoll, kPitch) += along / (cp * cp) * dt;
  F(kYaw, kPitch) += along * sp / (cp * cp) * dt;
  F.block<3, 3>(kRoll, kVRoll) = EulerRateMatrix(roll, pitch) * dt;
  // d v' / d a.
  F.block<3, 3>(kVx, kAx) = Eigen::Matrix3d::Identity() * dt;
  return F;
}

void VioEkf::Predict(double dt) {
  if (!(dt > 0.0)) return;
  // Eq. 31: P_k^- = F P F^T + L Q L^T (L = I, Q = diag(q) dt); x_k^- = f(x).
  Covariance F = Jacobian(x_, dt);
  x_ = Propagate(x_, dt);
  const double decay = AccelDecay(dt);
  x_.segment<3>(kAx) *= decay;
  F.block<3, 3>(kAx, kAx) *= decay;
  P_ = F * P_ * F.transpose();
  P_.diagonal() += q_ * dt;
  HoldPlanar();
}

double ChiSquareQuantile(int dof, double p) {
  // z: the standard normal p-quantile (Acklam's rational approximation
  // would be exact to 1e-9; the tail form of Abramowitz & Stegun 26.2.23,
  // good to 4.5e-4, is plenty for a gate).
  const double q = p < 0.5 ? p : 1.0 - p;
  const double t = std::sqrt(-2.0 * std::log(q));
  double z =
      t - (2.515517 + 0.802853 * t + 0.010328 * t * t) / (1.0 + 1.432788 * t + 0.189269 * t * t + 0.001308 * t * t * t);
  if (p < 0.5) z = -z;
  const double k = static_cast<double>(dof), c = 2.0 / (9.0 * k);
  const double cube = 1.0 - c + z * std::sqrt(c);
  return k * cube * cube * cube;
}

EkfUpdateResult VioEkf::Update(const State& z, const StateMask& mask, const Covariance& R, double gate_probability) {
  int idx[kEkfStateSize];
  int m = 0;
  for (int i = 0; i < kEkfStateSize; ++i) {
    if (mask[static_cast<std::size_t>(i)] && !(two_d_mode_ && HeldIn2d(i))) idx[m++] = i;
  }
  EkfUpdateResult result;
  result.dim = m;
  if (m == 0) return result;

  // Innovation y = z - H x^-, angles wrapped; H is the selection idx.
  VecX y(m);
  MatX PHt(kEkfStateSize, m);  // P^- H^T
  MatX S(m, m);                // H P^- H^T + R
  for (int r = 0; r < m; ++r) {
    y(r) = z(idx[r]) - x_(idx[r]);
    if (IsAngle(idx[r])) y(r) = NormalizeAngle(y(r));
    PHt.col(r) = P_.col(idx[r]);
  }
  for (int r = 0; r < m; ++r) {
    for (int c = 0; c < m; ++c) S(r, c) = PHt(idx[r], c) + R(idx[r], idx[c]);
  }
  const Eigen::LLT<MatX> llt(S);
  if (llt.info() != Eigen::Success) return result;
  result.nis = y.dot(llt.solve(y));
  if (gate_probability > 0.0 && gate_probability < 1.0 && result.nis > ChiSquareQuantile(m, gate_probability)) {
    result.rejected = true;
    return result;
  }

  // Eq. 32: K = P^- H^T S^-1, x^+ = x^- + K y, Joseph form for P^+.
  const MatX K = llt.solve(PHt.transpose()).transpose();
  x_ += K * y;
  WrapAngles(x_);
  Covariance IKH = Covariance::Identity();
  MatX Rm(m, m);
  for (int c = 0; c < m; ++c) {
    IKH.col(idx[c]) -= K.col(c);
    for (int r = 0; r < m; ++r) Rm(r, c) = R(idx[r], idx[c]);
  }
  const Covariance P_new = IKH * P_ * IKH.transpose() + K * Rm * K.transpose();
  P_ = 0.5 * (P_new + P_new.transpose());
  HoldPlanar();

  result.applied = true;
  return result;
}

void VioEkf::HoldPlanar() {
  if (!two_d_mode_) return;
  for (int i = 0; i < kEkfStateSize; ++i) {
    if (!HeldIn2d(i)) continue;
    x_(i) = 0.0;
    P_.row(i).setZero();
    P_.col(i).setZero();
  }
}

Eigen::Matrix3d RotationOfRpy(double roll, double pitch, double yaw) {
  return Rz(yaw, false) * Ry(pitch, false) * Rx(roll, false);
}

Eigen::Vector3d RpyOf(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

State ProcessNoiseOf(const VioEkfConfig& c) {
  State q;
  q << c.q_position, c.q_position, c.q_position, c.q_orientation, c.q_orientation, c.q_orientation, c.q_linear_velocity,
      c.q_linear_velocity, c.q_linear_velocity, c.q_angular_velocity, c.q_angular_velocity, c.q_angular_velocity,
      c.q_linear_acceleration, c.q_linear_acceleration, c.q_linear_acceleration;
  return q;
}

namespace {
Covariance DiagonalOf(double s0, double s1, double s2, double s3, double s4) {
  State d;
  const double sq[5] = {s0 * s0, s1 * s1, s2 * s2, s3 * s3, s4 * s4};
  for (int i = 0; i < kEkfStateSize; ++i) d(i) = sq[i / 3];
  return d.asDiagonal();
}
}  // namespace

Covariance VoCovarianceOf(const VioEkfConfig& c) {
  return DiagonalOf(c.vo_position_sigma_m, c.vo_orientation_sigma_rad, c.vo_velocity_sigma_mps, c.imu_gyro_sigma_rps,
                    c.vo_acceleration_sigma_mps2);
}

Covariance ImuCovarianceOf(const VioEkfConfig& c) {
  // Only the rates and accelerations are ever measured by the IMU (Validate).
  return DiagonalOf(1.0, 1.0, 1.0, c.imu_gyro_sigma_rps, c.imu_accel_sigma_mps2);
}

Covariance InitialCovarianceOf(const VioEkfConfig& c) {
  return DiagonalOf(c.initial_position_sigma_m, c.initial_orientation_sigma_rad, c.initial_velocity_sigma_mps,
                    c.initial_angular_velocity_sigma_rps, c.initial_acceleration_sigma_mps2);
}

}  // namespace locstudio
