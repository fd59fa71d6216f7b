#pragma once
// The keyframe library of the hybrid map (section 4 of "A Study of
// Sensor-Fusion Mechanism for Mobile Robot Global Localization", Chen et
// al.; maps/hybrid_map.h): camera frames of a log, taken at known poses,
// each with what relocalization needs later, the GIST of section 5.1 and
// the ORB features with their 3-D map-frame points of section 5.3.
//
// For each RGB-D frame of the log, in log order, BuildKeyframeLibrary:
//
//  1. looks up T_map_base at the frame's stamp (interpolated in the
//     trajectory); a frame outside it is skipped;
//  2. decides whether the frame is a keyframe (the rule below);
//  3. computes the GIST of its colour image (engine/vision/gist.h);
//  4. detects keypoints (ORB's FAST + Harris, or Shi-Tomasi corners) in the
//     grey image and describes them with ORB (rBRIEF, 32 bytes);
//  5. back-projects each keypoint with valid depth through the pinhole
//     model (the paper's pre-processing step of section 5.3):
//       z = depth / depth_scale, X = (u - cx) z / fx, Y = (v - cy) z / fy,
//     and moves the point into the map frame with T_map_base * T_base_camera;
//     a keypoint on a depth step (a corner against the background, where
//     the reading at its pixel may be either side's) gets no point (our
//     choice: the paper does not say; a 5 x 5 window, 5 % of the depth);
//  6. keeps the colour and depth images PNG-encoded (maps/keyframe.h).
//
// The keyframe rule. Section 4 collects keyframes "according to the
// odometer interval Δx_i and time interval Δt_i": frames are selected by
// how far the robot moved, because frames close in pose are almost
// identical and the library must stay small, and also after a time
// interval, because the scene changes (people, objects) even while the
// robot stands still. So a frame becomes a keyframe when, since the last
// keyframe, EITHER the base moved at least min_distance_m, OR it turned at
// least min_rotation_deg (the view changes most when the robot turns in
// place, which Δx alone misses), OR at least min_interval_s passed. The
// first frame with a pose is always a keyframe.
//
// A blind frame (grey-level std below min_image_std: a covered lens, a
// dark room; GreyLevelStd) is never a keyframe (our rule, the paper's
// library is recorded with the camera seeing): its GIST would match every
// blind query and its place would have no features, while the next frame
// that sees, still due by the rule above, takes its place. A mapping run
// with the lens covered for 2 s along a corridor otherwise left 2 m of it
// with black keyframes only, and a robot set down there was not found by
// the camera until it had driven out of them.

#include <cstddef>
#include <string>
#include <vector>

#include "engine/core/config.h"
#include "engine/core/pose.h"
#include "engine/core/progress.h"
#include "engine/core/status.h"
#include "engine/core/time.h"
#include "engine/core/trajectory.h"
#include "engine/sensors/sensor_stream.h"
#include "engine/vision/gist.h"
#include "maps/keyframe.h"

namespace locstudio {

enum class KeypointDetector {
  kOrb,   // ORB's own oriented FAST with Harris ranking (cv::ORB)
  kGftt,  // Shi-Tomasi corners (cv::GFTTDetector), described by ORB
};

struct KeyframeBuilderConfig {
  double min_distance_m = 0.5;     // Δx: a keyframe once the base moved this far
  double min_rotation_deg = 15.0;  // or turned this much
  double min_interval_s = 1.0;     // Δt: or this long passed
  int orb_features = 500;          // keypoints per keyframe, at most
  double min_image_std = 5.0;      // frames with a smaller grey-level std are blind: no keyframe
  KeypointDetector orb_detector = KeypointDetector::kOrb;
  double max_depth_m = 8.0;  // deeper readings give a keypoint no 3-D point
  // Nor does a keypoint on a depth step: every reading within depth_edge_px
  // pixels must be valid and within depth_edge_ratio * z of its depth z.
  int depth_edge_px = 2;
  double depth_edge_ratio = 0.05;
  // Extrinsics entry of the camera (SensorLogInfo::extrinsics): T_base_camera.
  std::string camera_sensor = "camera";
  GistConfig gist;

  static const FieldTable<KeyframeBuilderConfig>& Fields();
  Status Validate() const;
};

// ORB keypoints and descriptors of a colour image, as a keyframe gets them
// (config's detector and feature count); a query frame matched against the
// keyframes (engine/vision/keyframe_pnp.h) is described the same way.
struct OrbFeatures {
  std::vector<OrbKeypoint> keypoints;
  std::vector<OrbDescriptor> descriptors;  // one per keypoint
};
OrbFeatures DetectOrbFeatures(const Image& rgb, const KeyframeBuilderConfig& config);

// The rule above, on its own so tests and tools can ask it.
bool IsKeyframe(const Pose3& T_map_base_last, Timestamp stamp_last, const Pose3& T_map_base, Timestamp stamp,
                const KeyframeBuilderConfig& config);

struct KeyframeLibraryResult {
  std::vector<Keyframe> keyframes;  // ids 0, 1, 2, ... in log order
  std::size_t frames = 0;           // camera frames in the log
  std::size_t frames_without_pose = 0;
  std::size_t frames_blind = 0;  // due frames skipped as blind (grey-level std below min_image_std)
  std::size_t points = 0;        // keypoints with a 3-D point, over all keyframes
};

// Errors: invalid config (naming the field), a log without a camera or
// without the camera's extrinsics, an image that cannot be read or has
// the wrong size or type, kCancelled when `cancel` fires.
Expected<KeyframeLibraryResult> BuildKeyframeLibrary(const LogSource& log, const Trajectory& T_map_base,
                                                     const KeyframeBuilderConfig& config,
                                                     const ProgressFn& progress = {},
                                                     const CancelToken* cancel = nullptr);

}  // namespace locstudio
