#include "engine/pipeline/vo_localizer.h"

#include <chrono>
#include <cmath>
#include <utility>

#include <Eigen/Geometry>

namespace locstudio {

namespace {

// The motion `step` scaled by k along its screw axis (approximately: the
// rotation angle and the translation scaled alike).
Pose3 Scaled(const Pose3& step, double k) {
  const Eigen::AngleAxisd aa(step.rotation());
  return {Eigen::Quaterniond(Eigen::AngleAxisd(aa.angle() * k, aa.axis())), step.translation() * k};
}

class RgbdVoTracker : public VoTracker {
 public:
  explicit RgbdVoTracker(std::unique_ptr<RgbdVo> vo) : vo_(std::move(vo)) {}
  void Reset(const Pose3& T) override { vo_->Reset(T); }
  void SetPose(const Pose3& T) override { vo_->SetPose(T); }
  Expected<VoFrameResult> Track(const Image& rgb, const Image& depth) override { return vo_->Track(rgb, depth); }
  bool HasFeatures() const override { return true; }

 private:
  std::unique_ptr<RgbdVo> vo_;
};

class OpenCvTracker : public VoTracker {
 public:
  explicit OpenCvTracker(std::unique_ptr<OpenCvRgbdOdometry> odometry) : odometry_(std::move(odometry)) {}
  void Reset(const Pose3& T) override { odometry_->Reset(T); }
  void SetPose(const Pose3& T) override { odometry_->SetPose(T); }
  Expected<VoFrameResult> Track(const Image& rgb, const Image& depth) override { return odometry_->Track(rgb, depth); }
  bool HasFeatures() const override { return false; }

 private:
  std::unique_ptr<OpenCvRgbdOdometry> odometry_;
};

template <typename Config>
class VoFactory : public LocalizerFactory {
 public:
  using Maker = std::function<Expected<std::unique_ptr<VoTracker>>(const Config&, const CameraInfo&)>;
  VoFactory(std::string name, Maker make) : name_(std::move(name)), make_(std::move(make)) {}
  std::vector<ConfigView> Parameters() override { return {Bind(name_, config_)}; }
  Status Validate() const override { return ValidateConfig(config_, name_); }
  Expected<std::unique_ptr<Localizer>> Create(std::shared_ptr<const OccupancyGrid> /*map*/,
                                              std::uint64_t /*seed*/) override {
    LS_RETURN_IF_ERROR(ValidateConfig(config_, name_));
    const Config config = config_;
    const Maker make = make_;
    auto tracker = [config, make](const CameraInfo& camera) { return make(config, camera); };
    return std::unique_ptr<Localizer>(std::make_unique<VoLocalizer>(name_, config.common, tracker));
  }

