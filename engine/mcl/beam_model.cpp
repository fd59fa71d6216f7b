#include "engine/mcl/beam_model.h"

#include <cmath>

#include "maps/raycast.h"

namespace locstudio {

BeamModel::BeamModel(const OccupancyGrid& grid, const LaserModelConfig& config) : grid_(grid), config_(config) {}

std::size_t BeamModel::SetScan(const LaserScan& scan) {
  beams_.Prepare(scan, config_.laser_min_range, config_.laser_max_range, config_.max_beams);
  return beams_.hit_count();
}

double BeamModel::BeamProbability(double z, double expected) const {
  const double range_max = beams_.range_max();
  const double s = config_.laser_sigma_hit;
  const double d = z - expected;
  double pz = config_.laser_z_hit * std::exp(-(d * d) / (2.0 * s * s));
  if (d < 0.0) {
    pz += config_.laser_z_short * config_.laser_lambda_short * std::exp(-config_.laser_lambda_short * z);
  }
  if (z >= range_max) pz += config_.laser_z_max;
  if (z < range_max && range_max > 0.0) pz += config_.laser_z_rand / range_max;
  return pz;
}

double BeamModel::Likelihood(const Pose2& T_map_base) const {
  const Eigen::Vector2d origin = T_map_base * Eigen::Vector2d(beams_.origin_x(), beams_.origin_y());
  double sum = 1.0;
  for (std::size_t b = 0; b < beams_.size(); ++b) {
    const double expected = CastRay(grid_, origin, T_map_base.yaw() + beams_.bearing()[b], beams_.range_max());
    const double pz = BeamProbability(beams_.range()[b], expected);
    sum += pz * pz * pz;
  }
  return sum;
}

}  // namespace locstudio
