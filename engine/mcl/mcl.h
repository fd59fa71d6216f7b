#pragma once
// Plain Monte Carlo localization (Thrun et al., Probabilistic Robotics,
// Table 8.2): a fixed number of particles, the odometry motion model, the
// laser model (likelihood field by default) and low-variance resampling
// when the effective sample size drops below resample_ess_ratio * N. No
// KLD-sampling and no recovery: the textbook baseline for AMCL and EMCL2.

#include <cstdint>
#include <memory>
#include <vector>

#include "engine/core/config.h"
#include "engine/core/rng.h"
#include "engine/mcl/filter_update.h"
#include "engine/mcl/free_space_sampler.h"
#include "engine/mcl/laser_model.h"
#include "engine/mcl/motion_model.h"
#include "engine/mcl/particle_set.h"

namespace locstudio {

struct MclConfig : OdomMotionConfig, LaserModelConfig {
  int particles = 1000;
  double update_min_d = 0.25;      // m
  double update_min_a = 0.2;       // rad
  int resample_interval = 1;       // filter updates between resampling checks
  double resample_ess_ratio = 0.5;  // resample when ESS < ratio * N

  static const FieldTable<MclConfig>& Fields();
  Status Validate() const;
};

class Mcl {
 public:
  // Validates `config`; the map must stay alive as long as the filter.
  static Expected<std::unique_ptr<Mcl>> Create(std::shared_ptr<const OccupancyGrid> map, const MclConfig& config,
                                               std::uint64_t seed);

  // Particles ~ N(pose, covariance).
  void SetPose(const Pose2& T_map_base, const Eigen::Matrix3d& covariance);
  // Particles uniform over the free space; error when the map has none.
  Status GlobalLocalization();
  // `motion`: odometry motion since the last filter update, in the base
  // frame at that update. Runs only on the first scan after SetPose /
  // GlobalLocalization or when the motion passes update_min_d/update_min_a;
  // the caller keeps accumulating otherwise (see FilterUpdate::updated).
  FilterUpdate Update(const Pose2& motion, const LaserScan& scan);

  const std::vector<PoseSample>& particles() const { return particles_; }
  const PoseStatistics& estimate() const { return estimate_; }

 private:
  Mcl(std::shared_ptr<const OccupancyGrid> map, const MclConfig& config, std::uint64_t seed);

  std::shared_ptr<const OccupancyGrid> map_;
  MclConfig config_;
  Rng rng_;
  OdomMotionModel motion_model_;
  std::unique_ptr<LaserModel> laser_model_;
  FreeSpaceSampler free_space_;
  std::vector<PoseSample> particles_, scratch_;
  PoseStatistics estimate_;
  bool awaiting_first_update_ = true;
  int updates_since_resample_ = 0;
};

}  // namespace locstudio
