#pragma once
// Rasterization of the map-editing tools into cell indices (Qt-free):
// a round brush, a thick line (the brush swept from a to b) and a filled
// rectangle. Indices are iy * width + ix, clipped to the grid, unique.

#include <vector>

#include <Eigen/Core>

#include "maps/occupancy_grid.h"

namespace locstudio {

std::vector<int> BrushCells(const OccupancyGrid& grid, const Eigen::Vector2i& center, int radius_cells);
std::vector<int> LineCells(const OccupancyGrid& grid, const Eigen::Vector2i& a, const Eigen::Vector2i& b,
                           int radius_cells);
std::vector<int> RectCells(const OccupancyGrid& grid, const Eigen::Vector2i& a, const Eigen::Vector2i& b);

// The cell under a map-frame point, clamped to the grid (maps outside points
// to the nearest border cell, so a stroke dragged off the map still ends).
Eigen::Vector2i ClampedCell(const OccupancyGrid& grid, const Eigen::Vector2d& p_map);

}  // namespace locstudio
