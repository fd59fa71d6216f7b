#pragma once
// The 4000 x 4000-cell map the rendering benchmarks draw (bench_render,
// bench_map_view): rooms of 20 m with walls three cells thick and doorways,
// unknown outside a 100-cell border. Built once per process.

#include "maps/occupancy_grid.h"

namespace locstudio::bench {

inline const OccupancyGrid& LargeGrid() {
  static const OccupancyGrid grid = [] {
    OccupancyGrid g(4000, 4000, 0.05, Pose2(0, 0, 0), OccupancyGrid::kUnknown);
    for (int iy = 100; iy < 3900; ++iy) {
      for (int ix = 100; ix < 3900; ++ix) {
        const bool wall = (ix % 400 < 3 || iy % 400 < 3) && (ix + iy) % 1000 > 120;
        g.Set(ix, iy, wall ? OccupancyGrid::kOccupied : OccupancyGrid::kFree);
      }
    }
    return g;
  }();
  return grid;
}

}  // namespace locstudio::bench
