#pragma once
// Ray casting on an occupancy grid: the range a perfect laser would read.
// Walks the cells the ray crosses (Amanatides & Woo 1987) and stops at the
// first cell with value >= occupied_min.

#include <Eigen/Core>

#include "maps/occupancy_grid.h"

namespace locstudio {

// Distance from `origin_map` along `angle_rad` (map frame) to the boundary of
// the first occupied cell, or max_range_m when there is none within range
// (leaving the grid counts as no hit).
double CastRay(const OccupancyGrid& grid, const Eigen::Vector2d& origin_map, double angle_rad, double max_range_m,
               int occupied_min = 65);

}  // namespace locstudio
