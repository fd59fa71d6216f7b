#pragma once
// RgbdVo: feature-based RGB-D visual odometry after "Accurate 3D
// Localization Using RGB-TOF Camera and IMU for Industrial Mobile Robots",
// Section 3 (Eqs. 1-9, Algorithm 1). Per colour + depth frame:
//
//  1. Features (Sec. 3.1, the paper's GFTT/BRIEF): Shi-Tomasi corners
//     (GFTT) refined to sub-pixel, described by ORB's BRIEF pattern at a
//     fixed orientation (Debian's OpenCV has no xfeatures2d BRIEF; with the
//     angle pinned to 0 rBRIEF is a plain BRIEF test set, which suits a
//     robot whose camera does not roll). `detector: orb` uses ORB's own
//     oriented FAST keypoints and rotated BRIEF instead.
//  2. Keypoints whose depth is unreachable are dropped (Sec. 3.2): no
//     reading, nearer than min_depth or deeper than max_depth, or on a depth
//     step (every reading within depth_edge_px must be within
//     depth_edge_ratio * z, as in engine/vision/keyframe_builder.h).
//  3. 3-D points (Eqs. 1-3): the pixel (u, v) and its raw depth d become
//     z = d / depth_scale, x = (u - cx) z / fx, y = (v - cy) z / fy in the
//     camera's optical frame (x right, y down, z forward). The paper's
//     Eqs. 4-6 write the same pinhole model about the image centre with a
//     disparity-style z; a TOF/Kinect depth image gives z directly, so we use
//     the metric form. The depth is interpolated bilinearly at the sub-pixel
//     corner (the four readings are on one surface by step 2).
//  4. Matching against a local map: the last `local_map_keyframes`
//     keyframes, each holding its features' 3-D points in the VO world
//     frame. Each keyframe is matched on its own (Hamming distance, Lowe's
//     ratio test or a cross check, a largest distance), and each keypoint of
//     the frame keeps its best match over the keyframes. Tracking against
//     keyframes rather than the previous frame keeps the error from adding
//     up frame by frame while the robot stays near a keyframe. Optionally
//     (match_window > 0; off by default: on the static-corridor log it
//     dropped the near points' large-parallax matches and cost accuracy),
//     while tracking, a match whose map point projects farther than match_window
//     from its keypoint at the constant-velocity prediction is dropped: the
//     walls' posters repeat, and a copy matched further down a corridor is
//     consistent enough to pass RANSAC (our choice; the paper is silent).
//  5. RANSAC PnP (Algorithm 1, cv::solvePnPRansac) on the 3-D map points
//     and the frame's 2-D keypoints, with the iteration count of Eq. 9,
//       N_ran = ceil( log(1 - P_ran) / log(1 - (1 - o_ran)^m) ),
//     from the wanted confidence P_ran, the expected outlier ratio o_ran
//     and the solver's sample size m (4 for P3P/AP3P, 5 for EPnP: what
//     OpenCV draws), capped at max_iterations. OpenCV lowers the count when
//     the observed outlier ratio is better than o_ran (the same formula).
//     Inliers reproject within inlier_threshold px; the pose is then
//     refined by Levenberg-Marquardt on the inliers.
//  6. The step fails (motion unknown; never a zero motion) with fewer than
//     min_features keypoints with depth, fewer than min_inliers inliers, or
//     a jump larger than max_step_translation / max_step_rotation, or a
//     step more than max_prediction_error from the constant-velocity
//     prediction (the last tracked step; at 30 Hz 0.1 m is 90 m/s^2, no
//     robot's acceleration, but a wrong PnP solution's jump). A failed
//     frame leaves the pose where the caller puts it (SetPose).
//  7. Keyframes: the frame becomes a keyframe (its points placed with the
//     estimated pose) when it moved keyframe_distance or turned
//     keyframe_rotation from the newest keyframe, or its inliers fell below
//     keyframe_min_inliers; the oldest keyframe beyond local_map_keyframes
//     is dropped. The first frame with min_features features starts the map.
//     After max_failures failed frames in a row the map restarts at the
//     caller's pose (the old keyframes are out of view by then).

#include <cstdint>
#include <memory>
#include <vector>

#include "engine/core/config.h"
#include "engine/core/pose.h"
#include "engine/core/status.h"
#include "engine/sensors/image.h"
#include "engine/sensors/sensor_types.h"

