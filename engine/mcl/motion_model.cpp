#include "engine/mcl/motion_model.h"

#include <algorithm>
#include <cmath>

namespace locstudio {

namespace {

// Distance of a rotation to "no turn", treating a half-turn as no turn
// (driving backwards) as nav2_amcl does.
double RotationNoiseMagnitude(double rot) {
  return std::min(std::abs(AngleDiff(rot, 0.0)), std::abs(AngleDiff(rot, M_PI)));
}

}  // namespace

OdomMotionModel::OdomMotionModel(const OdomMotionConfig& config)
    : omni_(config.robot_model_type == "omnidirectional"),
      a1_(config.alpha1),
      a2_(config.alpha2),
      a3_(config.alpha3),
      a4_(config.alpha4),
      a5_(config.alpha5) {}

Pose2 OdomMotionModel::Sample(const Pose2& pose, const Pose2& motion, Rng& rng) const {
  const double dx = motion.x(), dy = motion.y();
  const double trans = std::sqrt(dx * dx + dy * dy);
  const double trans2 = trans * trans;
  if (omni_) {
    const double rot = motion.yaw();
    const double bearing = trans < 1e-12 ? 0.0 : std::atan2(dy, dx);
    const double sd_trans = std::sqrt(a3_ * trans2 + a1_ * rot * rot);
    const double sd_rot = std::sqrt(a4_ * rot * rot + a2_ * trans2);
    const double sd_strafe = std::sqrt(a1_ * rot * rot + a5_ * trans2);
    const double t_hat = trans + rng.Gaussian(0.0, sd_trans);
    const double r_hat = rot + rng.Gaussian(0.0, sd_rot);
    const double s_hat = rng.Gaussian(0.0, sd_strafe);
    const double b = pose.yaw() + bearing;
    const double cb = std::cos(b), sb = std::sin(b);
    // nav2: strafe is positive to the right of the travel direction.
    return {pose.x() + t_hat * cb + s_hat * sb, pose.y() + t_hat * sb - s_hat * cb, pose.yaw() + r_hat};
  }
  // Probabilistic Robotics Table 5.6 (rot1, trans, rot2).
  const double rot1 = trans < 0.01 ? 0.0 : std::atan2(dy, dx);
  const double rot2 = AngleDiff(motion.yaw(), rot1);
  const double n1 = RotationNoiseMagnitude(rot1), n2 = RotationNoiseMagnitude(rot2);
  const double rot1_hat = AngleDiff(rot1, rng.Gaussian(0.0, std::sqrt(a1_ * n1 * n1 + a2_ * trans2)));
  const double trans_hat = trans - rng.Gaussian(0.0, std::sqrt(a3_ * trans2 + a4_ * (n1 * n1 + n2 * n2)));
  const double rot2_hat = AngleDiff(rot2, rng.Gaussian(0.0, std::sqrt(a1_ * n2 * n2 + a2_ * trans2)));
  const double heading = pose.yaw() + rot1_hat;
  return {pose.x() + trans_hat * std::cos(heading), pose.y() + trans_hat * std::sin(heading),
          heading + rot2_hat};
}

void OdomMotionModel::Apply(const Pose2& motion, std::vector<PoseSample>& particles, Rng& rng) const {
  for (auto& p : particles) p.pose = Sample(p.pose, motion, rng);
}

}  // namespace locstudio
