#include "engine/pipeline/reloc_localizer.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <utility>
#include <vector>

namespace locstudio {

const FieldTable<RelocTriggerConfig>& RelocTriggerConfig::Fields() {
  using C = RelocTriggerConfig;
  static const auto table =
      FieldTable<C>()
          .Double("max_spread", &C::max_spread_m, "m", 0.01, 1e4, "lost: the particle cloud is wider than this")
          .Double("min_scan_fit", &C::min_scan_fit, "", 0.0, 1.0,
                  "lost: the scan's mean sparse Scan2Map score at the estimate stays below this ...")
          .Int("lost_scans", &C::lost_scans, "scans", 1, 10000, "... for this many scans in a row")
          .Double("min_emcl_alpha", &C::min_emcl_alpha, "", 0.0, 1.0, "lost: EMCL2's alpha below this (0: not used)")
          .Double("disagree", &C::disagree_m, "m", 0.0, 1e4,
                  "a stable visual place (confirmed retrieval cluster) this far from the estimate triggers an attempt "
                  "judged by Eq. 5")
          .Double("query_interval", &C::query_interval_s, "s", 0.0, 100.0, "camera frames queried at most this often")
          .Double("attempt_interval", &C::attempt_interval_s, "s", 0.0, 100.0,
                  "relocalization attempts at most this often")
          .Double("hold", &C::hold_s, "s", 0.0, 100.0, "after an accepted relocalization, no trigger for this long")
          .Double("reinit_sigma", &C::reinit_sigma_m, "m", 1e-4, 100.0, "position sigma of the re-initialized cloud")
          .Double("reinit_sigma_yaw", &C::reinit_sigma_yaw_rad, "rad", 1e-4, 10.0,
                  "heading sigma of the re-initialized cloud")
          .Double("reinit_recognized_sigma", &C::reinit_recognized_sigma_m, "m", 1e-4, 100.0,
                  "position sigma of the cloud around a recognized view's pose (PnP with recognize_inliers)")
          .Double("reinit_recognized_sigma_yaw", &C::reinit_recognized_sigma_yaw_rad, "rad", 1e-4, 10.0,
                  "heading sigma of the cloud around a recognized view's pose")
          .String("camera_sensor", &C::camera_sensor, "extrinsics entry of the camera in the log");
  return table;
}

Status RelocTriggerConfig::Validate() const {
  if (camera_sensor.empty()) return InvalidArgument("camera_sensor: must name the camera's extrinsics entry");
  return Status::Ok();
}

const FieldTable<RelocPipelineConfig>& RelocPipelineConfig::Fields() {
  using C = RelocPipelineConfig;
  static const auto table = FieldTable<C>().Include(&C::trigger).Include(&C::relocalizer);
  return table;
}

namespace {

class RelocLocalizer : public Localizer {
 public:
  RelocLocalizer(std::string name, const RelocPipelineConfig& config, std::unique_ptr<Localizer> tracker,
                 std::shared_ptr<const OccupancyGrid> map)
      : name_(std::move(name)), config_(config), tracker_(std::move(tracker)), map_(std::move(map)) {}

  std::string Name() const override { return name_; }

  Status SetLogInfo(const SensorLogInfo& info) override {
    if (!info.has_camera) return InvalidArgument(name_ + ": the log has no camera (relocalization needs RGB frames)");
    camera_ = info.camera;
    LS_ASSIGN_OR_RETURN(T_base_camera_, info.ExtrinsicsOf(config_.trigger.camera_sensor, "reloc.camera_sensor"));
    return tracker_->SetLogInfo(info);
  }

  Status SetHybridMap(std::shared_ptr<const HybridMap> map) override {
    LS_ASSIGN_OR_RETURN(relocalizer_, Relocalizer::Create(std::move(map), map_, config_.relocalizer));
    return tracker_->SetHybridMap(nullptr);
  }

