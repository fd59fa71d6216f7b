#pragma once
// What the MCL family (Mcl, Amcl, Emcl2) shares around each one's own
// update step:
//  * creation: the config checked under the filter's section, and a map the
//    filters can use (CheckFilterInputs);
//  * SetPose: reset_count particles ~ N(pose, covariance) (nav2's
//    "initialpose");
//  * GlobalLocalization: reset_count particles uniform over the free space
//    (nav2's global localization, emcl2's simpleReset);
//  * the update gate (BeginUpdate): the first scan after a reset always
//    updates, a later one when the motion since the last update passes
//    update_min_d or update_min_a (nav2_amcl);
//  * the resampling interval (ResampleDue): every n-th update.
// A filter derives from ParticleFilter and implements Update() after
// BeginUpdate(); it owns its motion and measurement models and draws every
// random number from the one seeded rng_.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/config.h"
#include "engine/core/rng.h"
#include "engine/mcl/filter_update.h"
#include "engine/mcl/free_space_sampler.h"
#include "engine/mcl/laser_model.h"
#include "engine/mcl/particle_set.h"
#include "engine/sensors/sensor_types.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

// The checks of a filter's Create(): `config` valid under `section` (the
// message names section.field) and a usable map.
template <typename Config>
Status CheckFilterInputs(const Config& config, const OccupancyGrid* map, const std::string& section) {
  LS_RETURN_IF_ERROR(ValidateConfig(config, section));
  return ValidateFilterMap(map, section);
}

class ParticleFilter {
 public:
  virtual ~ParticleFilter() = default;

  // Particles ~ N(pose, covariance).
  void SetPose(const Pose2& T_map_base, const Eigen::Matrix3d& covariance);
  // Particles uniform over the free space; error when the map has none.
  Status GlobalLocalization();
  // `motion`: odometry motion since the last filter update, in the base
  // frame at that update. Runs only on the first scan after SetPose /
  // GlobalLocalization or when the motion passes the filter's
  // update_min_d / update_min_a; the caller keeps accumulating otherwise
  // (see FilterUpdate::updated).
  virtual FilterUpdate Update(const Pose2& motion, const LaserScan& scan) = 0;

  const std::vector<PoseSample>& particles() const { return particles_; }
  const PoseStatistics& estimate() const { return estimate_; }

  // A second observation's likelihood p(z | x) for the next measurement
  // update only (e.g. the camera's, "fusion AMCL" in engine/pipeline/
  // fusion_amcl.h): each particle's weight is multiplied by it after the
  // laser's (AMCL's recovery averages stay the laser's). Null clears it.
  // Filters that do not fuse ignore it (only Amcl applies it).
  using ObservationLikelihood = std::function<double(const Pose2&)>;
  void SetObservationLikelihood(ObservationLikelihood likelihood) { extra_likelihood_ = std::move(likelihood); }
  // A proposal for random-particle injection (fusion AMCL's camera places):
  // each injected particle is drawn from it, a uniform free-space pose when
  // it returns nullopt. Kept until replaced; null: uniform only. Filters
  // that do not inject ignore it (only Amcl uses it).
  using InjectionProposal = std::function<std::optional<Pose2>(Rng&)>;
  void SetInjectionProposal(InjectionProposal proposal) { injection_proposal_ = std::move(proposal); }

 protected:
  struct Settings {
    std::string name;             // the filter's section, for messages
    std::size_t reset_count = 0;  // particles after SetPose / GlobalLocalization
    double update_min_d = 0.0;    // m
    double update_min_a = 0.0;    // rad
    int free_max = 25;            // FreeSpaceSampler's free threshold
  };
  ParticleFilter(std::shared_ptr<const OccupancyGrid> map, const Settings& settings, std::uint64_t seed);

  // The update gate. Sets r->particles; returns whether the update runs
  // (and then sets r->updated).
  bool BeginUpdate(const Pose2& motion, FilterUpdate* r);
  // Counts an update; true on every interval-th one since the last reset.
  bool ResampleDue(int interval);
  // The filter's own state after SetPose / GlobalLocalization.
  virtual void OnReset() {}
  // estimate_ from particles_ (default: the weighted mean).
  virtual void UpdateEstimate() { estimate_ = ComputeStatistics(particles_); }

  const OccupancyGrid& map() const { return *map_; }

  Rng rng_;
  ObservationLikelihood extra_likelihood_;  // for the next update only
  InjectionProposal injection_proposal_;    // until replaced
  FreeSpaceSampler free_space_;
  std::vector<PoseSample> particles_;
  PoseStatistics estimate_;

 private:
  void AfterReset();

  std::shared_ptr<const OccupancyGrid> map_;
  Settings settings_;
  bool awaiting_first_update_ = true;
  int updates_since_resample_ = 0;
};

}  // namespace locstudio
