#pragma once
// Laser sensor models of nav2_amcl (and Thrun et al., Probabilistic
// Robotics, ch. 6): the likelihood field (Table 6.3) and the beam model
// (Table 6.1), with nav2's parameter names and nav2's way of combining the
// beams of a scan: p(z | x) = 1 + sum over beams of pz^3 (an ad-hoc product
// substitute that keeps weights finite and the filter from collapsing on
// one particle; see nav2_amcl's laser models).

#include <memory>
#include <string>
#include <vector>

#include "engine/core/config.h"
#include "engine/mcl/particle_set.h"
#include "engine/sensors/sensor_types.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

// Mixin of the laser parameters for the filter configs (nav2 names; a nav2
// params file spells z_hit, z_rand, z_short, z_max, sigma_hit, lambda_short
// without the "laser_" prefix, see LoadNav2AmclParams).
// nav2's laser_model_type.
enum class LaserModelType {
  kLikelihoodField,      // "likelihood_field": 1 + sum of pz^3 (Table 6.3)
  kLikelihoodFieldProb,  // "likelihood_field_prob": product of pz, with beam skipping
  kBeam,                 // "beam": the beam model (Table 6.1)
};

// Default model: likelihood_field_prob, where nav2 defaults to
// likelihood_field. nav2's likelihood_field scores a scan 1 + sum pz^3
// (ROS 1 amcl's "ad-hoc weighting scheme"): with z_hit 0.5, pz^3 <= 0.125,
// so over 60 beams a pose that fits every beam scores at most 8.5 and one
// that fits none 1; a resampling step barely concentrates the cloud and the estimate follows the odometry's
// prediction rather than the scan. The product of the beams' pz
// (likelihood_field_prob, Probabilistic Robotics Table 6.3 as written) is
// sharper by orders of magnitude per beam and keeps the estimate on the
// scan's best fit; on the corrected CARMEN logs it is what holds the track
// together with the smaller odometry noise (engine/mcl/motion_model.h).
// nav2 offers it as laser_model_type "likelihood_field_prob";
// projects/nav2/amcl_defaults.yaml returns to nav2's default.
struct LaserModelConfig {
  LaserModelType laser_model_type = LaserModelType::kLikelihoodFieldProb;
  double laser_z_hit = 0.5;
  double laser_z_short = 0.05;  // beam model only
  double laser_z_max = 0.05;    // beam model only
  double laser_z_rand = 0.5;
  double laser_sigma_hit = 0.2;            // m
  double laser_lambda_short = 0.1;         // 1/m, beam model only
  double laser_likelihood_max_dist = 2.0;  // m, distance field clamp (likelihood field)
  double laser_max_range = 100.0;          // m; <= 0: the scan's range_max
  double laser_min_range = -1.0;           // m; <= 0: the scan's range_min
  int max_beams = 60;                      // beams used per scan, evenly spread
  // Beam skipping (likelihood_field_prob only; nav2 names and defaults).
  bool do_beamskip = false;
  double beam_skip_distance = 0.5;         // m: an endpoint this close to an obstacle agrees with the map
  double beam_skip_threshold = 0.3;        // a beam is used when this share of particles agree
  double beam_skip_error_threshold = 0.9;  // skipping more than this share of beams: use them all
};

// Adds the LaserModelConfig fields to the table of a config C derived from it.
template <typename C>
FieldTable<C>& AddLaserModelFields(FieldTable<C>& t) {
  return t
      .Enum("laser_model_type", &C::laser_model_type,
            {{"likelihood_field", LaserModelType::kLikelihoodField},
             {"likelihood_field_prob", LaserModelType::kLikelihoodFieldProb},
             {"beam", LaserModelType::kBeam}},
            "laser sensor model (likelihood_field_prob: product of the beams' pz, sharper)")
      .Double("laser_z_hit", &C::laser_z_hit, "", 0, 1, "mixture weight of the hit (Gaussian) component")
      .Double("laser_z_short", &C::laser_z_short, "", 0, 1, "mixture weight of short readings (beam model)")
      .Double("laser_z_max", &C::laser_z_max, "", 0, 1, "mixture weight of max-range readings (beam model)")
      .Double("laser_z_rand", &C::laser_z_rand, "", 0, 1, "mixture weight of uniform random readings")
      .Double("laser_sigma_hit", &C::laser_sigma_hit, "m", 0.001, 10, "standard deviation of the hit component")
      .Double("laser_lambda_short", &C::laser_lambda_short, "1/m", 0, 100,
              "exponential rate of short readings (beam model)")
      .Double("laser_likelihood_max_dist", &C::laser_likelihood_max_dist, "m", 0.01, 50,
              "largest obstacle distance the likelihood field resolves")
      .Double("laser_max_range", &C::laser_max_range, "m", -1, 1000,
              "readings at or beyond are no-returns; <= 0 uses the scan's range_max")
      .Double("laser_min_range", &C::laser_min_range, "m", -1, 1000,
              "readings at or below are no-returns; <= 0 uses the scan's range_min")
      .Int("max_beams", &C::max_beams, "", 2, 100000, "beams used per scan, spread evenly over the scan")
      .Bool("do_beamskip", &C::do_beamskip,
            "skip beams that most particles see far from any mapped obstacle (likelihood_field_prob)")
      .Double("beam_skip_distance", &C::beam_skip_distance, "m", 0, 10,
              "an endpoint closer than this to an obstacle agrees with the map (beam skipping)")
      .Double("beam_skip_threshold", &C::beam_skip_threshold, "", 0, 1,
              "share of particles that must agree for a beam to be used (beam skipping)")
      .Double("beam_skip_error_threshold", &C::beam_skip_error_threshold, "", 0, 1,
              "when more than this share of beams would be skipped, use all of them (beam skipping)");
}

// Cross-field checks of the laser parameters ("field: why").
Status ValidateLaserModel(const LaserModelConfig& config);

// A map the filters can use: present, not empty, and small enough that cell
// indices fit 32 bits (at most 2^30 cells). `who` names the filter.
Status ValidateFilterMap(const OccupancyGrid* map, const std::string& who);

class LaserModel {
 public:
  virtual ~LaserModel() = default;
  // Prepares the beams of `scan`; returns how many selected beams are hits.
  virtual std::size_t SetScan(const LaserScan& scan) = 0;
  // p(z | x) of the current scan at base pose T_map_base.
  virtual double Likelihood(const Pose2& T_map_base) const = 0;
  // Multiplies every weight by p(z | x); returns the new weight sum.
  virtual double Weigh(std::vector<PoseSample>& particles) const;
};

// The model named by config.laser_model_type on `grid` (precomputes the
// distance field / likelihood table once). The grid must outlive the model.
std::unique_ptr<LaserModel> MakeLaserModel(const OccupancyGrid& grid, const LaserModelConfig& config);

}  // namespace locstudio
