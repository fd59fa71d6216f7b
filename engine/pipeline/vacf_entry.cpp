// The "vacf" registry entry: its section's field table and the factory that
// builds the consensus filter's inputs from the registry's factories.

#include <memory>
#include <utility>
#include <vector>

#include "engine/pipeline/vacf_localizer.h"

namespace locstudio {

namespace {

// A factory that forwards to one shared by several owners: the VO factory
// serves both vacf.voe=vo and the vio_ekf factory's inner VO, so one "vo"
// section reaches whichever runs.
class SharedFactory : public LocalizerFactory {
 public:
  explicit SharedFactory(std::shared_ptr<LocalizerFactory> shared) : shared_(std::move(shared)) {}
  std::vector<ConfigView> Parameters() override { return shared_->Parameters(); }
  Status Validate() const override { return shared_->Validate(); }
  Expected<std::unique_ptr<Localizer>> Create(std::shared_ptr<const OccupancyGrid> map, std::uint64_t seed) override {
    return shared_->Create(std::move(map), seed);
  }

 private:
  std::shared_ptr<LocalizerFactory> shared_;
};

class VacfFactory : public LocalizerFactory {
 public:
  explicit VacfFactory(const VacfInputFactories& f)
      : lidar_odom_(f.lidar_odom()), mcl_(f.mcl()), emcl2_(f.emcl2()), vo_(f.vo()) {
    std::shared_ptr<LocalizerFactory> vo = vo_;
    vio_ekf_ = f.vio_ekf([vo] { return std::unique_ptr<LocalizerFactory>(std::make_unique<SharedFactory>(vo)); });
  }

  std::vector<ConfigView> Parameters() override {
    std::vector<ConfigView> views{Bind("vacf", config_)};
    // vio_ekf's views end with its inner VO's, the shared "vo" section.
    for (LocalizerFactory* f : {lidar_odom_.get(), mcl_.get(), emcl2_.get(), vio_ekf_.get()}) {
      for (ConfigView& v : f->Parameters()) views.push_back(std::move(v));
    }
    return views;
  }
  Status Validate() const override {
    LS_RETURN_IF_ERROR(ValidateConfig(config_, "vacf"));
    LS_RETURN_IF_ERROR(lidar_odom_->Validate());
    LS_RETURN_IF_ERROR(Pl().Validate());
    return Voe().Validate();
  }
  Expected<std::unique_ptr<Localizer>> Create(std::shared_ptr<const OccupancyGrid> map, std::uint64_t seed) override {
    LS_RETURN_IF_ERROR(ValidateConfig(config_, "vacf"));
    LS_ASSIGN_OR_RETURN(auto loe, lidar_odom_->Create(map, seed));
    LS_ASSIGN_OR_RETURN(auto pl, Pl().Create(map, seed));
    LS_ASSIGN_OR_RETURN(auto voe, Voe().Create(map, seed));
    return std::unique_ptr<Localizer>(
        std::make_unique<VacfLocalizer>(config_, std::move(loe), std::move(pl), std::move(voe), seed));
  }

 private:
  LocalizerFactory& Pl() const { return config_.pl == VacfPl::kMcl ? *mcl_ : *emcl2_; }
  LocalizerFactory& Voe() const { return config_.voe == VacfVoe::kVo ? *vo_ : *vio_ekf_; }

  VacfPipelineConfig config_;
  std::unique_ptr<LocalizerFactory> lidar_odom_, mcl_, emcl2_;
  std::shared_ptr<LocalizerFactory> vo_;
  std::unique_ptr<LocalizerFactory> vio_ekf_;
};

}  // namespace

const FieldTable<VacfPipelineConfig>& VacfPipelineConfig::Fields() {
  using C = VacfPipelineConfig;
  static const auto table =
      FieldTable<C>()
          .Include(&C::filter)
          .Enum("pl", &C::pl, {{"mcl", VacfPl::kMcl}, {"emcl2", VacfPl::kEmcl2}},
                "the probabilistic localization input (PL): EMCL2 (the paper's) or plain MCL; their settings in "
                "their own sections")
          .Enum("voe", &C::voe, {{"vo", VacfVoe::kVo}, {"vio_ekf", VacfVoe::kVioEkf}},
                "the visual odometry input (VOE): our RGB-D VO, or the VO fused with the IMU's gyro")
          .Enum("feedback", &C::feedback, {{"none", VacfFeedback::kNone}, {"odometry", VacfFeedback::kOdometry}},
                "how the fused pose feeds back: the odometry inputs (LOE, VOE) re-based on it each step, their "
                "increments applied to it (odometry), or not at all (none)")
          .Double("pl_reseed_distance", &C::pl_reseed_distance_m, "m", 0, 1e4,
                  "PL is reset at the fused pose when farther from it than this (0: never)")
          .Double("pl_reseed_sigma", &C::pl_reseed_sigma_m, "m", 1e-4, 100, "position sigma of a PL re-seed")
          .Double("pl_reseed_sigma_yaw", &C::pl_reseed_sigma_yaw_rad, "rad", 1e-4, 10, "heading sigma of a PL re-seed")
          .Nested("people", &C::people)
          .Nested("flow", &C::flow);
  return table;
}

LocalizerEntry VacfEntry(VacfInputFactories factories) {
  LocalizerEntry entry{"vacf",
                       "visually adaptive consensus filter (Kang & Lee, Sec. 3): the average consensus of LiDAR "
                       "odometry, EMCL2 and visual odometry, chosen by the number of people in view, corrected by "
                       "the optical flow",
                       true,
                       [factories = std::move(factories)] {
                         return std::unique_ptr<LocalizerFactory>(std::make_unique<VacfFactory>(factories));
                       },
                       true};
  return entry;
}

}  // namespace locstudio