namespace locstudio {

enum class VoDetector {
  kGftt,  // Shi-Tomasi corners described by BRIEF (the paper's GFTT/BRIEF)
  kOrb,   // ORB: oriented FAST + rotated BRIEF
};

enum class VoMatching {
  kRatio,       // nearest neighbour if it beats the second by `ratio`
  kCrossCheck,  // mutual nearest neighbours
};

enum class VoPnpSolver {
  kAp3p,  // m = 4
  kP3p,   // m = 4
  kEpnp,  // m = 5
};

struct RgbdVoConfig {
  VoDetector detector = VoDetector::kGftt;
  int max_features = 800;
  double gftt_quality = 0.01;      // corner strength relative to the best corner
  double gftt_min_distance = 6.0;  // px between corners
  bool subpixel = true;            // refine GFTT corners to sub-pixel
  double min_depth_m = 0.2;
  double max_depth_m = 8.0;
  int depth_edge_px = 2;
  double depth_edge_ratio = 0.05;
  VoMatching matching = VoMatching::kRatio;
  double ratio = 0.8;
  int max_hamming = 64;          // of 256 bits
  double match_window_px = 0.0;  // gate around the constant-velocity prediction (0: off)
  // RANSAC (Eqs. 7-9).
  double ransac_confidence = 0.999;  // P_ran
  double outlier_ratio = 0.6;        // o_ran = 1 - u_ran, the ratio assumed a priori
  int max_iterations = 1000;
  VoPnpSolver solver = VoPnpSolver::kAp3p;
  double inlier_threshold_px = 2.0;
  bool refine = true;  // Levenberg-Marquardt on the inliers
  int min_features = 20;
  int min_inliers = 15;
  double max_step_translation_m = 0.5;
  double max_step_rotation_deg = 30.0;
  double max_prediction_error_m = 0.1;  // per frame, times 1 + failed frames in a row
  // Local map.
  int local_map_keyframes = 5;
  double keyframe_distance_m = 0.3;
  double keyframe_rotation_deg = 10.0;
  int keyframe_min_inliers = 80;
  int max_failures = 5;

  static const FieldTable<RgbdVoConfig>& Fields();
  Status Validate() const;
};

// Keeps freed image-sized buffers in the heap (glibc: fixed mmap and trim
// thresholds of 64 / 256 MB), once per process. OpenCV allocates its
// working images (eigenvalue maps, pyramids, blurred copies) afresh on each
// call; with glibc's adaptive thresholds, while the log reader frees a
// decoded frame's images, those came as fresh mmapped pages each frame, and
// the page faults cost 20 ms of a 640 x 480 frame's 30 ms (measured on
// the static-corridor log in a VM; 9 ms with the heap kept). Both VO
// trackers call it on creation. No-op off glibc.
void KeepImageBuffersInHeap();

// Eq. (9): RANSAC iterations for confidence p (P_ran), outlier ratio o
// (o_ran) and sample size m; at least 1, at most `cap`.
int RansacIterations(double p, double o, int m, int cap = 1 << 30);
// The sample size m the solver draws.
int SampleSize(VoPnpSolver solver);

// One tracked (or failed) frame.
struct VoFrameResult {
  enum class Outcome : std::uint8_t {
    kTracked,      // pose estimated against the local map
    kInitialized,  // first frame (or map restart): the map starts at the given pose
    kFailed,       // motion unknown
  };
  Outcome outcome = Outcome::kFailed;
  Pose3 T_world_camera;  // estimated pose (kTracked), the given pose otherwise
  bool new_keyframe = false;
  int features = 0;  // keypoints with valid depth
  int matches = 0;
  int inliers = 0;
  int ransac_iterations = 0;  // N_ran of Eq. 9 (0 when RANSAC did not run)
  // Per keypoint with depth: pixel, matched keyframe pixel (NaN if none), state.
  struct Mark {
    float u = 0, v = 0, ref_u = 0, ref_v = 0;
    bool matched = false, inlier = false;
  };
  std::vector<Mark> marks;

  bool ok() const { return outcome != Outcome::kFailed; }
};

class RgbdVo {
 public:
  // Errors: invalid config (naming the field) or camera (non-positive focal length or size).
  static Expected<std::unique_ptr<RgbdVo>> Create(const RgbdVoConfig& config, const CameraInfo& camera);
  ~RgbdVo();
  RgbdVo(const RgbdVo&) = delete;
  RgbdVo& operator=(const RgbdVo&) = delete;

  // Clears the map; the next frame starts it at T_world_camera.
  void Reset(const Pose3& T_world_camera);
  // The pose the next failure or map restart keeps (e.g. coasted by the caller).
  void SetPose(const Pose3& T_world_camera);
  const Pose3& pose() const { return T_world_camera_; }
  int keyframes() const;

  // rgb: 8-bit RGB; depth: 16-bit, camera.depth_scale units per metre,
  // registered to the colour image. Errors: wrong image type or size.
  Expected<VoFrameResult> Track(const Image& rgb, const Image& depth);

 private:
  struct Impl;
  RgbdVo(const RgbdVoConfig& config, const CameraInfo& camera);
  RgbdVoConfig config_;
  CameraInfo camera_;
  Pose3 T_world_camera_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace locstudio
