#pragma once
// Likelihood-field laser model (Thrun et al., Probabilistic Robotics,
// Table 6.3; nav2_amcl's LikelihoodFieldModel): a beam endpoint at distance
// d from the nearest obstacle scores
//   pz = z_hit * exp(-d^2 / (2 sigma_hit^2)) + z_rand / range_max,
// no-return readings are skipped, and a scan scores 1 + sum pz^3
// (`likelihood_field`, nav2's default) or prod pz (`likelihood_field_prob`,
// computed as a sum of log pz; Weigh rescales by the best particle so the
// weights stay finite, and beam skipping drops the beams fewer than
// beam_skip_threshold of the particles see near a mapped obstacle, as
// nav2's LikelihoodFieldModelProb does).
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

#include "engine/mcl/endpoint_cells.h"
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
  // Table indices of the current hits for base pose (x, y, yaw) into index_.
  void EndpointIndices(double x, double y, double yaw, std::int32_t* index) const;
  // 1 + sum pz^3, or sum log pz for the prob model.
  double ScanScore(double x, double y, double yaw) const;
  double WeighProb(std::vector<PoseSample>& particles) const;

  bool prob_ = false;

  LaserModelConfig config_;
  DistanceField field_;
  Pose2 origin_;  // T_map_grid
  double origin_cos_ = 1.0;
  double origin_sin_ = 0.0;
  double inv_resolution_ = 20.0;
  int width_ = 0;
  int height_ = 0;
  double table_range_max_ = -1.0;
  // Per cell, (width + 2) x (height + 2) with a border of the off-grid
  // value: pz^3, or log pz for the prob model.
  std::vector<float> pz3_;
  std::vector<std::uint8_t> near_;  // beam skipping: cell within beam_skip_distance of an obstacle
  ScanBeams beams_;
  static constexpr std::size_t kLanes = kEndpointLanes;
  std::vector<float> hit_x_, hit_y_;  // hit endpoints in the base frame, cell units, padded to kLanes
  std::size_t hit_count_ = 0;
  mutable std::vector<std::int32_t> index_;  // per-update scratch of ScanScore
  // Prob model scratch: log score per particle; with beam skipping every
  // particle's indices and the per-beam agreement counts.
  mutable std::vector<double> log_scores_;
  mutable std::vector<std::int32_t> all_index_;
  mutable std::vector<int> agree_;
};

}  // namespace locstudio