  Status Reset(const InitialPose& initial) override {
    if (relocalizer_ == nullptr) {
      return InvalidArgument(name_ + ": no keyframe library (the run's map is not a hybrid map with keyframes)");
    }
    LS_RETURN_IF_ERROR(tracker_->Reset(initial));
    unlocalized_ = initial.global;
    poor_fit_scans_ = 0;
    last_scan_.reset();
    last_odom_.reset();
    last_query_.reset();
    last_attempt_.reset();
    hold_until_ = 0;
    reinitialized_ = reset_in_step_ = false;
    attempts_.clear();
    relocalizer_->ResetTracking();
    return Status::Ok();
  }

  void Process(const SensorEvent& event) override {
    if (const auto* odom = std::get_if<Odometry>(&event)) last_odom_ = *odom;
    if (const auto* frame = std::get_if<RgbdFrame>(&event)) {
      ProcessFrame(*frame);
      return;
    }
    tracker_->Process(event);
    if (const auto* scan = std::get_if<LaserScan>(&event)) {
      reset_in_step_ = reinitialized_;
      reinitialized_ = false;
      last_scan_ = *scan;
      const auto est = tracker_->Estimate();
      last_fit_ = est ? relocalizer_->ScanFit(*scan, est->T_map_base) : 0.0;
      poor_fit_scans_ = last_fit_ < config_.trigger.min_scan_fit ? poor_fit_scans_ + 1 : 0;
    }
  }

  std::optional<PoseEstimate> Estimate() const override { return tracker_->Estimate(); }

  StepDiagnostics Diagnostics() const override {
    StepDiagnostics d = tracker_->Diagnostics();
    if (std::isnan(d.scan_match_score)) d.scan_match_score = last_fit_;
    d.reset = d.reset || reset_in_step_;
    return d;
  }

  std::vector<PoseSample> Particles() const override { return tracker_->Particles(); }
  const std::vector<RelocAttempt>* RelocAttempts() const override { return &attempts_; }

 private:
  // Why the tracker needs a relocalization now ("" when it does not), and
  // whether it is lost (then it has no current pose to judge against).
  std::string Trigger(const RelocObservation& obs, const PoseEstimate* est, bool* lost) const {
    const RelocTriggerConfig& t = config_.trigger;
    const StepDiagnostics d = tracker_->Diagnostics();
    *lost = true;
    if (est == nullptr || unlocalized_) return "no pose yet";
    if (d.spread_m > t.max_spread_m) return "particle spread " + Fixed(d.spread_m) + " m";
    if (poor_fit_scans_ >= t.lost_scans) return "scan fit " + Fixed(last_fit_) + " at the estimate";
    if (t.min_emcl_alpha > 0.0 && d.emcl_alpha < t.min_emcl_alpha) return "EMCL2 alpha " + Fixed(d.emcl_alpha);
    *lost = false;
    if (obs.stable_place) {
      const double away = (obs.stable_place->translation() - est->T_map_base.translation()).norm();
      if (away > t.disagree_m) return "stable visual place " + Fixed(away) + " m away";
    }
    return "";
  }

  static std::string Fixed(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    return buf;
  }

  static bool Due(const std::optional<Timestamp>& last, Timestamp now, double interval_s) {
    return !last || StampToSeconds(now - *last) >= interval_s;
  }

  void ProcessFrame(const RgbdFrame& frame) {
    const Timestamp now = frame.stamp;
    if (!Due(last_query_, now, config_.trigger.query_interval_s)) return;
    auto rgb = frame.Rgb();
    if (!rgb.ok()) return;
    last_query_ = now;
    auto obs = relocalizer_->Observe(**rgb, now);
    if (!obs.ok() || obs->blind || !last_scan_ || now < hold_until_) return;
    if (!Due(last_attempt_, now, config_.trigger.attempt_interval_s)) return;
    const auto est = tracker_->Estimate();
    bool lost = true;
    const std::string why = Trigger(*obs, est ? &*est : nullptr, &lost);
    if (why.empty()) return;
    last_attempt_ = now;
    const Pose2 current = est ? est->T_map_base : Pose2();
    RelocAttempt a =
        relocalizer_->Attempt(*obs, **rgb, camera_, T_base_camera_, *last_scan_, lost ? nullptr : &current, why);
    if (a.accepted) Reinitialize(a.pose, Recognized(a), now);
    attempts_.push_back(std::move(a));
  }

