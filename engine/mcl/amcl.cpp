#include "engine/mcl/amcl.h"

#include <algorithm>
#include <optional>

namespace locstudio {

const FieldTable<AmclConfig>& AmclConfig::Fields() {
  static const FieldTable<AmclConfig> table = [] {
    FieldTable<AmclConfig> t;
    t.Int("min_particles", &AmclConfig::min_particles, "", 1, 1000000, "lower bound of the KLD particle count")
        .Int("max_particles", &AmclConfig::max_particles, "", 1, 1000000,
             "upper bound of the KLD particle count (and the count after a reset)")
        .Double("pf_err", &AmclConfig::pf_err, "", 1e-6, 1, "KLD-sampling error bound")
        .Double("pf_z", &AmclConfig::pf_z, "", 0, 10, "KLD-sampling normal quantile (nav2 uses the value directly)")
        .Double("recovery_alpha_slow", &AmclConfig::recovery_alpha_slow, "", 0, 1,
                "decay of the long-term likelihood average (0 disables random injection)")
        .Double("recovery_alpha_fast", &AmclConfig::recovery_alpha_fast, "", 0, 1,
                "decay of the short-term likelihood average (0 disables random injection)")
        .Bool("recovery_reset_averages", &AmclConfig::recovery_reset_averages,
              "restart w_slow and w_fast after each random injection (nav2); false: Probabilistic Robotics 8.3")
        .Double("update_min_d", &AmclConfig::update_min_d, "m", 0, 100,
                "translation that triggers a filter update (0 with update_min_a 0: every scan)")
        .Double("update_min_a", &AmclConfig::update_min_a, "rad", 0, 2 * M_PI, "rotation that triggers a filter update")
        .Int("resample_interval", &AmclConfig::resample_interval, "", 1, 1000, "filter updates between resamplings")
        .Double("resample_ess_ratio", &AmclConfig::resample_ess_ratio, "", 0, 1,
                "also require ESS < ratio * N to resample (1: always, as nav2)");
    AddOdomMotionFields(t);
    AddLaserModelFields(t);
    return t;
  }();
  return table;
}

Status AmclConfig::Validate() const {
  if (min_particles > max_particles) return InvalidArgument("min_particles: must not exceed max_particles");
  if ((recovery_alpha_slow > 0.0) != (recovery_alpha_fast > 0.0)) {
    return InvalidArgument("recovery_alpha_slow: set both recovery alphas, or neither");
  }
  if (recovery_alpha_slow > 0.0 && recovery_alpha_slow >= recovery_alpha_fast) {
    return InvalidArgument("recovery_alpha_slow: must be below recovery_alpha_fast (Probabilistic Robotics 8.3)");
  }
  return ValidateLaserModel(*this);
}

Amcl::Amcl(std::shared_ptr<const OccupancyGrid> map, const AmclConfig& config, std::uint64_t seed)
    : ParticleFilter(map,
                     {"amcl", static_cast<std::size_t>(config.max_particles), config.update_min_d, config.update_min_a},
                     seed),
      config_(config),
      motion_model_(config),
      laser_model_(MakeLaserModel(*map, config)) {}

Expected<std::unique_ptr<Amcl>> Amcl::Create(std::shared_ptr<const OccupancyGrid> map, const AmclConfig& config,
                                             std::uint64_t seed) {
  LS_RETURN_IF_ERROR(CheckFilterInputs(config, map.get(), "amcl"));
  return std::unique_ptr<Amcl>(new Amcl(std::move(map), config, seed));
}

void Amcl::OnReset() { w_slow_ = w_fast_ = 0.0; }

FilterUpdate Amcl::Update(const Pose2& motion, const LaserScan& scan) {
  FilterUpdate r;
  if (!BeginUpdate(motion, &r)) return r;
  // Probabilistic Robotics Table 8.3: sample the motion (line 4), weigh
  // (line 5), average the likelihood into w_slow and w_fast (lines 8-10).
  motion_model_.Apply(motion, particles_, rng_);
  r.beams = static_cast<int>(laser_model_->SetScan(scan));
  if (r.beams > 0) {
    NormalizeWeights(particles_);  // so the weighted sum below is the mean likelihood
    const double w_avg = laser_model_->Weigh(particles_);
    // A second observation (fusion AMCL) reweighs the particles; the
    // averages that drive random injection stay the laser's, so that a
    // wrong retrieval does not scatter a filter that tracks.
    if (extra_likelihood_) {
      for (PoseSample& p : particles_) p.weight *= extra_likelihood_(p.pose);
    }
    if (w_avg > 0.0) {
      w_slow_ = w_slow_ == 0.0 ? w_avg : w_slow_ + config_.recovery_alpha_slow * (w_avg - w_slow_);
      w_fast_ = w_fast_ == 0.0 ? w_avg : w_fast_ + config_.recovery_alpha_fast * (w_avg - w_fast_);
    }
  }
  extra_likelihood_ = nullptr;
  NormalizeWeights(particles_);
  r.ess = EffectiveSampleSize(particles_);
  r.weighed = static_cast<int>(particles_.size());
  // Lines 11-17 at every resample_interval-th update (nav2), optionally only
  // when the weights have degenerated.
  if (ResampleDue(config_.resample_interval) &&
      (r.ess < config_.resample_ess_ratio * static_cast<double>(particles_.size()) ||
       config_.resample_ess_ratio >= 1.0)) {
    r.reset = Resample();
    r.resampled = true;
  }
  UpdateEstimate();
  r.particles = static_cast<int>(particles_.size());
  return r;
}

bool Amcl::Resample() {
  const bool recovery = config_.recovery_alpha_slow > 0.0 && w_slow_ > 0.0;
  const double w_diff = recovery ? std::max(0.0, 1.0 - w_fast_ / w_slow_) : 0.0;
  // Candidates: a low-variance draw of max_particles, visited in random
  // order so that stopping early (KLD) keeps an unbiased subset; the order
  // is drawn as it is visited (a Fisher-Yates shuffle stopped where KLD
  // stops), and the KLD bound only changes when the bin count does.
  const auto max_n = static_cast<std::size_t>(config_.max_particles);
  LowVarianceResample(particles_, max_n, rng_, &pool_);
  histogram_.Reset(max_n);
  scratch_.clear();
  bool injected = false;
  int bins = -1, limit = 0;
  for (std::size_t i = 0; i < pool_.size(); ++i) {
    const auto j = static_cast<std::size_t>(
        rng_.UniformInt(static_cast<std::int64_t>(i), static_cast<std::int64_t>(pool_.size()) - 1));
    std::swap(pool_[i], pool_[j]);
    Pose2 pose = pool_[i].pose;
    if (w_diff > 0.0 && !free_space_.empty() && rng_.Uniform() < w_diff) {  // Table 8.3, lines 13-14
      std::optional<Pose2> proposed;
      if (injection_proposal_) proposed = injection_proposal_(rng_);
      pose = proposed ? *proposed : free_space_.Sample(rng_);
      injected = true;
    }
    scratch_.push_back({pose, 1.0});
    histogram_.Insert(pose);
    if (histogram_.bins() != bins) {
      bins = histogram_.bins();
      limit = KldSampleLimit(bins, config_.pf_err, config_.pf_z, config_.min_particles, config_.max_particles);
    }
    if (scratch_.size() >= static_cast<std::size_t>(limit)) break;
  }
  NormalizeWeights(scratch_);
  particles_.swap(scratch_);
  if (w_diff > 0.0 && config_.recovery_reset_averages) w_slow_ = w_fast_ = 0.0;  // as nav2
  return injected;
}

void Amcl::UpdateEstimate() { estimate_ = HeaviestCluster(particles_, histogram_, &scratch_bins_, &scratch_).stats; }

}  // namespace locstudio
