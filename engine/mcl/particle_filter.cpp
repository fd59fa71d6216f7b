#include "engine/mcl/particle_filter.h"

namespace locstudio {

ParticleFilter::ParticleFilter(std::shared_ptr<const OccupancyGrid> map, const Settings& settings, std::uint64_t seed)
    : rng_(seed), free_space_(*map, settings.free_max), map_(std::move(map)), settings_(settings) {}

void ParticleFilter::SetPose(const Pose2& T_map_base, const Eigen::Matrix3d& covariance) {
  SampleGaussianCloud(T_map_base, covariance, settings_.reset_count, rng_, &particles_);
  AfterReset();
}

Status ParticleFilter::GlobalLocalization() {
  if (free_space_.empty()) {
    return InvalidArgument(settings_.name + ": the map has no free cells for global localization");
  }
  particles_.clear();
  const double w = 1.0 / static_cast<double>(settings_.reset_count);
  for (std::size_t i = 0; i < settings_.reset_count; ++i) particles_.push_back({free_space_.Sample(rng_), w});
  AfterReset();
  return Status::Ok();
}

void ParticleFilter::AfterReset() {
  awaiting_first_update_ = true;
  updates_since_resample_ = 0;
  OnReset();
  UpdateEstimate();
}

bool ParticleFilter::BeginUpdate(const Pose2& motion, FilterUpdate* r) {
  r->particles = static_cast<int>(particles_.size());
  if (particles_.empty()) return false;
  if (!awaiting_first_update_ && !MotionExceeds(motion, settings_.update_min_d, settings_.update_min_a)) return false;
  awaiting_first_update_ = false;
  r->updated = true;
  return true;
}

bool ParticleFilter::ResampleDue(int interval) {
  if (++updates_since_resample_ < interval) return false;
  updates_since_resample_ = 0;
  return true;
}

}  // namespace locstudio
