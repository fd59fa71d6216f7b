#include "widgets/studio/keyframes.h"

#include <cmath>
#include <numbers>

namespace locstudio {

namespace {

// A camera pose as a floor pose: its position and the optical axis's
// heading (camera z for an optical frame; x when z points up or down).
Pose2 FloorPose(const Pose3& T) {
  const Eigen::Matrix3d R = T.rotation().toRotationMatrix();
  Eigen::Vector3d axis = R.col(2);
  if (std::hypot(axis.x(), axis.y()) < 0.3) axis = R.col(0);
  const Eigen::Vector3d t = T.translation();
  return Pose2(t.x(), t.y(), std::atan2(axis.y(), axis.x()));
}

// The camera mount as a floor pose.
Pose2 FloorMount(const SensorLog& log) {
  for (const Extrinsics& e : log.extrinsics) {
    if (e.sensor.find("camera") == std::string::npos && e.sensor.find("rgb") == std::string::npos) continue;
    return FloorPose(e.T_base_sensor);
  }
  return Pose2();
}

}  // namespace

std::vector<KeyframeMarker> SelectKeyframes(const SensorLog& log, const Trajectory& ground_truth, double min_distance_m,
                                            double min_angle_deg) {
  std::vector<KeyframeMarker> out;
  if (!log.has_camera || ground_truth.empty()) return out;
  const Pose2 mount = FloorMount(log);
  const double min_angle = min_angle_deg * std::numbers::pi / 180.0;
  log.ForEach<RgbdFrame>([&](const RgbdFrame& f) {
    const auto base = ground_truth.At(f.stamp);
    if (!base) return;
    const Pose2 cam = base->ToPose2() * mount;
    if (!out.empty()) {
      const Pose2& last = out.back().T_map_camera;
      const double d = std::hypot(cam.x() - last.x(), cam.y() - last.y());
      const double a = std::abs(std::remainder(cam.yaw() - last.yaw(), 2.0 * std::numbers::pi));
      if (d <= min_distance_m && a <= min_angle) return;
    }
    out.push_back({f.stamp, cam});
  });
  return out;
}

std::vector<KeyframeMarker> LibraryKeyframes(const std::vector<Keyframe>& library) {
  std::vector<KeyframeMarker> out;
  out.reserve(library.size());
  for (std::size_t i = 0; i < library.size(); ++i) {
    out.push_back({library[i].stamp, FloorPose(library[i].T_map_camera()), static_cast<int>(i)});
  }
  return out;
}

int NearestKeyframe(const std::vector<KeyframeMarker>& keyframes, const Eigen::Vector2d& p_map, double radius_m) {
  int best = -1;
  double best_d = radius_m;
  for (std::size_t i = 0; i < keyframes.size(); ++i) {
    const Pose2& k = keyframes[i].T_map_camera;
    const double d = std::hypot(k.x() - p_map.x(), k.y() - p_map.y());
    if (d <= best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace locstudio
