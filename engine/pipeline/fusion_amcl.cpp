#include "engine/pipeline/fusion_amcl.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "engine/reloc/relocalizer.h"

namespace locstudio {

const FieldTable<FusionAmclConfig>& FusionAmclConfig::Fields() {
  using C = FusionAmclConfig;
  static const auto table =
      FieldTable<C>()
          .Int("top_n", &C::top_n, "keyframes", 1, 1000, "keyframes retrieved per query frame (GIST, Eq. 1)")
          .Double("sigma", &C::sigma_m, "m", 0.01, 100.0, "position spread of a retrieved keyframe's likelihood")
          .Double("sigma_yaw", &C::sigma_yaw_rad, "rad", 0.01, 10.0, "heading spread of a keyframe's likelihood")
          .Double("exponent", &C::exponent, "", 0.0, 100.0,
                  "weighting of the keyframes by (d_nrs / best d_nrs)^exponent")
          .Double("floor", &C::floor, "", 0.0, 1.0, "visual likelihood far from every retrieved keyframe")
          .Double("query_interval", &C::query_interval_s, "s", 0.0, 100.0, "camera frames queried at most this often")
          .Double("inject_share", &C::inject_share, "", 0.0, 1.0,
                  "share of AMCL's injected particles drawn around the retrieved keyframes (the rest uniform)")
          .Double("inject_sigma", &C::inject_sigma_m, "m", 0.0, 100.0,
                  "position spread of the particles injected around a keyframe")
          .Double("inject_sigma_yaw", &C::inject_sigma_yaw_rad, "rad", 0.0, 10.0,
                  "heading spread of the particles injected around a keyframe");
  return table;
}

Status FusionAmclConfig::Validate() const { return Status::Ok(); }

namespace {

class FusionAmclLocalizer : public Localizer {
 public:
  FusionAmclLocalizer(const FusionAmclConfig& config, std::unique_ptr<Localizer> amcl,
                      std::shared_ptr<const OccupancyGrid> map)
      : config_(config), amcl_(std::move(amcl)), map_(std::move(map)) {}

  std::string Name() const override { return "fusion_amcl"; }
  Status SetLogInfo(const SensorLogInfo& info) override {
    if (!info.has_camera) return InvalidArgument("fusion_amcl: the log has no camera (the fusion needs RGB frames)");
    return amcl_->SetLogInfo(info);
  }
  Status SetHybridMap(std::shared_ptr<const HybridMap> map) override {
    RelocalizerConfig retrieval;
    retrieval.top_n = config_.top_n;
    LS_ASSIGN_OR_RETURN(retrieval_, Relocalizer::Create(std::move(map), map_, retrieval));
    return Status::Ok();
  }
  Status Reset(const InitialPose& initial) override {
    if (retrieval_ == nullptr) return InvalidArgument("fusion_amcl: no keyframe library (the map is not a hybrid map)");
    last_query_.reset();
    return amcl_->Reset(initial);
  }
  void Process(const SensorEvent& event) override {
    if (const auto* frame = std::get_if<RgbdFrame>(&event)) {
      Query(*frame);
      return;
    }
    amcl_->Process(event);
  }
  std::optional<PoseEstimate> Estimate() const override { return amcl_->Estimate(); }
  StepDiagnostics Diagnostics() const override { return amcl_->Diagnostics(); }
  std::vector<PoseSample> Particles() const override { return amcl_->Particles(); }

 private:
  void Query(const RgbdFrame& frame) {
    if (last_query_ && StampToSeconds(frame.stamp - *last_query_) < config_.query_interval_s) return;
    auto rgb = frame.Rgb();
    if (!rgb.ok()) return;
    last_query_ = frame.stamp;
    auto obs = retrieval_->Observe(**rgb, frame.stamp);
    if (!obs.ok() || obs->top.empty()) return;
    struct Place {
      Pose2 pose;
      double weight;
    };
    std::vector<Place> places;
    const double best = std::max(obs->top.front().d_nrs, 1e-9);
    for (const RelocMatch& m : obs->top) places.push_back({m.pose, std::pow(m.d_nrs / best, config_.exponent)});
    SetProposal(places);
    const double two_s2 = 2.0 * config_.sigma_m * config_.sigma_m;
    const double two_y2 = 2.0 * config_.sigma_yaw_rad * config_.sigma_yaw_rad;
    const double floor = config_.floor;
    amcl_->SetObservationLikelihood([places = std::move(places), two_s2, two_y2, floor](const Pose2& x) {
      double v = 0.0;
      for (const Place& p : places) {
        const double d2 = (x.translation() - p.pose.translation()).squaredNorm();
        const double dyaw = AngleDiff(x.yaw(), p.pose.yaw());
        v = std::max(v, p.weight * std::exp(-d2 / two_s2 - dyaw * dyaw / two_y2));
      }
      return floor + (1.0 - floor) * v;
    });
  }

