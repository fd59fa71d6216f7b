#pragma once
// "vio_ekf": visual odometry fused with an IMU by the 15-state EKF of
// "Accurate 3D Localization Using RGB-TOF Camera and IMU for Industrial
// Mobile Robots", Sec. 4 (engine/fusion/vio_ekf.h), as a Localizer.
//
// It owns an inner visual-odometry Localizer (the "vo" pipeline, or any
// other that steps on RGB-D frames) and wraps it:
//  * RgbdFrame: the frame goes to the inner VO; the filter predicts to the
//    frame's stamp. If the VO tracked the frame (its Diagnostics()
//    .tracking_failed is false and it has an estimate), a VO measurement
//    updates the filter with the VO mask (Table I):
//      - pose: Estimate()->T_map_base_3d, or the planar pose lifted to 3-D;
//      - linear velocity: the motion between the previous and this VO pose
//        as a constant body-frame twist over the frame interval (the
//        translation part of the SE(3) log, not the chord, which would
//        point inward on a curve) — only when the previous frame was
//        tracked too;
//      - acceleration: the change of that body-frame velocity over the
//        frame interval — only when the previous velocity exists (three
//        tracked frames in a row).
//    Components not available are left out of the mask. The velocity and
//    acceleration errors are correlated with the pose errors and from one
//    frame to the next, which the filter does not model (nor does
//    robot_localization, the paper's EKF): set vo_velocity_sigma and
//    vo_acceleration_sigma from the VO's frame-to-frame precision, or mask
//    them out.
//    When the VO fails there is no VO update: the filter keeps predicting,
//    corrected by the gyro (the paper's point: fast motion and white
//    walls). Once the VO tracks again, its poses are taken as
//    `vo_after_loss` says:
//      - "reanchor" (default): the VO's frame may have moved (a
//        frame-to-frame VO carries on from the pose it held): the first
//        tracked frame after the loss ties the VO's pose to the filter's
//        (T_map_vo = T_map_base(filter) * T_vo_base^-1) and updates nothing;
//        later VO poses measure T_map_vo * T_vo_base;
//      - "absolute": the VO relocalized in the map frame; its poses update
//        the filter as they come.
//  * Imu: predict to the IMU stamp, then update with the gyro rates rotated
//    into the base frame (IMU mask). The rotation base <- IMU is identity,
//    as the paper assumes (Sec. 4.1, end: the IMU sits on the camera's
//    origin), unless the log's extrinsics give one (SetLogInfo, through
//    ImuRotationOf; or SetImuRotation). A sample without gyro (TUM) updates only the
//    accelerations, if the mask selects them (gravity removed with the
//    filter's roll and pitch). Table I does not fuse the accelerometer; on
//    a curve it measures the inertial acceleration, which differs from the
//    state's rate of the body-frame velocity by w x v (vio_ekf.h).
//  * Other events go to the inner VO unchanged.
// One step per camera frame (StepKind kRgbd). Diagnostics of a step: the
// inner VO's features, matches, inliers, ransac_iterations and
// tracking_failed; `nis` of this frame's VO update (NaN when the VO failed:
// the IMU updates between frames are not reported), `updated` when that
// update ran; update_time_ms the whole frame (inner VO and filter);
// spread_m / spread_rad from the filter's covariance.
// Estimate: the filter's 6-DoF pose, its planar projection and the (x, y,
// yaw) block of P.

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "engine/fusion/vio_ekf.h"
#include "engine/pipeline/localizer.h"
#include "engine/pipeline/registry.h"

namespace locstudio {

enum class VoAfterLoss {
  kReanchor,  // "reanchor"
  kAbsolute,  // "absolute"
};

// Section "vio_ekf": the filter's keys (VioEkfConfig) and vo_after_loss.
struct VioEkfPipelineConfig {
  VioEkfConfig filter;  // its keys directly under the section
  VoAfterLoss vo_after_loss = VoAfterLoss::kReanchor;

  static const FieldTable<VioEkfPipelineConfig>& Fields();
  Status Validate() const { return Status::Ok(); }
};

class VioEkfLocalizer : public Localizer {
 public:
  // `inner_vo` must not be null; `config` validated.
  VioEkfLocalizer(const VioEkfPipelineConfig& config, std::unique_ptr<Localizer> inner_vo);

  std::string Name() const override { return "vio_ekf"; }
  // Hands the log's info to the inner VO (its camera) and takes the IMU's
  // rotation from the log's extrinsics (ImuRotationOf).
  Status SetLogInfo(const SensorLogInfo& info) override;
  Status Reset(const InitialPose& initial) override;
  void Process(const SensorEvent& event) override;
  std::optional<PoseEstimate> Estimate() const override { return estimate_; }
  StepDiagnostics Diagnostics() const override { return diagnostics_; }
  SensorKind StepKind() const override { return SensorKind::kRgbd; }
  const FrameFeatures* LastFeatures() const override { return inner_->LastFeatures(); }

  // Rotation base <- IMU applied to the gyro and accelerometer.
  void SetImuRotation(const Eigen::Matrix3d& R_base_imu) { R_base_imu_ = R_base_imu; }

  const VioEkf& filter() const { return filter_; }
  // VO updates the NIS gate rejected since Reset.
  int rejected_updates() const { return rejected_; }
  const Localizer& inner() const { return *inner_; }

 private:
  // A tracked VO pose at a frame, and the velocity derived from it.
  struct VoSample {
    Timestamp stamp = 0;
    Pose3 T_map_base;
    std::optional<Eigen::Vector3d> velocity_base;
  };

  void PredictTo(Timestamp stamp);
  void ProcessFrame(const SensorEvent& event, Timestamp stamp);
  void ProcessImu(const Imu& imu);
  // Forms the VO measurement of `sample` (velocity, acceleration from the
  // previous sample) and updates; returns the update's result.
  EkfUpdateResult UpdateWithVo(VoSample& sample);
  void PublishEstimate(Timestamp stamp);
  Pose3 FilterPose() const;

  VioEkfPipelineConfig config_;
  std::unique_ptr<Localizer> inner_;
  VioEkf filter_;
  StateMask vo_mask_{};
  StateMask imu_mask_{};
  VioEkf::Covariance vo_R_;
  VioEkf::Covariance imu_R_;
  Eigen::Matrix3d R_base_imu_ = Eigen::Matrix3d::Identity();
  std::optional<Timestamp> filter_stamp_;
  std::optional<VoSample> prev_vo_;  // the previous frame's, if it was tracked
  Pose3 T_map_vo_;                   // the VO's frame in the map (reanchor)
  bool vo_lost_ = false;             // a frame failed since the last tracked one
  int rejected_ = 0;
  std::optional<PoseEstimate> estimate_;
  StepDiagnostics diagnostics_;
};

// The log's extrinsics rotation of the sensor named `imu_sensor`, or
// identity when the log has no such entry (the paper's assumption).
Eigen::Matrix3d ImuRotationOf(const SensorLogInfo& info, const std::string& imu_sensor = "imu");

// name "vio_ekf", needs_map = false, needs_camera = true. Its factory's
// Parameters() are its own section "vio_ekf" (VioEkfPipelineConfig) followed by the
// inner VO factory's views (e.g. "vo"), so `--set vio_ekf.two_d_mode=true`
// and `--set vo.<key>=...` both reach a run. Create builds the inner VO
// through the VO factory (same map and seed) and wraps it.
LocalizerEntry VioEkfEntry(std::function<std::unique_ptr<LocalizerFactory>()> make_vo_factory);

}  // namespace locstudio
