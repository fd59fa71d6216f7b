#include "engine/pipeline/mcl_localizers.h"

#include <chrono>

#include "engine/mcl/amcl.h"
#include "engine/mcl/emcl2.h"
#include "engine/mcl/mcl.h"
#include "engine/scanmatch/lidar_odometry.h"

namespace locstudio {

namespace {

enum class MotionSource {
  kOdometry,       // "odometry": the wheel odometry
  kLidarOdometry,  // "lidar_odom": a LidarOdometry seeded with the wheel odometry
};

// Where the filter's motion update takes its motion from, and the LiDAR
// odometry's settings for motion_source=lidar_odom; keys of the filter's
// own section (amcl.motion_source, amcl.lidar_odom.search.linear_window).
struct MotionSourceConfig {
  MotionSource motion_source = MotionSource::kOdometry;
  LidarOdometryConfig lidar_odom;

  static const FieldTable<MotionSourceConfig>& Fields() {
    static const auto table =
        FieldTable<MotionSourceConfig>()
            .Enum("motion_source", &MotionSourceConfig::motion_source,
                  {{"odometry", MotionSource::kOdometry}, {"lidar_odom", MotionSource::kLidarOdometry}},
                  "motion between updates: the wheel odometry, or LiDAR odometry (scan-to-submap matching with "
                  "the wheel odometry as its prior; settings under lidar_odom) for odometry that slips or loses "
                  "its sign")
            .Nested("lidar_odom", &MotionSourceConfig::lidar_odom);
    return table;
  }
  Status Validate() const { return Status::Ok(); }
};

// One adapter for the three filters (ParticleFilter: SetPose /
// GlobalLocalization / Update / particles() / estimate()).
class ParticleFilterLocalizer : public Localizer {
 public:
  // With `lidar_odometry`, the filter moves by its increments between scans
  // instead of the wheel odometry's, which then only seeds its matching.
  ParticleFilterLocalizer(std::string name, std::unique_ptr<ParticleFilter> filter,
                          std::unique_ptr<LidarOdometry> lidar_odometry = nullptr)
      : name_(std::move(name)), filter_(std::move(filter)), lidar_odometry_(std::move(lidar_odometry)) {}

  std::string Name() const override { return name_; }

  Status Reset(const InitialPose& initial) override {
    if (initial.global) {
      LS_RETURN_IF_ERROR(filter_->GlobalLocalization());
    } else {
      filter_->SetPose(initial.T_map_base, initial.covariance);
    }
    motion_ = Pose2();
    have_odom_ = false;
    odom_events_seen_ = false;
    odom_at_prev_scan_.reset();
    if (lidar_odometry_ != nullptr) lidar_odometry_->Reset(Pose2());
    initialized_ = true;
    stamp_ = 0;
    diagnostics_ = StepDiagnostics{};
    return Status::Ok();
  }

  void Process(const SensorEvent& event) override {
    if (const auto* odom = std::get_if<Odometry>(&event)) {
      odom_events_seen_ = true;
      Accumulate(odom->T_odom_base);
      return;
    }
    const auto* scan = std::get_if<LaserScan>(&event);
    if (scan == nullptr || !initialized_) return;
    if (!odom_events_seen_ && scan->has_odom_pose) Accumulate(scan->T_odom_base);
    stamp_ = scan->stamp;
    const auto start = std::chrono::steady_clock::now();
    double match_score = StepDiagnostics::kNaN;
    if (lidar_odometry_ != nullptr) {
      // The wheel odometry since the previous scan is the matcher's prior;
      // the matched increment is the filter's motion.
      std::optional<Pose2> delta;
      if (have_odom_ && odom_at_prev_scan_) delta = odom_at_prev_scan_->Inverse() * last_odom_;
      if (have_odom_) odom_at_prev_scan_ = last_odom_;
      const Pose2 before = lidar_odometry_->pose();
      const ScanMatchResult r = lidar_odometry_->AddScan(*scan, delta);
      lidar_motion_ = lidar_motion_ * (before.Inverse() * r.T_map_base);
      if (r.matched) match_score = r.score;
    }
    const Pose2& motion = lidar_odometry_ != nullptr ? lidar_motion_ : motion_;
    const FilterUpdate u = filter_->Update(motion, *scan);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (u.updated) {
      motion_ = Pose2();
      lidar_motion_ = Pose2();
    }
    StepDiagnostics d;
    d.stamp = scan->stamp;
    d.updated = u.updated;
    d.update_time_ms = ms;
    d.particles = static_cast<int>(filter_->particles().size());
    d.ess = u.ess;
    if (u.updated) d.weighed = u.weighed;
    d.spread_m = filter_->estimate().spread_m;
    d.spread_rad = filter_->estimate().spread_rad;
    d.emcl_alpha = u.emcl_alpha;
    d.reset = u.reset;
    d.scan_match_score = match_score;
    diagnostics_ = d;
  }

