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
    : omni_(config.robot_model_type == RobotModelType::kOmnidirectional),
      a1_(config.alpha1),
      a2_(config.alpha2),
      a3_(config.alpha3),
      a4_(config.alpha4),
      a5_(config.alpha5) {}

// What a motion's noise needs, computed once for all particles.
struct OdomMotionModel::Step {
  // omnidirectional
  double trans = 0, rot = 0, bearing = 0, sd_trans = 0, sd_rot = 0, sd_strafe = 0;
  // differential: Probabilistic Robotics Table 5.6 (rot1, trans, rot2)
  double rot1 = 0, rot2 = 0, sd_rot1 = 0, sd_trans_diff = 0, sd_rot2 = 0;
};

OdomMotionModel::Step OdomMotionModel::Prepare(const Pose2& motion) const {
  Step k;
  const double dx = motion.x(), dy = motion.y();
  k.trans = std::sqrt(dx * dx + dy * dy);
  const double trans2 = k.trans * k.trans;
  if (omni_) {
    k.rot = motion.yaw();
    k.bearing = k.trans < 1e-12 ? 0.0 : std::atan2(dy, dx);
    k.sd_trans = std::sqrt(a3_ * trans2 + a1_ * k.rot * k.rot);
    k.sd_rot = std::sqrt(a4_ * k.rot * k.rot + a2_ * trans2);
    k.sd_strafe = std::sqrt(a1_ * k.rot * k.rot + a5_ * trans2);
    return k;
  }
  k.rot1 = k.trans < 0.01 ? 0.0 : std::atan2(dy, dx);
  k.rot2 = AngleDiff(motion.yaw(), k.rot1);
  const double n1 = RotationNoiseMagnitude(k.rot1), n2 = RotationNoiseMagnitude(k.rot2);
  k.sd_rot1 = std::sqrt(a1_ * n1 * n1 + a2_ * trans2);
  k.sd_trans_diff = std::sqrt(a3_ * trans2 + a4_ * (n1 * n1 + n2 * n2));
  k.sd_rot2 = std::sqrt(a1_ * n2 * n2 + a2_ * trans2);
  return k;
}

Pose2 OdomMotionModel::Sample(const Pose2& pose, const Step& k, Rng& rng) const {
  if (omni_) {
    const double t_hat = k.trans + rng.Gaussian(0.0, k.sd_trans);
    const double r_hat = k.rot + rng.Gaussian(0.0, k.sd_rot);
    const double s_hat = rng.Gaussian(0.0, k.sd_strafe);
    const double b = pose.yaw() + k.bearing;
    const double cb = std::cos(b), sb = std::sin(b);
    // nav2: strafe is positive to the right of the travel direction.
    return {pose.x() + t_hat * cb + s_hat * sb, pose.y() + t_hat * sb - s_hat * cb, pose.yaw() + r_hat};
  }
  const double rot1_hat = AngleDiff(k.rot1, rng.Gaussian(0.0, k.sd_rot1));
  const double trans_hat = k.trans - rng.Gaussian(0.0, k.sd_trans_diff);
  const double rot2_hat = AngleDiff(k.rot2, rng.Gaussian(0.0, k.sd_rot2));
  const double heading = pose.yaw() + rot1_hat;
  return {pose.x() + trans_hat * std::cos(heading), pose.y() + trans_hat * std::sin(heading), heading + rot2_hat};
}

Pose2 OdomMotionModel::Sample(const Pose2& pose, const Pose2& motion, Rng& rng) const {
  return Sample(pose, Prepare(motion), rng);
}

void OdomMotionModel::Apply(const Pose2& motion, std::vector<PoseSample>& particles, Rng& rng) const {
  const Step k = Prepare(motion);
  for (auto& p : particles) p.pose = Sample(p.pose, k, rng);
}

}  // namespace locstudio
