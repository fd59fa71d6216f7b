#pragma once
// Beam laser model (Thrun et al., Probabilistic Robotics, Table 6.1;
// nav2_amcl's BeamModel): each selected beam is ray cast on the grid from
// the laser's pose and the reading z compared with the expected range z*:
//   pz = z_hit * exp(-(z - z*)^2 / (2 sigma_hit^2))
//      + z_short * lambda_short * exp(-lambda_short * z)   if z < z*
//      + z_max                                             if z == range_max
//      + z_rand / range_max                                if z < range_max
// and a scan scores 1 + sum pz^3 (as nav2). No-return readings count as
// range_max readings. One CastRay per beam and particle: slower than the
// likelihood field, kept for comparison.

#include "engine/mcl/laser_model.h"
#include "engine/mcl/scan_beams.h"

namespace locstudio {

class BeamModel : public LaserModel {
 public:
  BeamModel(const OccupancyGrid& grid, const LaserModelConfig& config);

  std::size_t SetScan(const LaserScan& scan) override;
  double Likelihood(const Pose2& T_map_base) const override;

  // pz of one reading `z_m` where the map predicts `expected_m`.
  double BeamProbability(double z_m, double expected_m) const;

 private:
  const OccupancyGrid& grid_;
  LaserModelConfig config_;
  ScanBeams beams_;
};

}  // namespace locstudio