  std::optional<PoseEstimate> Estimate() const override {
    if (!initialized_) return std::nullopt;
    PoseEstimate e;
    e.stamp = stamp_;
    e.T_map_base = filter_->estimate().mean * (lidar_odometry_ != nullptr ? lidar_motion_ : motion_);
    e.covariance = filter_->estimate().covariance;
    return e;
  }

  StepDiagnostics Diagnostics() const override { return diagnostics_; }

  std::vector<PoseSample> Particles() const override { return filter_->particles(); }
  void SetObservationLikelihood(std::function<double(const Pose2&)> likelihood) override {
    filter_->SetObservationLikelihood(std::move(likelihood));
  }
  void SetInjectionProposal(std::function<std::optional<Pose2>(Rng&)> proposal) override {
    filter_->SetInjectionProposal(std::move(proposal));
  }

 private:
  void Accumulate(const Pose2& T_odom_base) {
    if (have_odom_) motion_ = motion_ * (last_odom_.Inverse() * T_odom_base);
    last_odom_ = T_odom_base;
    have_odom_ = true;
  }

  std::string name_;
  std::unique_ptr<ParticleFilter> filter_;
  std::unique_ptr<LidarOdometry> lidar_odometry_;  // motion_source lidar_odom only
  Pose2 motion_;                                   // odometry motion since the filter's last update
  Pose2 lidar_motion_;                             // LiDAR odometry motion since the filter's last update
  std::optional<Pose2> odom_at_prev_scan_;
  Pose2 last_odom_;
  bool have_odom_ = false;
  bool odom_events_seen_ = false;
  bool initialized_ = false;
  Timestamp stamp_ = 0;
  StepDiagnostics diagnostics_;
};

template <typename Filter, typename Config>
class ParticleFilterFactory : public LocalizerFactory {
 public:
  explicit ParticleFilterFactory(std::string name) : name_(std::move(name)) {}

  // One section: the filter's fields, then motion_source and lidar_odom.*.
  std::vector<ConfigView> Parameters() override {
    const ConfigView filter = Bind(name_, config_);
    const ConfigView motion = Bind(name_, motion_);
    std::vector<BoundField> fields = filter.fields();
    fields.insert(fields.end(), motion.fields().begin(), motion.fields().end());
    return {ConfigView(name_, std::move(fields))};
  }

  Status Validate() const override {
    LS_RETURN_IF_ERROR(ValidateConfig(config_, name_));
    return ValidateConfig(motion_, name_);
  }

  Expected<std::unique_ptr<Localizer>> Create(std::shared_ptr<const OccupancyGrid> map, std::uint64_t seed) override {
    if (map == nullptr) return InvalidArgument(name_ + ": needs a map");
    LS_RETURN_IF_ERROR(ValidateConfig(motion_, name_));
    auto filter = Filter::Create(std::move(map), config_, seed);
    if (!filter.ok()) return filter.status();
    std::unique_ptr<LidarOdometry> lidar_odometry;
    if (motion_.motion_source == MotionSource::kLidarOdometry) {
      lidar_odometry = std::make_unique<LidarOdometry>(motion_.lidar_odom);
    }
    return std::unique_ptr<Localizer>(
        std::make_unique<ParticleFilterLocalizer>(name_, std::move(filter).value(), std::move(lidar_odometry)));
  }

 private:
  std::string name_;
  Config config_;
  MotionSourceConfig motion_;
};

}  // namespace

LocalizerEntry MclEntry() {
  return {"mcl", "Monte Carlo localization: fixed particle count, likelihood field (textbook baseline)", true,
          [] { return std::make_unique<ParticleFilterFactory<Mcl, MclConfig>>("mcl"); }};
}

LocalizerEntry AmclEntry() {
  return {"amcl", "Adaptive MCL as nav2_amcl: KLD-sampling, random-particle recovery, nav2 parameters", true,
          [] { return std::make_unique<ParticleFilterFactory<Amcl, AmclConfig>>("amcl"); }};
}

LocalizerEntry Emcl2Entry() {
  return {"emcl2", "EMCL2: MCL with expansion resetting (Ueda's emcl2, the VACF paper's MCL)", true,
          [] { return std::make_unique<ParticleFilterFactory<Emcl2, Emcl2Config>>("emcl2"); }};
}

}  // namespace locstudio
