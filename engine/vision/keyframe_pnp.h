#pragma once
// Pose refinement against a keyframe, Sec. 5.3 of Li et al., global
// relocalization from a hybrid grid/keyframe map: the query frame's ORB
// features are matched to the keyframe's, RANSAC PnP solves the camera pose
// from the matches' 3-D map points (maps/keyframe.h: back-projected from
// the keyframe's depth when the map was built), and the result is used only
// with more than `min_inliers` (12, the paper's threshold) inliers;
// otherwise the keyframe's own pose is the rough pose ("a non-optimal but
// feasible option", refined later by the LiDAR tracker).
//
// Choices (the paper is silent): matches are each query descriptor's
// nearest keyframe descriptor by Hamming distance among the keypoints with a
// 3-D point, kept when within `max_hamming` and below `ratio` times the
// second nearest (Lowe's test); RANSAC uses OpenCV's SQPnP solver with
// `reprojection_px` and `ransac_iterations` (the iterative solver, without a
// first guess, returned poses kilometres off for points on one wall), then
// a Levenberg-Marquardt refinement on the inliers. The pose returned is the base's:
// T_map_base = T_map_camera * T_base_camera^-1, with the query camera's
// mounting.

#include "engine/core/config.h"
#include "engine/core/pose.h"
#include "engine/core/status.h"
#include "engine/sensors/sensor_types.h"
#include "engine/vision/keyframe_builder.h"
#include "maps/keyframe.h"

namespace locstudio {

struct KeyframePnpConfig {
  int min_inliers = 12;          // the PnP pose is used with more inliers than this (Sec. 5.3)
  int max_hamming = 64;          // bits: a farther nearest descriptor is no match
  double ratio = 0.8;            // nearest / second nearest at most this
  double reprojection_px = 3.0;  // RANSAC inlier threshold
  int ransac_iterations = 300;

  static const FieldTable<KeyframePnpConfig>& Fields();
  Status Validate() const;
};

struct KeyframePnpResult {
  int matches = 0;       // descriptor matches with a 3-D point
  int inliers = 0;       // RANSAC inliers (0 when PnP was not tried or failed)
  bool refined = false;  // inliers > min_inliers: T_map_base is PnP's
  Pose3 T_map_base;      // PnP's pose when refined, else the keyframe's
};

// `query` described with DetectOrbFeatures; `camera` and `T_base_camera`
// the query camera's intrinsics and mounting. Errors: a keyframe whose
// arrays disagree (Keyframe::Validate), or non-positive intrinsics.
Expected<KeyframePnpResult> RefineAgainstKeyframe(const OrbFeatures& query, const CameraInfo& camera,
                                                  const Pose3& T_base_camera, const Keyframe& keyframe,
                                                  const KeyframePnpConfig& config);

}  // namespace locstudio
