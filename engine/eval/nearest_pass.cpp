// The closest point on each segment of the trajectory's polyline (the
// projection clamped to the segment), the nearest over all segments.
#include "engine/eval/nearest_pass.h"

#include <algorithm>
#include <cmath>

namespace locstudio {

namespace {

// Where along segment a -> b (0 at a, 1 at b) the point p is closest.
double ClosestFraction(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  if (length2 <= 0.0) return 0.0;
  return std::clamp((p - a).dot(ab) / length2, 0.0, 1.0);
}

}  // namespace

Expected<NearestPass> FindNearestPass(const Trajectory& trajectory, const Eigen::Vector2d& p_world) {
  if (trajectory.empty()) return DataError("nearest pass: the trajectory is empty");
  const auto xy = [&](std::size_t i) -> Eigen::Vector2d { return trajectory[i].pose.translation().head<2>(); };
  const auto yaw = [&](std::size_t i) { return trajectory[i].pose.ToPose2().yaw(); };

  NearestPass best;
  best.stamp = trajectory[0].stamp;
  best.p_world = xy(0);
  best.distance_m = (p_world - best.p_world).norm();
  best.yaw_rad = yaw(0);
  for (std::size_t i = 0; i + 1 < trajectory.size(); ++i) {
    const Eigen::Vector2d a = xy(i), b = xy(i + 1);
    const double f = ClosestFraction(a, b, p_world);
    const Eigen::Vector2d closest = a + f * (b - a);
    const double d = (p_world - closest).norm();
    if (d >= best.distance_m) continue;  // not nearer than an earlier pass: equally near, the earliest wins
    const Timestamp t0 = trajectory[i].stamp, t1 = trajectory[i + 1].stamp;
    best.stamp = t0 + static_cast<Duration>(std::llround(f * static_cast<double>(t1 - t0)));
    best.p_world = closest;
    best.distance_m = d;
    best.yaw_rad = NormalizeAngle(yaw(i) + f * AngleDiff(yaw(i + 1), yaw(i)));
    best.segment = i;
  }
  return best;
}

}  // namespace locstudio
