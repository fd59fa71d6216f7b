#pragma once
// OpenCvRgbdOdometry: the peer of RgbdVo (rgbd_vo.h) for comparison, OpenCV
// contrib's dense RGB-D odometry (cv::rgbd, libopencv-contrib):
//  * "rgbd": cv::rgbd::RgbdOdometry, photometric alignment of the two
//    frames' intensities (Steinbruecker et al., "Real-Time Visual Odometry
//    from Dense RGB-D Images");
//  * "icp": cv::rgbd::ICPOdometry, point-to-plane ICP of the depth images
//    (KinectFusion);
//  * "rgbd_icp": cv::rgbd::RgbdICPOdometry, both energies summed.
// Frame to frame: each frame is aligned to the previous one (what the
// OpenCV classes do), T_world_cur = T_world_prev * Rt^-1, where
// dst_p = Rt * src_p maps the previous frame's points into the current
// one. A failed alignment (OpenCV returns false, e.g. beyond
// max_translation / max_rotation, or too few valid pixels) is a failed step:
// the pose stays where the caller puts it (SetPose), and the next frame is
// aligned to this one. Our VO's field names are reused where they mean the
// same (min_depth, max_depth).

#include <memory>

#include "engine/core/config.h"
#include "engine/core/pose.h"
#include "engine/core/status.h"
#include "engine/sensors/image.h"
#include "engine/sensors/sensor_types.h"
#include "engine/vision/rgbd_vo.h"

namespace locstudio {

enum class OpenCvOdometryMethod { kRgbd, kIcp, kRgbdIcp };

struct OpenCvRgbdOdometryConfig {
  OpenCvOdometryMethod method = OpenCvOdometryMethod::kRgbd;
  double min_depth_m = 0.2;
  double max_depth_m = 8.0;
  double max_depth_diff_m = 0.07;   // correspondences with a larger depth difference are dropped
  double max_points_part = 0.07;    // share of the pixels used
  double max_translation_m = 0.15;  // a larger step fails
  double max_rotation_deg = 15.0;

  static const FieldTable<OpenCvRgbdOdometryConfig>& Fields();
  Status Validate() const;
};

class OpenCvRgbdOdometry {
 public:
  static Expected<std::unique_ptr<OpenCvRgbdOdometry>> Create(const OpenCvRgbdOdometryConfig& config,
                                                              const CameraInfo& camera);
  ~OpenCvRgbdOdometry();
  OpenCvRgbdOdometry(const OpenCvRgbdOdometry&) = delete;
  OpenCvRgbdOdometry& operator=(const OpenCvRgbdOdometry&) = delete;

  void Reset(const Pose3& T_world_camera);
  void SetPose(const Pose3& T_world_camera) { T_world_camera_ = T_world_camera; }
  const Pose3& pose() const { return T_world_camera_; }

  // Same images as RgbdVo::Track. The result's outcome and pose are set;
  // features, matches and inliers are 0 (a dense method has none).
  Expected<VoFrameResult> Track(const Image& rgb, const Image& depth);

 private:
  struct Impl;
  OpenCvRgbdOdometry(const OpenCvRgbdOdometryConfig& config, const CameraInfo& camera);
  OpenCvRgbdOdometryConfig config_;
  CameraInfo camera_;
  Pose3 T_world_camera_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace locstudio
