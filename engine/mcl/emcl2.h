#pragma once
// EMCL2 (R. Ueda's emcl2, "MCL with expansion resetting, version 2"), the
// MCL of the VACF paper (000_4d1e2c34de3180f5.txt, Section 3.1 2)), with
// emcl2's parameter names:
//  * motion: emcl2's OdomModel; forward and rotational noise with standard
//    deviations sqrt(|fw| ff^2 + |rot| fr^2) and sqrt(|fw| rf^2 + |rot| rr^2)
//    for ff = odom_fw_dev_per_fw, fr = odom_fw_dev_per_rot,
//    rf = odom_rot_dev_per_fw, rr = odom_rot_dev_per_rot;
//  * measurement: weights times the summed likelihood field of the valid
//    beams (Emcl2ScanModel), then low-variance resampling at every update
//    that keeps the drawn particles' weights (emcl2 copies them along, so
//    past likelihoods compound: what sharpens its flat summed likelihood);
//  * expansion resetting: after the weighting, the reset statistic alpha is
//      alpha_mode = non_penetration (emcl2): the fraction of the checked
//        particles (every 1/extraction_rate-th, shifting each update) whose
//        scan does not penetrate walls over range_threshold rad; a checked
//        particle that conflicts is dragged back when sensor_reset;
//      alpha_mode = likelihood (emcl v1): the mean per-beam likelihood,
//        sum_i w_i L_i / valid_beams, and only when the valid-beam fraction
//        exceeds open_space_threshold;
//    if alpha < alpha_threshold, every particle moves by a uniform offset
//    (length in [-expansion_radius_position, +], direction in [-pi, pi),
//    yaw in [-expansion_radius_orientation, +]) and is re-weighted.
// emcl2 checks size * extraction_rate particles' stride (1% of them for
// 1000 particles and rate 0.1); we check the documented fraction.
// update_min_d / update_min_a (default 0: every scan, as emcl2) gate the
// filter update like AMCL's.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/core/config.h"
#include "engine/mcl/emcl2_scan_model.h"
#include "engine/mcl/particle_filter.h"

namespace locstudio {

// What the expansion reset's statistic alpha measures.
enum class Emcl2AlphaMode {
  kNonPenetration,  // "non_penetration": emcl2's share of checked particles that do not penetrate walls
  kLikelihood,      // "likelihood": emcl's mean per-beam likelihood
};

struct Emcl2Config {
  int num_particles = 1000;
  double alpha_threshold = 0.5;
  Emcl2AlphaMode alpha_mode = Emcl2AlphaMode::kNonPenetration;
  double open_space_threshold = 0.05;         // likelihood mode only
  double expansion_radius_position = 0.1;     // m
  double expansion_radius_orientation = 0.2;  // rad
  double extraction_rate = 0.1;
  double range_threshold = 0.1;  // rad
  bool sensor_reset = true;
  double odom_fw_dev_per_fw = 0.19;        // m/m
  double odom_fw_dev_per_rot = 0.0001;     // m/rad
  double odom_rot_dev_per_fw = 0.13;       // rad/m
  double odom_rot_dev_per_rot = 0.2;       // rad/rad
  double laser_likelihood_max_dist = 0.2;  // m
  int scan_increment = 1;
  double laser_min_range = 0.0;  // m; <= 0: the scan's range_min
  double laser_max_range = 0.0;  // m; <= 0: the scan's range_max
  double update_min_d = 0.0;     // m
  double update_min_a = 0.0;     // rad

  static const FieldTable<Emcl2Config>& Fields();
  Status Validate() const;
};

class Emcl2 : public ParticleFilter {
 public:
  static Expected<std::unique_ptr<Emcl2>> Create(std::shared_ptr<const OccupancyGrid> map, const Emcl2Config& config,
                                                 std::uint64_t seed);

  // emcl2's motion update and ExpResetMcl2::sensorUpdate (see emcl2.cpp).
  // GlobalLocalization is emcl2's simpleReset over the free space.
  FilterUpdate Update(const Pose2& motion, const LaserScan& scan) override;

  double alpha() const { return alpha_; }

 private:
  Emcl2(std::shared_ptr<const OccupancyGrid> map, const Emcl2Config& config, std::uint64_t seed);
  void Move(const Pose2& motion);
  // Steps 1 and 2 of the sensor update: weighs the particles and sets
  // alpha_; returns whether alpha calls for an expansion reset.
  bool WeighAndTestForReset(std::size_t valid_beams);
  // emcl2's nonPenetrationRate: checks every 1/extraction_rate-th particle
  // for wall conflicts (sensor-resetting those that conflict).
  double NonPenetrationRate();
  void ExpansionReset();
  void Weigh();
  // Weigh() with the sensor-reset particles at their poses before the reset.
  void WeighBeforeSensorResets();

  Emcl2Config config_;
  Emcl2ScanModel scan_model_;
  std::vector<PoseSample> scratch_;
  double alpha_ = 1.0;
  std::size_t shift_ = 0;
  std::size_t sensor_resets_ = 0;  // in the last NonPenetrationRate()
  struct MovedParticle {
    std::size_t index;
    Pose2 pose;  // before the sensor reset moved it
  };
  std::vector<MovedParticle> moved_;  // by the last NonPenetrationRate()
};

}  // namespace locstudio