  // AMCL's injected particles: a share around the places (by weight), on
  // free cells; the rest (nullopt) uniform.
  template <typename Places>
  void SetProposal(const Places& places) {
    if (config_.inject_share <= 0.0 || places.empty()) return;
    std::vector<Pose2> poses;
    std::vector<double> cumulative;
    double total = 0.0;
    for (const auto& p : places) {
      poses.push_back(p.pose);
      cumulative.push_back(total += p.weight);
    }
    amcl_->SetInjectionProposal(
        [this, poses = std::move(poses), cumulative = std::move(cumulative), total](Rng& rng) -> std::optional<Pose2> {
          if (rng.Uniform() >= config_.inject_share || total <= 0.0) return std::nullopt;
          const auto it = std::lower_bound(cumulative.begin(), cumulative.end(), rng.Uniform(0.0, total));
          const Pose2& k =
              poses[std::min<std::size_t>(static_cast<std::size_t>(it - cumulative.begin()), poses.size() - 1)];
          for (int attempt = 0; attempt < 5; ++attempt) {
            const Eigen::Vector2d p(rng.Gaussian(k.x(), config_.inject_sigma_m),
                                    rng.Gaussian(k.y(), config_.inject_sigma_m));
            const auto cell = map_->WorldToCell(p);
            if (!cell || map_->At(cell->x(), cell->y()) < 0 || map_->At(cell->x(), cell->y()) > kFreeMax) continue;
            return Pose2(p.x(), p.y(), NormalizeAngle(rng.Gaussian(k.yaw(), config_.inject_sigma_yaw_rad)));
          }
          return std::nullopt;
        });
  }

  static constexpr int kFreeMax = 25;  // FreeSpaceSampler's free threshold (map_server's 0.25)
  FusionAmclConfig config_;
  std::unique_ptr<Localizer> amcl_;
  std::shared_ptr<const OccupancyGrid> map_;
  std::unique_ptr<Relocalizer> retrieval_;
  std::optional<Timestamp> last_query_;
};

class FusionAmclFactory : public LocalizerFactory {
 public:
  explicit FusionAmclFactory(std::unique_ptr<LocalizerFactory> amcl) : amcl_(std::move(amcl)) {}
  std::vector<ConfigView> Parameters() override {
    std::vector<ConfigView> views{Bind("fusion", config_)};
    for (ConfigView& v : amcl_->Parameters()) views.push_back(std::move(v));
    return views;
  }
  Status Validate() const override {
    LS_RETURN_IF_ERROR(ValidateConfig(config_, "fusion"));
    return amcl_->Validate();
  }
  Expected<std::unique_ptr<Localizer>> Create(std::shared_ptr<const OccupancyGrid> map, std::uint64_t seed) override {
    LS_RETURN_IF_ERROR(ValidateConfig(config_, "fusion"));
    if (map == nullptr) return InvalidArgument("fusion_amcl: needs a map");
    LS_ASSIGN_OR_RETURN(auto amcl, amcl_->Create(map, seed));
    return std::unique_ptr<Localizer>(std::make_unique<FusionAmclLocalizer>(config_, std::move(amcl), map));
  }

 private:
  std::unique_ptr<LocalizerFactory> amcl_;
  FusionAmclConfig config_;
};

}  // namespace

LocalizerEntry FusionAmclEntry(std::function<std::unique_ptr<LocalizerFactory>()> amcl) {
  LocalizerEntry entry{"fusion_amcl",
                       "AMCL with its particle weights multiplied by a GIST similarity likelihood (the comparator "
                       "\"fusion AMCL\" of Chen et al., Sec. 7.3)",
                       true,
                       [amcl = std::move(amcl)] {
                         return std::unique_ptr<LocalizerFactory>(std::make_unique<FusionAmclFactory>(amcl()));
                       },
                       true};
  entry.needs_keyframes = true;
  return entry;
}

}  // namespace locstudio