 private:
  std::string name_;
  Maker make_;
  Config config_;
};

}  // namespace

const FieldTable<VoCommonConfig>& VoCommonConfig::Fields() {
  using C = VoCommonConfig;
  static const auto table =
      FieldTable<C>()
          .Enum("on_failure", &C::on_failure, {{"hold", VoFailurePolicy::kHold}, {"coast", VoFailurePolicy::kCoast}},
                "when a frame's motion is unknown: hold the last pose, or coast on the last velocity")
          .Double("coast_max", &C::coast_max_s, "s", 0.0, 1000.0,
                  "coast at most this long after the last tracked frame")
          .String("camera_sensor", &C::camera_sensor, "extrinsics entry of the camera in the log");
  return table;
}

Status VoCommonConfig::Validate() const {
  if (camera_sensor.empty()) return InvalidArgument("camera_sensor: empty (name the camera's extrinsics entry)");
  return Status::Ok();
}

const FieldTable<VoPipelineConfig>& VoPipelineConfig::Fields() {
  using C = VoPipelineConfig;
  static const auto table = FieldTable<C>().Include(&C::vo).Include(&C::common);
  return table;
}

const FieldTable<VoOpenCvPipelineConfig>& VoOpenCvPipelineConfig::Fields() {
  using C = VoOpenCvPipelineConfig;
  static const auto table = FieldTable<C>().Include(&C::odometry).Include(&C::common);
  return table;
}

VoLocalizer::VoLocalizer(std::string name, VoCommonConfig common, VoTrackerMaker make_tracker)
    : name_(std::move(name)), common_(std::move(common)), make_tracker_(std::move(make_tracker)) {}

Status VoLocalizer::SetLogInfo(const SensorLogInfo& info) {
  if (!info.has_camera) return InvalidArgument(name_ + ": the log has no camera (this pipeline needs RGB-D frames)");
  LS_ASSIGN_OR_RETURN(T_base_camera_, info.ExtrinsicsOf(common_.camera_sensor, name_ + ".camera_sensor"));
  LS_ASSIGN_OR_RETURN(tracker_, make_tracker_(info.camera));
  return Status::Ok();
}

Status VoLocalizer::Reset(const InitialPose& initial) {
  if (tracker_ == nullptr) return InvalidArgument(name_ + ": no camera intrinsics (SetLogInfo was not called)");
  const Pose3 start = initial.global ? Pose3() : Pose3::FromPose2(initial.T_map_base);
  tracker_->Reset(start * T_base_camera_);
  estimate_ = PoseEstimate{0, start.ToPose2(), initial.global ? Eigen::Matrix3d::Zero() : initial.covariance, start};
  diagnostics_ = StepDiagnostics{};
  features_ = FrameFeatures{};
  last_error_.clear();
  last_tracked_.reset();
  velocity_.reset();
  return Status::Ok();
}

void VoLocalizer::Process(const SensorEvent& event) {
  if (const auto* frame = std::get_if<RgbdFrame>(&event)) ProcessFrame(*frame);
}

Pose3 VoLocalizer::OnFailure(Timestamp stamp) const {
  const Pose3 held = *estimate_->T_map_base_3d;
  if (common_.on_failure == VoFailurePolicy::kHold || !last_tracked_ || !velocity_ || velocity_->first <= 0.0) {
    return held;
  }
  const double since_s = std::min(StampToSeconds(stamp - last_tracked_->first), common_.coast_max_s);
  return last_tracked_->second * Scaled(velocity_->second, since_s / velocity_->first);
}

void VoLocalizer::Publish(Timestamp stamp, const Pose3& T_map_base) {
  estimate_->stamp = stamp;
  estimate_->T_map_base = T_map_base.ToPose2();
  estimate_->T_map_base_3d = T_map_base;
}

void VoLocalizer::ProcessFrame(const RgbdFrame& frame) {
  diagnostics_ = StepDiagnostics{};
  diagnostics_.stamp = frame.stamp;
  features_ = FrameFeatures{};
  features_.stamp = frame.stamp;
  auto rgb = frame.Rgb();
  auto depth = rgb.ok() ? frame.Depth() : Expected<std::shared_ptr<const Image>>(rgb.status());
  Expected<VoFrameResult> result = depth.ok() ? Expected<VoFrameResult>(VoFrameResult{}) : depth.status();
  double ms = 0.0;
  if (depth.ok()) {
    features_.width = (*rgb)->width;
    features_.height = (*rgb)->height;
    const auto t0 = std::chrono::steady_clock::now();
    result = tracker_->Track(**rgb, **depth);
    ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  if (!result.ok()) {
    last_error_ = result.status().message();
    diagnostics_.tracking_failed = true;
    const Pose3 pose = OnFailure(frame.stamp);
    tracker_->SetPose(pose * T_base_camera_);
    Publish(frame.stamp, pose);
    return;
  }
  const VoFrameResult& r = *result;
  diagnostics_.update_time_ms = ms;
  if (tracker_->HasFeatures()) {
    diagnostics_.features = r.features;
    diagnostics_.matches = r.matches;
    diagnostics_.inliers = r.inliers;
    diagnostics_.ransac_iterations = r.ransac_iterations;
  }
  for (const auto& m : r.marks) {
    const auto state = m.inlier    ? FeatureMark::State::kInlier
                       : m.matched ? FeatureMark::State::kMatched
                                   : FeatureMark::State::kDetected;
    features_.marks.push_back({m.u, m.v, m.ref_u, m.ref_v, state});
  }
  const Pose3 camera_to_base = T_base_camera_.Inverse();
  if (r.outcome == VoFrameResult::Outcome::kFailed) {
    diagnostics_.tracking_failed = true;
    const Pose3 pose = OnFailure(frame.stamp);
    tracker_->SetPose(pose * T_base_camera_);
    Publish(frame.stamp, pose);
    return;
  }
  const Pose3 T_map_base = r.T_world_camera * camera_to_base;
  if (r.outcome == VoFrameResult::Outcome::kTracked) {
    diagnostics_.updated = true;
    if (last_tracked_) {
      velocity_ = {StampToSeconds(frame.stamp - last_tracked_->first), last_tracked_->second.Inverse() * T_map_base};
    }
  }
  last_tracked_ = {frame.stamp, T_map_base};
  Publish(frame.stamp, T_map_base);
}

LocalizerEntry VoEntry() {
  using Factory = VoFactory<VoPipelineConfig>;
  return {"vo",
          "RGB-D visual odometry: GFTT/BRIEF features with depth, RANSAC PnP against a local map of keyframes "
          "(RGB-TOF paper, Sec. 3; no map needed)",
          false,
          [] {
            return std::unique_ptr<LocalizerFactory>(std::make_unique<Factory>(
                "vo", [](const VoPipelineConfig& c, const CameraInfo& camera) -> Expected<std::unique_ptr<VoTracker>> {
                  LS_ASSIGN_OR_RETURN(auto vo, RgbdVo::Create(c.vo, camera));
                  return std::unique_ptr<VoTracker>(std::make_unique<RgbdVoTracker>(std::move(vo)));
                }));
          },
          true};
}

LocalizerEntry VoOpenCvEntry() {
  using Factory = VoFactory<VoOpenCvPipelineConfig>;
  return {"vo_opencv_rgbd",
          "OpenCV contrib's dense RGB-D odometry (cv::rgbd: RgbdOdometry / ICPOdometry / RgbdICPOdometry), "
          "frame to frame, for comparison with vo",
          false,
          [] {
            return std::unique_ptr<LocalizerFactory>(std::make_unique<Factory>(
                "vo_opencv_rgbd",
                [](const VoOpenCvPipelineConfig& c, const CameraInfo& camera) -> Expected<std::unique_ptr<VoTracker>> {
                  LS_ASSIGN_OR_RETURN(auto odometry, OpenCvRgbdOdometry::Create(c.odometry, camera));
                  return std::unique_ptr<VoTracker>(std::make_unique<OpenCvTracker>(std::move(odometry)));
                }));
          },
          true};
}

}  // namespace locstudio
