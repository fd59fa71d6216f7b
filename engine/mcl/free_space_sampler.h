#pragma once
// Uniform poses over the free space of an occupancy grid: global
// localization and AMCL's random-particle injection (nav2_amcl's
// uniformPoseGenerator; Thrun et al., Table 8.3). A cell counts as free when
// its value is in [0, free_max] (map_server's free_thresh 0.25 -> 25).

#include <cstdint>
#include <vector>

#include "engine/core/rng.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

class FreeSpaceSampler {
 public:
  explicit FreeSpaceSampler(const OccupancyGrid& grid, int free_max = 25);

  bool empty() const { return cells_.empty(); }
  std::size_t cell_count() const { return cells_.size(); }
  // A uniform free cell, a uniform point inside it, a uniform yaw.
  // Requires !empty().
  Pose2 Sample(Rng& rng) const;

 private:
  Pose2 origin_;
  double resolution_ = 0.05;
  std::vector<std::uint32_t> cells_;  // iy * width + ix
  int width_ = 0;
};

}  // namespace locstudio
