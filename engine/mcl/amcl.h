#pragma once
// Adaptive Monte Carlo localization as nav2_amcl runs it:
//  * KLD-sampling (Fox 2003): the particle count follows the number of
//    occupied 0.5 m x 0.5 m x 10 deg histogram bins, within
//    [min_particles, max_particles], with error bound pf_err / quantile pf_z;
//  * random-particle injection (Thrun et al., Probabilistic Robotics,
//    Table 8.3, "Augmented MCL"): short- and long-term averages w_fast,
//    w_slow of the measurement likelihood; at resampling each particle is
//    replaced by a uniform free-space pose with probability
//    max(0, 1 - w_fast / w_slow). nav2 restarts both averages after every
//    injection, so a kidnapped filter gets one round of random particles
//    and then none while its likelihood stays equally bad; we follow
//    Table 8.3 (the averages run on) unless recovery_reset_averages. This is
//    the "original AMCL" that the
//    sensor-fusion paper (001_2878088ce497f8bf.txt, Section 7.3) compares
//    against for kidnapping;
//  * updates only after update_min_d / update_min_a of motion (the first
//    scan after a reset always updates), resampling every resample_interval
//    updates (and, optionally, only when ESS < resample_ess_ratio * N);
//  * the estimate is the weighted mean of the heaviest cluster of
//    connected histogram bins, as nav2 reports it.
//
// w_avg is the mean likelihood under the normalized prior weights
// (sum_i w_i p(z | x_i)); nav2 divides the unnormalized sum by the particle
// count instead, which makes w_fast / w_slow jump whenever KLD changes N.

#include <cstdint>
#include <memory>
#include <vector>

#include "engine/core/config.h"
#include "engine/mcl/kld_histogram.h"
#include "engine/mcl/laser_model.h"
#include "engine/mcl/motion_model.h"
#include "engine/mcl/particle_filter.h"

namespace locstudio {

struct AmclConfig : OdomMotionConfig, LaserModelConfig {
  int min_particles = 500;
  int max_particles = 2000;
  double pf_err = 0.05;
  double pf_z = 0.99;
  double recovery_alpha_slow = 0.0;  // 0 disables injection (nav2 default)
  double recovery_alpha_fast = 0.0;
  bool recovery_reset_averages = false;  // true: nav2's restart of w_slow, w_fast after an injection
  double update_min_d = 0.25;            // m
  double update_min_a = 0.2;             // rad
  int resample_interval = 1;
  double resample_ess_ratio = 1.0;  // 1: resample at every interval, as nav2

  static const FieldTable<AmclConfig>& Fields();
  Status Validate() const;
};

class Amcl : public ParticleFilter {
 public:
  // Resets (SetPose: nav2's "initialpose", GlobalLocalization) start with
  // max_particles.
  static Expected<std::unique_ptr<Amcl>> Create(std::shared_ptr<const OccupancyGrid> map, const AmclConfig& config,
                                                std::uint64_t seed);

  // Augmented MCL (Table 8.3) with KLD-sampling at resampling.
  FilterUpdate Update(const Pose2& motion, const LaserScan& scan) override;

  double w_slow() const { return w_slow_; }
  double w_fast() const { return w_fast_; }

 private:
  Amcl(std::shared_ptr<const OccupancyGrid> map, const AmclConfig& config, std::uint64_t seed);
  void OnReset() override;
  // The heaviest cluster's mean, as nav2 reports it.
  void UpdateEstimate() override;
  // KLD-sampling with random injection; returns whether any particle was
  // injected.
  bool Resample();

  AmclConfig config_;
  OdomMotionModel motion_model_;
  std::unique_ptr<LaserModel> laser_model_;
  KldHistogram histogram_;
  std::vector<PoseSample> pool_, scratch_;
  std::vector<int> scratch_bins_;
  double w_slow_ = 0.0;
  double w_fast_ = 0.0;
};

}  // namespace locstudio