  // Whether the accepted pose is a recognized view's PnP pose (the header).
  bool Recognized(const RelocAttempt& a) const {
    return !a.candidates.empty() && a.candidates.front().pnp_refined &&
           RelocRecognized(config_.relocalizer, a.candidates.front().pnp_inliers);
  }

  void Reinitialize(const Pose2& pose, bool recognized, Timestamp now) {
    const RelocTriggerConfig& t = config_.trigger;
    InitialPose init = InitialPose::At(pose);
    const double s = recognized ? t.reinit_recognized_sigma_m : t.reinit_sigma_m;
    const double s_yaw = recognized ? t.reinit_recognized_sigma_yaw_rad : t.reinit_sigma_yaw_rad;
    init.covariance = Eigen::Vector3d(s * s, s * s, s_yaw * s_yaw).asDiagonal();
    if (!tracker_->Reset(init).ok()) return;
    // The filter counts odometry from the next reading; hand it the last one.
    if (last_odom_) tracker_->Process(SensorEvent(*last_odom_));
    unlocalized_ = false;
    poor_fit_scans_ = 0;
    hold_until_ = now + SecondsToStamp(t.hold_s);
    reinitialized_ = true;
  }

  std::string name_;
  RelocPipelineConfig config_;
  std::unique_ptr<Localizer> tracker_;
  std::shared_ptr<const OccupancyGrid> map_;
  std::unique_ptr<Relocalizer> relocalizer_;
  CameraInfo camera_;
  Pose3 T_base_camera_;
  bool unlocalized_ = false;
  int poor_fit_scans_ = 0;
  double last_fit_ = StepDiagnostics::kNaN;
  std::optional<LaserScan> last_scan_;
  std::optional<Odometry> last_odom_;
  std::optional<Timestamp> last_query_, last_attempt_;
  Timestamp hold_until_ = 0;
  bool reinitialized_ = false;  // since the last scan
  bool reset_in_step_ = false;  // the last scan's step began with a re-initialization
  std::vector<RelocAttempt> attempts_;
};

class RelocFactory : public LocalizerFactory {
 public:
  RelocFactory(std::string name, std::unique_ptr<LocalizerFactory> base)
      : name_(std::move(name)), base_(std::move(base)) {}

  std::vector<ConfigView> Parameters() override {
    std::vector<ConfigView> views{Bind("reloc", config_)};
    for (ConfigView& v : base_->Parameters()) views.push_back(std::move(v));
    return views;
  }
  Status Validate() const override {
    LS_RETURN_IF_ERROR(ValidateConfig(config_, "reloc"));
    return base_->Validate();
  }
  Expected<std::unique_ptr<Localizer>> Create(std::shared_ptr<const OccupancyGrid> map, std::uint64_t seed) override {
    LS_RETURN_IF_ERROR(ValidateConfig(config_, "reloc"));
    if (map == nullptr) return InvalidArgument(name_ + ": needs a map");
    LS_ASSIGN_OR_RETURN(auto tracker, base_->Create(map, seed));
    return std::unique_ptr<Localizer>(std::make_unique<RelocLocalizer>(name_, config_, std::move(tracker), map));
  }

 private:
  std::string name_;
  std::unique_ptr<LocalizerFactory> base_;
  RelocPipelineConfig config_;
};

}  // namespace

LocalizerEntry RelocEntry(const std::string& name, const std::string& description,
                          std::function<std::unique_ptr<LocalizerFactory>()> base) {
  LocalizerEntry entry{name, description, true,
                       [name, base = std::move(base)] {
                         return std::unique_ptr<LocalizerFactory>(std::make_unique<RelocFactory>(name, base()));
                       },
                       true};
  entry.needs_keyframes = true;
  return entry;
}

}  // namespace locstudio
