#pragma once
// Likelihood-field laser model (Thrun et al., Probabilistic Robotics,
// Table 6.3; nav2_amcl's LikelihoodFieldModel): a beam endpoint at distance
// d from the nearest obstacle scores
//   pz = z_hit * exp(-d^2 / (2 sigma_hit^2)) + z_rand / range_max,
// no-return readings are skipped, and a scan scores 1 + sum pz^3.
//
// Speed: the distance field (maps/distance_field.h, clamped at
// laser_likelihood_max_dist) is turned once into a flat table of pz^3 per
// cell; beam endpoints are precomputed per scan in the base frame (already
// in cell units), so a particle costs one sin/cos and, per beam, two
// multiply-adds, two clamps and a table read: the table has a one-cell
// border holding the off-grid value, and endpoints are clamped into it, so
// the beam loop has no branch. No allocation per update.

#include <cstdint>
#include <vector>

#include "engine/mcl/laser_model.h"
#include "engine/mcl/scan_beams.h"
#include "maps/distance_field.h"

namespace locstudio {

class LikelihoodFieldModel : public LaserModel {
 public:
  LikelihoodFieldModel(const OccupancyGrid& grid, const LaserModelConfig& config);

  std::size_t SetScan(const LaserScan& scan) override;
  double Likelihood(const Pose2& T_map_base) const override;
  double Weigh(std::vector<PoseSample>& particles) const override;

  // pz of one endpoint at obstacle distance d_m for the current range_max.
  double BeamProbability(double d_m) const;
  const DistanceField& distance_field() const { return field_; }
  const ScanBeams& beams() const { return beams_; }

 private:
  void BuildTable(double range_max);
  double ScanScore(double x, double y, double yaw) const;

  LaserModelConfig config_;
  DistanceField field_;
  Pose2 origin_;  // T_map_grid
  double origin_cos_ = 1.0;
  double origin_sin_ = 0.0;
  double inv_resolution_ = 20.0;
  int width_ = 0;
  int height_ = 0;
  double table_range_max_ = -1.0;
  std::vector<float> pz3_;  // per cell, (width + 2) x (height + 2) with a border of the off-grid value
  ScanBeams beams_;
  static constexpr std::size_t kLanes = 8;
  std::vector<float> hit_x_, hit_y_;  // hit endpoints in the base frame, cell units, padded to kLanes
  std::size_t hit_count_ = 0;
  mutable std::vector<std::int32_t> index_;  // per-update scratch of ScanScore
};

}  // namespace locstudio
