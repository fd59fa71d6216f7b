#pragma once
// Wheel odometry with the odometry motion model of Probabilistic Robotics
// (Thrun, Burgard & Fox 2005, Table 5.6): each true increment is split into
// rot1, trans, rot2, and each part is perturbed with zero-mean Gaussian noise
// of variance
//   rot1:  alpha1 rot1^2 + alpha2 trans^2
//   trans: alpha3 trans^2 + alpha4 (rot1^2 + rot2^2)
//   rot2:  alpha1 rot2^2 + alpha2 trans^2.
// The noisy increments are chained into T_odom_base (the odometry frame is
// the robot's start pose), so the error drifts as real odometry does.

#include <cstdint>

#include "engine/core/pose.h"
#include "engine/core/rng.h"
#include "engine/sensors/sensor_types.h"
#include "engine/sim/scenario.h"

namespace locstudio {

class OdometrySim {
 public:
  OdometrySim(const OdometrySettings& settings, std::uint64_t seed);

  // A noisy version of the increment `true_delta` (T_prev_cur). Draws three
  // Gaussians whatever the motion.
  Pose2 SampleIncrement(const Pose2& true_delta);

  // The next odometry event: chains SampleIncrement(true_delta) and reports
  // the velocities of the noisy increment over dt_s.
  Odometry Step(Timestamp stamp, const Pose2& true_delta, double dt_s);
  // The first event (identity pose, no motion).
  Odometry Start(Timestamp stamp) const;

 private:
  OdometrySettings settings_;
  Rng rng_;
  Pose2 T_odom_base_;
};

}  // namespace locstudio
