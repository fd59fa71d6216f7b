#include "engine/mcl/mcl.h"

namespace locstudio {

const FieldTable<MclConfig>& MclConfig::Fields() {
  static const FieldTable<MclConfig> table = [] {
    FieldTable<MclConfig> t;
    t.Int("particles", &MclConfig::particles, "", 1, 1000000, "number of particles (fixed)")
        .Double("update_min_d", &MclConfig::update_min_d, "m", 0, 100,
                "translation that triggers a filter update (0 with update_min_a 0: every scan)")
        .Double("update_min_a", &MclConfig::update_min_a, "rad", 0, 2 * M_PI,
                "rotation that triggers a filter update")
        .Int("resample_interval", &MclConfig::resample_interval, "", 1, 1000,
             "filter updates between resampling checks")
        .Double("resample_ess_ratio", &MclConfig::resample_ess_ratio, "", 0, 1,
                "resample when the effective sample size is below this fraction of the particles");
    AddOdomMotionFields(t);
    AddLaserModelFields(t);
    return t;
  }();
  return table;
}

Status MclConfig::Validate() const { return ValidateLaserModel(*this); }

Mcl::Mcl(std::shared_ptr<const OccupancyGrid> map, const MclConfig& config, std::uint64_t seed)
    : map_(std::move(map)),
      config_(config),
      rng_(seed),
      motion_model_(config),
      laser_model_(MakeLaserModel(*map_, config)),
      free_space_(*map_) {}

Expected<std::unique_ptr<Mcl>> Mcl::Create(std::shared_ptr<const OccupancyGrid> map, const MclConfig& config,
                                           std::uint64_t seed) {
  LS_RETURN_IF_ERROR(ValidateConfig(config, "mcl"));
  LS_RETURN_IF_ERROR(ValidateFilterMap(map.get(), "mcl"));
  return std::unique_ptr<Mcl>(new Mcl(std::move(map), config, seed));
}

void Mcl::SetPose(const Pose2& T_map_base, const Eigen::Matrix3d& covariance) {
  SampleGaussianCloud(T_map_base, covariance, static_cast<std::size_t>(config_.particles), rng_, &particles_);
  estimate_ = ComputeStatistics(particles_);
  awaiting_first_update_ = true;
  updates_since_resample_ = 0;
}

Status Mcl::GlobalLocalization() {
  if (free_space_.empty()) return InvalidArgument("mcl: the map has no free cells for global localization");
  particles_.clear();
  const double w = 1.0 / config_.particles;
  for (int i = 0; i < config_.particles; ++i) particles_.push_back({free_space_.Sample(rng_), w});
  estimate_ = ComputeStatistics(particles_);
  awaiting_first_update_ = true;
  updates_since_resample_ = 0;
  return Status::Ok();
}

FilterUpdate Mcl::Update(const Pose2& motion, const LaserScan& scan) {
  FilterUpdate r;
  r.particles = static_cast<int>(particles_.size());
  if (particles_.empty()) return r;
  if (!awaiting_first_update_ && !MotionExceeds(motion, config_.update_min_d, config_.update_min_a)) return r;
  awaiting_first_update_ = false;
  r.updated = true;
  // Prediction (Table 8.2, line 4), then correction (line 5).
  motion_model_.Apply(motion, particles_, rng_);
  r.beams = static_cast<int>(laser_model_->SetScan(scan));
  if (r.beams > 0) laser_model_->Weigh(particles_);
  NormalizeWeights(particles_);
  r.ess = EffectiveSampleSize(particles_);
  if (++updates_since_resample_ >= config_.resample_interval) {
    updates_since_resample_ = 0;
    if (r.ess < config_.resample_ess_ratio * static_cast<double>(particles_.size())) {
      LowVarianceResample(particles_, particles_.size(), rng_, &scratch_);
      particles_.swap(scratch_);
      r.resampled = true;
    }
  }
  estimate_ = ComputeStatistics(particles_);
  return r;
}

}  // namespace locstudio
