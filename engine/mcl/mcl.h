#pragma once
// Plain Monte Carlo localization (Thrun et al., Probabilistic Robotics,
// Table 8.2): a fixed number of particles, the odometry motion model, the
// laser model (likelihood_field_prob by default) and low-variance resampling
// when the effective sample size drops below resample_ess_ratio * N. No
// KLD-sampling and no recovery: the textbook baseline for AMCL and EMCL2.

#include <cstdint>
#include <memory>
#include <vector>

#include "engine/core/config.h"
#include "engine/mcl/laser_model.h"
#include "engine/mcl/motion_model.h"
#include "engine/mcl/particle_filter.h"

namespace locstudio {

struct MclConfig : OdomMotionConfig, LaserModelConfig {
  int particles = 1000;
  double update_min_d = 0.25;       // m
  double update_min_a = 0.2;        // rad
  int resample_interval = 1;        // filter updates between resampling checks
  double resample_ess_ratio = 0.5;  // resample when ESS < ratio * N

  static const FieldTable<MclConfig>& Fields();
  Status Validate() const;
};

class Mcl : public ParticleFilter {
 public:
  // Validates `config`; the map must stay alive as long as the filter.
  static Expected<std::unique_ptr<Mcl>> Create(std::shared_ptr<const OccupancyGrid> map, const MclConfig& config,
                                               std::uint64_t seed);

  // Table 8.2: prediction, correction, and resampling when the weights have
  // degenerated.
  FilterUpdate Update(const Pose2& motion, const LaserScan& scan) override;

 private:
  Mcl(std::shared_ptr<const OccupancyGrid> map, const MclConfig& config, std::uint64_t seed);

  MclConfig config_;
  OdomMotionModel motion_model_;
  std::unique_ptr<LaserModel> laser_model_;
  std::vector<PoseSample> scratch_;
};

}  // namespace locstudio
