#pragma once
// Odometry motion models for particle filters.
//
// Differential: sample_motion_model_odometry of Thrun et al., Probabilistic
// Robotics, Table 5.6, as nav2_amcl's DifferentialMotionModel applies it:
// the relative motion is split into rot1, trans, rot2 and each part is
// perturbed by a zero-mean Gaussian of variance
//   rot1:  alpha1 * rot1^2 + alpha2 * trans^2
//   trans: alpha3 * trans^2 + alpha4 * (rot1^2 + rot2^2)
//   rot2:  alpha1 * rot2^2 + alpha2 * trans^2
// with nav2's treatment of backward driving (a rotation's noise uses its
// distance to 0 or pi, whichever is smaller) and rot1 = 0 below 1 cm.
//
// Omnidirectional (nav2_amcl's OmniMotionModel): translation along the
// travel bearing, a lateral "strafe" and the rotation, with variances
//   trans:  alpha3 * trans^2 + alpha1 * rot^2
//   strafe: alpha1 * rot^2 + alpha5 * trans^2
//   rot:    alpha4 * rot^2 + alpha2 * trans^2.

#include <string>
#include <vector>

#include "engine/core/config.h"
#include "engine/core/rng.h"
#include "engine/mcl/particle_set.h"

namespace locstudio {

// Mixin of the motion parameters for the filter configs (nav2 names).
// nav2's robot_model_type.
enum class RobotModelType {
  kDifferential,     // "differential": nav2_amcl::DifferentialMotionModel
  kOmnidirectional,  // "omnidirectional": nav2_amcl::OmniMotionModel
};

// Defaults: alpha1..4 = 0.05, a quarter of nav2's 0.2. nav2_amcl declares
// 0.2 for all five (amcl_node.cpp, carried over from ROS 1 amcl's
// odom_alpha1..4 = 0.2), a standard deviation of sqrt(0.2) = 45 % of each
// motion component per filter update: room for a robot whose odometry is
// poor, at the price of a cloud that widens by that much at every update.
// On real logs whose odometry is good to a few percent (the corrected
// CARMEN logs: a few cm per 0.3-1 m update, `locstudio-batch info`) that
// noise spreads the particles faster than the laser can pull them back, and
// AMCL drifts off the map. Measured with AMCL, ATE in m, for fhw /
// freiburg-101 / seattle (tests/pipeline/carmen_defaults_test.cpp):
//   nav2 (alpha 0.2, likelihood_field)           20.8 / 20.7 / 21.8
//   alpha 0.05, likelihood_field                  7.5 / 0.74 / 0.67
//   alpha 0.2, likelihood_field_prob             18.9 / 0.14 / 0.12
//   alpha 0.05, likelihood_field_prob (ours)     0.11 / 0.08 / 0.43
// Neither change alone holds fhw; seattle's scans are up to 10 s apart and
// it does better with the wider noise (the lost-track detector reports its
// 1-2 m corridor slide at 111-183 s).
// 0.05 (22 % standard deviation) still covers freiburg-079's worse odometry
// (2.7 cm median error on ~10 cm steps); 0.02 loses it. alpha5 keeps nav2's
// 0.2 (omnidirectional only; no omnidirectional log was measured).
// projects/nav2/amcl_defaults.yaml restores all of nav2's values.
struct OdomMotionConfig {
  RobotModelType robot_model_type = RobotModelType::kDifferential;
  double alpha1 = 0.05;  // rad^2/rad^2: rotation noise from rotation
  double alpha2 = 0.05;  // rad^2/m^2: rotation noise from translation
  double alpha3 = 0.05;  // m^2/m^2: translation noise from translation
  double alpha4 = 0.05;  // m^2/rad^2: translation noise from rotation
  double alpha5 = 0.2;   // m^2/m^2: strafe noise from translation (omnidirectional only)
};

// Adds the OdomMotionConfig fields to the table of a config C derived from it.
template <typename C>
FieldTable<C>& AddOdomMotionFields(FieldTable<C>& t) {
  return t
      .Enum("robot_model_type", &C::robot_model_type,
            {{"differential", RobotModelType::kDifferential}, {"omnidirectional", RobotModelType::kOmnidirectional}},
            "odometry motion model (nav2: nav2_amcl::DifferentialMotionModel / OmniMotionModel)")
      .Double("alpha1", &C::alpha1, "rad^2/rad^2", 0, 100, "rotation noise from the rotation")
      .Double("alpha2", &C::alpha2, "rad^2/m^2", 0, 100, "rotation noise from the translation")
      .Double("alpha3", &C::alpha3, "m^2/m^2", 0, 100, "translation noise from the translation")
      .Double("alpha4", &C::alpha4, "m^2/rad^2", 0, 100, "translation noise from the rotation")
      .Double("alpha5", &C::alpha5, "m^2/m^2", 0, 100, "strafe noise from the translation (omnidirectional)");
}

class OdomMotionModel {
 public:
  explicit OdomMotionModel(const OdomMotionConfig& config);

  // One sample of the pose after `motion` (the odometry's relative motion
  // T_base0_base1, in the base frame at the start) from `pose`.
  Pose2 Sample(const Pose2& pose, const Pose2& motion, Rng& rng) const;
  // Moves every particle by its own sample.
  void Apply(const Pose2& motion, std::vector<PoseSample>& particles, Rng& rng) const;

 private:
  struct Step;
  Step Prepare(const Pose2& motion) const;
  Pose2 Sample(const Pose2& pose, const Step& step, Rng& rng) const;
  bool omni_ = false;
  double a1_, a2_, a3_, a4_, a5_;
};

}  // namespace locstudio
