// Errors at pre-surveyed ground-truth points: the VACF paper's Eq. (7),
// RMSE = sqrt(1/N sum_i (pred_i - gt_i)^2) for x, y and theta (Tables 4-7).
#include <cmath>

#include "engine/eval/evaluation.h"

namespace locstudio {

namespace {
constexpr double kRadToDeg = 180.0 / M_PI;
}  // namespace

Expected<GtPointsResult> ComputeGtPointErrors(const std::vector<GroundTruthPoint>& points, const Trajectory& est,
                                              const EvaluationConfig& config) {
  LS_RETURN_IF_ERROR(ValidateConfig(config, "evaluate"));
  if (points.empty()) return DataError("ground-truth points: none given");
  if (est.empty()) return DataError("ground-truth points: the estimated trajectory is empty");
  const Duration max_difference = SecondsToStamp(config.gt_point_max_difference_s);

  GtPointsResult r;
  double sum_x = 0, sum_y = 0, sum_yaw = 0;
  std::size_t yaw_count = 0;
  for (const GroundTruthPoint& p : points) {
    GtPointError e;
    e.name = p.name;
    e.stamp = p.stamp;
    const std::size_t closest = est.ClosestIndex(p.stamp);
    e.matched = std::abs(static_cast<double>(est[closest].stamp) - static_cast<double>(p.stamp)) <=
                static_cast<double>(max_difference);
    if (e.matched) {
      // Interpolated inside the estimate's time span, the closest pose at its ends.
      const Pose2 at = est.At(p.stamp).value_or(est[closest].pose).ToPose2();
      e.est_x_m = at.x();
      e.est_y_m = at.y();
      e.est_yaw_rad = at.yaw();
      e.dx_m = at.x() - p.x_m;
      e.dy_m = at.y() - p.y_m;
      e.dyaw_deg = p.has_yaw ? AngleDiff(at.yaw(), p.yaw_rad) * kRadToDeg : 0.0;
      ++r.matched;
      sum_x += e.dx_m * e.dx_m;
      sum_y += e.dy_m * e.dy_m;
      if (p.has_yaw) {
        sum_yaw += e.dyaw_deg * e.dyaw_deg;
        ++yaw_count;
      }
    }
    r.points.push_back(std::move(e));
  }
  if (r.matched == 0) {
    return DataError("ground-truth points: none of the " + std::to_string(points.size()) +
                     " points has an estimated pose within " + std::to_string(config.gt_point_max_difference_s) +
                     " s of its stamp (evaluate.gt_point_max_difference)");
  }
  const auto n = static_cast<double>(r.matched);
  r.rmse_x_m = std::sqrt(sum_x / n);
  r.rmse_y_m = std::sqrt(sum_y / n);
  r.rmse_xy_m = std::sqrt((sum_x + sum_y) / n);
  r.rmse_yaw_deg = yaw_count > 0 ? std::sqrt(sum_yaw / static_cast<double>(yaw_count)) : 0.0;
  return r;
}

}  // namespace locstudio
