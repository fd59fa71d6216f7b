#pragma once
// How well a log's odometry agrees with its ground truth, step by step.
//
// For every pair of consecutive ground-truth poses inside the odometry's
// time span, the odometry's motion over the same interval (interpolated at
// the two stamps) is compared with the ground truth's motion, both in the
// body frame of the step's first pose. A filter driven by the odometry can
// only follow what these steps allow: a per-step error far above its motion
// noise, or steps where the two move in opposite directions, are where it
// loses the pose. freiburg-079's raw odometry, for example, never reports
// reversing (0 of 4790 steps) while its corrected poses reverse in 168
// steps, 3 m at a stretch.

#include <cstddef>

#include "engine/core/time.h"
#include "engine/core/trajectory.h"
#include "engine/sensors/sensor_log.h"

namespace locstudio {

struct OdometryCheckParams {
  double min_step_m = 0.02;  // a step moves "forward"/"backward" beyond this along the body x axis
};

struct OdometryCheck {
  std::size_t steps = 0;  // compared ground-truth steps
  double translation_error_median_m = 0.0;
  double translation_error_p95_m = 0.0;
  double rotation_error_median_deg = 0.0;
  double rotation_error_p95_deg = 0.0;
  std::size_t ground_truth_backward_steps = 0;
  std::size_t odometry_backward_steps = 0;
  // Steps where one moves forward and the other backward (both beyond
  // min_step_m), and the longest unbroken run of them.
  std::size_t opposite_direction_steps = 0;
  std::size_t longest_opposite_run_steps = 0;
  Timestamp longest_opposite_run_start = 0;
  Timestamp longest_opposite_run_end = 0;
  double longest_opposite_run_distance_m = 0.0;  // ground-truth path length of that run
};

// Empty result (steps == 0) when the log has no odometry or fewer than two
// ground-truth poses inside it.
OdometryCheck CheckOdometry(const SensorLog& log, const Trajectory& ground_truth,
                            const OdometryCheckParams& params = {});

}  // namespace locstudio
