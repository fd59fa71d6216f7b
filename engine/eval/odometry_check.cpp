#include "engine/eval/odometry_check.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/sensors/sensor_types.h"

namespace locstudio {

namespace {

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

int Direction(double forward_m, double min_step_m) {
  if (forward_m > min_step_m) return 1;
  if (forward_m < -min_step_m) return -1;
  return 0;
}

}  // namespace

OdometryCheck CheckOdometry(const SensorLog& log, const Trajectory& gt, const OdometryCheckParams& params) {
  OdometryCheck r;
  Trajectory odom;
  log.ForEach<Odometry>([&](const Odometry& o) { odom.Add(o.stamp, o.T_odom_base); });
  if (odom.size() < 2 || gt.size() < 2) return r;

  std::vector<double> translation_errors, rotation_errors;
  std::size_t run = 0;
  Timestamp run_start = 0;
  double run_distance = 0.0;
  bool have_previous = false;
  Pose2 gt_prev, odom_prev;
  Timestamp stamp_prev = 0;
  for (const StampedPose& g : gt) {
    const std::optional<Pose3> o = odom.At(g.stamp, InterpolationMode::kSE2);
    if (!o) {
      have_previous = false;
      continue;
    }
    const Pose2 gt_pose = g.pose.ToPose2(), odom_pose = o->ToPose2();
    if (have_previous && g.stamp > stamp_prev) {
      const Pose2 gt_step = gt_prev.Inverse() * gt_pose;
      const Pose2 odom_step = odom_prev.Inverse() * odom_pose;
      ++r.steps;
      translation_errors.push_back((gt_step.translation() - odom_step.translation()).norm());
      rotation_errors.push_back(std::abs(NormalizeAngle(gt_step.yaw() - odom_step.yaw())) * 180.0 / M_PI);
      const int gd = Direction(gt_step.x(), params.min_step_m);
      const int od = Direction(odom_step.x(), params.min_step_m);
      if (gd < 0) ++r.ground_truth_backward_steps;
      if (od < 0) ++r.odometry_backward_steps;
      if (gd * od < 0) {
        ++r.opposite_direction_steps;
        if (run == 0) {
          run_start = stamp_prev;
          run_distance = 0.0;
        }
        ++run;
        run_distance += gt_step.translation().norm();
        if (run > r.longest_opposite_run_steps) {
          r.longest_opposite_run_steps = run;
          r.longest_opposite_run_start = run_start;
          r.longest_opposite_run_end = g.stamp;
          r.longest_opposite_run_distance_m = run_distance;
        }
      } else if (gd != 0 || od != 0) {
        run = 0;  // a step too short to tell keeps the run going
      }
    }
    gt_prev = gt_pose;
    odom_prev = odom_pose;
    stamp_prev = g.stamp;
    have_previous = true;
  }
  r.translation_error_median_m = Quantile(translation_errors, 0.5);
  r.translation_error_p95_m = Quantile(translation_errors, 0.95);
  r.rotation_error_median_deg = Quantile(rotation_errors, 0.5);
  r.rotation_error_p95_deg = Quantile(rotation_errors, 0.95);
  return r;
}

}  // namespace locstudio
