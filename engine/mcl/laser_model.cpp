#include "engine/mcl/laser_model.h"

#include "engine/mcl/beam_model.h"
#include "engine/mcl/likelihood_field_model.h"

namespace locstudio {

Status ValidateLaserModel(const LaserModelConfig& c) {
  if (c.laser_model_type == LaserModelType::kBeam) {
    if (c.laser_z_hit + c.laser_z_short + c.laser_z_max + c.laser_z_rand <= 0.0) {
      return InvalidArgument("laser_z_hit: z_hit + z_short + z_max + z_rand must be positive");
    }
  } else if (c.laser_z_hit + c.laser_z_rand <= 0.0) {
    return InvalidArgument("laser_z_hit: z_hit + z_rand must be positive");
  }
  if (c.laser_max_range > 0.0 && c.laser_min_range > 0.0 && c.laser_min_range >= c.laser_max_range) {
    return InvalidArgument("laser_min_range: must be below laser_max_range");
  }
  return Status::Ok();
}

Status ValidateFilterMap(const OccupancyGrid* map, const std::string& who) {
  if (map == nullptr || map->empty()) return InvalidArgument(who + ": needs a non-empty occupancy grid");
  const double cells = (static_cast<double>(map->width()) + 2.0) * (static_cast<double>(map->height()) + 2.0);
  if (cells > static_cast<double>(1u << 30)) {
    return InvalidArgument(who + ": the map has " + std::to_string(map->width()) + " x " +
                           std::to_string(map->height()) + " cells, more than 2^30; use a coarser resolution");
  }
  return Status::Ok();
}

double LaserModel::Weigh(std::vector<PoseSample>& particles) const {
  double total = 0.0;
  for (auto& p : particles) {
    p.weight *= Likelihood(p.pose);
    total += p.weight;
  }
  return total;
}

std::unique_ptr<LaserModel> MakeLaserModel(const OccupancyGrid& grid, const LaserModelConfig& config) {
  switch (config.laser_model_type) {
    case LaserModelType::kBeam: return std::make_unique<BeamModel>(grid, config);
    case LaserModelType::kLikelihoodField:
    case LaserModelType::kLikelihoodFieldProb: break;
  }
  return std::make_unique<LikelihoodFieldModel>(grid, config);
}

}  // namespace locstudio
