#include "engine/mcl/mcl.h"

namespace locstudio {

const FieldTable<MclConfig>& MclConfig::Fields() {
  static const FieldTable<MclConfig> table = [] {
    FieldTable<MclConfig> t;
    t.Int("particles", &MclConfig::particles, "", 1, 1000000, "number of particles (fixed)")
        .Double("update_min_d", &MclConfig::update_min_d, "m", 0, 100,
                "translation that triggers a filter update (0 with update_min_a 0: every scan)")
        .Double("update_min_a", &MclConfig::update_min_a, "rad", 0, 2 * M_PI, "rotation that triggers a filter update")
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
    : ParticleFilter(map, {"mcl", static_cast<std::size_t>(config.particles), config.update_min_d, config.update_min_a},
                     seed),
      config_(config),
      motion_model_(config),
      laser_model_(MakeLaserModel(*map, config)) {}

Expected<std::unique_ptr<Mcl>> Mcl::Create(std::shared_ptr<const OccupancyGrid> map, const MclConfig& config,
                                           std::uint64_t seed) {
  LS_RETURN_IF_ERROR(CheckFilterInputs(config, map.get(), "mcl"));
  return std::unique_ptr<Mcl>(new Mcl(std::move(map), config, seed));
}

FilterUpdate Mcl::Update(const Pose2& motion, const LaserScan& scan) {
  FilterUpdate r;
  if (!BeginUpdate(motion, &r)) return r;
  // Prediction (Table 8.2, line 4), then correction (line 5).
  motion_model_.Apply(motion, particles_, rng_);
  r.beams = static_cast<int>(laser_model_->SetScan(scan));
  if (r.beams > 0) laser_model_->Weigh(particles_);
  NormalizeWeights(particles_);
  r.ess = EffectiveSampleSize(particles_);
  r.weighed = static_cast<int>(particles_.size());
  // Resampling (lines 8-11), when the weights have degenerated.
  if (ResampleDue(config_.resample_interval) &&
      r.ess < config_.resample_ess_ratio * static_cast<double>(particles_.size())) {
    LowVarianceResample(particles_, particles_.size(), rng_, &scratch_);
    particles_.swap(scratch_);
    r.resampled = true;
  }
  UpdateEstimate();
  return r;
}

}  // namespace locstudio
