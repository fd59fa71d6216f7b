#pragma once
// Keyframes of a log with a camera (Qt-free): the camera's pose in the map
// at RGB-D frames, one marker each time the camera moved more than
// `min_distance_m` or turned more than `min_angle_deg` since the last marker
// (the usual keyframe rule of visual SLAM front ends, e.g. ORB-SLAM's
// distance/angle gating). The pose is the ground truth at the frame's stamp
// composed with the camera mount (log extrinsics named like the camera);
// the heading is the optical axis projected on the floor.

#include <vector>

#include "engine/core/pose.h"
#include "engine/core/time.h"
#include "engine/core/trajectory.h"
#include "engine/sensors/sensor_log.h"
#include "maps/keyframe.h"

namespace locstudio {

struct KeyframeMarker {
  Timestamp stamp = 0;  // the RGB-D frame's stamp
  Pose2 T_map_camera;
  int library_index = -1;  // into the map's keyframe library (LibraryKeyframes); -1: from the log
};

std::vector<KeyframeMarker> SelectKeyframes(const SensorLog& log, const Trajectory& ground_truth,
                                            double min_distance_m = 0.5, double min_angle_deg = 15.0);

// The keyframes of a hybrid map's library, one marker each, in library
// order: the camera's floor pose T_map_base * T_base_camera as above.
std::vector<KeyframeMarker> LibraryKeyframes(const std::vector<Keyframe>& library);

// The index of the marker nearest `p_map` within `radius_m`, or -1.
int NearestKeyframe(const std::vector<KeyframeMarker>& keyframes, const Eigen::Vector2d& p_map, double radius_m);

}  // namespace locstudio
