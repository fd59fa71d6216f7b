#pragma once
// The visual odometry pipelines, stepping on RGB-D frames
// (Localizer::StepKind() = kRgbd):
//  * "vo": our feature-based RGB-D VO (engine/vision/rgbd_vo.h; RGB-TOF
//    paper, Sec. 3: GFTT/BRIEF, depth back-projection, RANSAC PnP with the
//    iterations of Eq. 9, frame-to-keyframe tracking against a local map);
//  * "vo_opencv_rgbd": OpenCV contrib's dense cv::rgbd odometry
//    (engine/vision/rgbd_vo_opencv.h), method rgbd / icp / rgbd_icp.
// Neither needs a map: the map frame is the frame of the start pose (a
// global start starts at its origin). The camera's intrinsics come from the
// log (SensorLogInfo::camera, via Localizer::SetLogInfo) and T_base_camera
// from its extrinsics entry `camera_sensor`. The estimate is the base pose,
// T_map_base = T_map_camera * T_base_camera^-1, in full 6-DoF
// (PoseEstimate::T_map_base_3d; T_map_base is its planar projection).
//
// A frame whose motion cannot be estimated (too few features, matches or
// inliers; OpenCV's alignment failing) is reported as such:
// Diagnostics().tracking_failed = true and updated = false, never as a zero
// motion. What the estimate then does is `on_failure`:
//  * "hold": the pose stays at the last tracked one;
//  * "coast": the last tracked velocity (6-DoF twist between the last two
//    tracked frames) carries the pose on, for at most coast_max seconds
//    since the last tracked frame, then it holds.
// Either way the VO continues from that pose. A consumer that fuses the VO
// (the VO+IMU EKF) reads tracking_failed and ignores the estimate then.
// Diagnostics per frame: features, matches, inliers, ransac_iterations
// (-1 for the dense peer), tracking_failed, update_time_ms (the tracking,
// without image decoding). LastFeatures(): every keypoint with depth and,
// for a matched one, its pixel in the keyframe it matched (vo only).

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "engine/pipeline/localizer.h"
#include "engine/pipeline/registry.h"
#include "engine/vision/rgbd_vo.h"
#include "engine/vision/rgbd_vo_opencv.h"

namespace locstudio {

enum class VoFailurePolicy { kHold, kCoast };

// The keys every VO pipeline has besides its tracker's.
struct VoCommonConfig {
  VoFailurePolicy on_failure = VoFailurePolicy::kCoast;
  double coast_max_s = 1.0;
  std::string camera_sensor = "camera";  // extrinsics entry: T_base_camera

  static const FieldTable<VoCommonConfig>& Fields();
  Status Validate() const;
};

struct VoPipelineConfig {
  RgbdVoConfig vo;  // its keys directly under the section "vo"
  VoCommonConfig common;

  static const FieldTable<VoPipelineConfig>& Fields();
  Status Validate() const { return Status::Ok(); }
};

struct VoOpenCvPipelineConfig {
  OpenCvRgbdOdometryConfig odometry;  // its keys directly under "vo_opencv_rgbd"
  VoCommonConfig common;

  static const FieldTable<VoOpenCvPipelineConfig>& Fields();
  Status Validate() const { return Status::Ok(); }
};

// What the localizer drives: RgbdVo or OpenCvRgbdOdometry.
class VoTracker {
 public:
  virtual ~VoTracker() = default;
  virtual void Reset(const Pose3& T_world_camera) = 0;
  virtual void SetPose(const Pose3& T_world_camera) = 0;
  virtual Expected<VoFrameResult> Track(const Image& rgb, const Image& depth) = 0;
  virtual bool HasFeatures() const = 0;  // features / matches / inliers mean something
};

using VoTrackerMaker = std::function<Expected<std::unique_ptr<VoTracker>>(const CameraInfo&)>;

class VoLocalizer : public Localizer {
 public:
  VoLocalizer(std::string name, VoCommonConfig common, VoTrackerMaker make_tracker);

  std::string Name() const override { return name_; }
  Status SetLogInfo(const SensorLogInfo& info) override;
  Status Reset(const InitialPose& initial) override;
  void Process(const SensorEvent& event) override;
  std::optional<PoseEstimate> Estimate() const override { return estimate_; }
  StepDiagnostics Diagnostics() const override { return diagnostics_; }
  SensorKind StepKind() const override { return SensorKind::kRgbd; }
  const FrameFeatures* LastFeatures() const override { return &features_; }

  // The error of the last frame that could not be read (empty if none).
  const std::string& last_error() const { return last_error_; }

 private:
  void ProcessFrame(const RgbdFrame& frame);
  void Publish(Timestamp stamp, const Pose3& T_map_base);
  Pose3 OnFailure(Timestamp stamp) const;

  std::string name_;
  VoCommonConfig common_;
  VoTrackerMaker make_tracker_;
  std::unique_ptr<VoTracker> tracker_;
  Pose3 T_base_camera_;
  std::optional<PoseEstimate> estimate_;
  StepDiagnostics diagnostics_;
  FrameFeatures features_;
  std::string last_error_;
  // The last two tracked base poses and stamps, for coasting.
  std::optional<std::pair<Timestamp, Pose3>> last_tracked_;
  std::optional<std::pair<double, Pose3>> velocity_;  // seconds and motion of the last tracked step
};

// name "vo", needs_map = false, needs_camera = true, section "vo".
LocalizerEntry VoEntry();
// name "vo_opencv_rgbd", needs_map = false, needs_camera = true, section "vo_opencv_rgbd".
LocalizerEntry VoOpenCvEntry();

}  // namespace locstudio
