#include "engine/pipeline/mcl_localizers.h"

#include <chrono>

#include "engine/mcl/amcl.h"
#include "engine/mcl/emcl2.h"
#include "engine/mcl/mcl.h"

namespace locstudio {

namespace {

// One adapter for the three filters; they share SetPose /
// GlobalLocalization / Update / particles() / estimate().
template <typename Filter>
class ParticleFilterLocalizer : public Localizer {
 public:
  ParticleFilterLocalizer(std::string name, std::unique_ptr<Filter> filter)
      : name_(std::move(name)), filter_(std::move(filter)) {}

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
    const FilterUpdate u = filter_->Update(motion_, *scan);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (u.updated) motion_ = Pose2();
    StepDiagnostics d;
    d.stamp = scan->stamp;
    d.updated = u.updated;
    d.update_time_ms = ms;
    d.particles = static_cast<int>(filter_->particles().size());
    d.ess = u.ess;
    d.spread_m = filter_->estimate().spread_m;
    d.spread_rad = filter_->estimate().spread_rad;
    d.emcl_alpha = u.emcl_alpha;
    d.reset = u.reset;
    diagnostics_ = d;
  }

  std::optional<PoseEstimate> Estimate() const override {
    if (!initialized_) return std::nullopt;
    PoseEstimate e;
    e.stamp = stamp_;
    e.T_map_base = filter_->estimate().mean * motion_;
    e.covariance = filter_->estimate().covariance;
    return e;
  }

  StepDiagnostics Diagnostics() const override { return diagnostics_; }

  std::vector<Particle> Particles() const override {
    std::vector<Particle> out;
    out.reserve(filter_->particles().size());
    for (const auto& p : filter_->particles()) out.push_back({p.pose, p.weight});
    return out;
  }

 private:
  void Accumulate(const Pose2& T_odom_base) {
    if (have_odom_) motion_ = motion_ * (last_odom_.Inverse() * T_odom_base);
    last_odom_ = T_odom_base;
    have_odom_ = true;
  }

  std::string name_;
  std::unique_ptr<Filter> filter_;
  Pose2 motion_;  // odometry motion since the filter's last update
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

  std::vector<ConfigView> Parameters() override { return {Bind(name_, config_)}; }

  Expected<std::unique_ptr<Localizer>> Create(std::shared_ptr<const OccupancyGrid> map,
                                              std::uint64_t seed) override {
    if (map == nullptr) return InvalidArgument(name_ + ": needs a map");
    auto filter = Filter::Create(std::move(map), config_, seed);
    if (!filter.ok()) return filter.status();
    return std::unique_ptr<Localizer>(
        std::make_unique<ParticleFilterLocalizer<Filter>>(name_, std::move(filter).value()));
  }

 private:
  std::string name_;
  Config config_;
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
