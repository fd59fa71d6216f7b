#include "engine/sim/odometry_sim.h"

#include <cmath>

namespace locstudio {

namespace {
// Below this translation the heading of the motion is undefined (turning in
// place): rot1 = 0 and the whole rotation is rot2.
constexpr double kMinTranslation_m = 1e-6;
}  // namespace

OdometrySim::OdometrySim(const OdometrySettings& settings, std::uint64_t seed) : settings_(settings), rng_(seed) {}

Pose2 OdometrySim::SampleIncrement(const Pose2& true_delta) {
  // Table 5.6, lines 2-4 (in the previous body frame, so theta = 0).
  const double trans = true_delta.translation().norm();
  const double rot1 = trans < kMinTranslation_m ? 0.0 : std::atan2(true_delta.y(), true_delta.x());
  const double rot2 = AngleDiff(true_delta.yaw(), rot1);
  const double a1 = settings_.alpha1, a2 = settings_.alpha2, a3 = settings_.alpha3, a4 = settings_.alpha4;
  // Lines 5-7.
  const double n_rot1 = rng_.Gaussian(0.0, std::sqrt(a1 * rot1 * rot1 + a2 * trans * trans));
  const double n_trans = rng_.Gaussian(0.0, std::sqrt(a3 * trans * trans + a4 * (rot1 * rot1 + rot2 * rot2)));
  const double n_rot2 = rng_.Gaussian(0.0, std::sqrt(a1 * rot2 * rot2 + a2 * trans * trans));
  const double hat_rot1 = rot1 - n_rot1;
  const double hat_trans = trans - n_trans;
  const double hat_rot2 = rot2 - n_rot2;
  // Lines 8-10.
  return Pose2(hat_trans * std::cos(hat_rot1), hat_trans * std::sin(hat_rot1), hat_rot1 + hat_rot2);
}

Odometry OdometrySim::Step(Timestamp stamp, const Pose2& true_delta, double dt_s) {
  const Pose2 noisy = SampleIncrement(true_delta);
  T_odom_base_ = T_odom_base_ * noisy;
  Odometry o;
  o.stamp = stamp;
  o.T_odom_base = T_odom_base_;
  if (dt_s > 0.0) {
    const double forward = noisy.x() >= 0.0 ? 1.0 : -1.0;
    o.v_mps = forward * noisy.translation().norm() / dt_s;
    o.omega_rps = noisy.yaw() / dt_s;
  }
  return o;
}

Odometry OdometrySim::Start(Timestamp stamp) const {
  Odometry o;
  o.stamp = stamp;
  o.T_odom_base = T_odom_base_;
  return o;
}

}  // namespace locstudio
