#include "widgets/studio/map_tools.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace locstudio {

namespace {

void AddDisk(const OccupancyGrid& grid, int cx, int cy, int r, std::vector<int>* out) {
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      if (dx * dx + dy * dy > std::max(r * r, r * r + r - 1)) continue;  // rounder than r*r; radius 1 is a plus
      const int x = cx + dx, y = cy + dy;
      if (grid.InBounds(x, y)) out->push_back(y * grid.width() + x);
    }
  }
}

void Unique(std::vector<int>* v) {
  std::sort(v->begin(), v->end());
  v->erase(std::unique(v->begin(), v->end()), v->end());
}

}  // namespace

std::vector<int> BrushCells(const OccupancyGrid& grid, const Eigen::Vector2i& center, int radius_cells) {
  std::vector<int> out;
  AddDisk(grid, center.x(), center.y(), std::max(0, radius_cells), &out);
  Unique(&out);
  return out;
}

std::vector<int> LineCells(const OccupancyGrid& grid, const Eigen::Vector2i& a, const Eigen::Vector2i& b,
                           int radius_cells) {
  // Bresenham from a to b, a disk at every step.
  std::vector<int> out;
  int x = a.x(), y = a.y();
  const int dx = std::abs(b.x() - x), dy = -std::abs(b.y() - y);
  const int sx = x < b.x() ? 1 : -1, sy = y < b.y() ? 1 : -1;
  int err = dx + dy;
  const int r = std::max(0, radius_cells);
  while (true) {
    AddDisk(grid, x, y, r, &out);
    if (x == b.x() && y == b.y()) break;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y += sy;
    }
  }
  Unique(&out);
  return out;
}

std::vector<int> RectCells(const OccupancyGrid& grid, const Eigen::Vector2i& a, const Eigen::Vector2i& b) {
  std::vector<int> out;
  const int x0 = std::max(0, std::min(a.x(), b.x())), x1 = std::min(grid.width() - 1, std::max(a.x(), b.x()));
  const int y0 = std::max(0, std::min(a.y(), b.y())), y1 = std::min(grid.height() - 1, std::max(a.y(), b.y()));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) out.push_back(y * grid.width() + x);
  }
  return out;
}

Eigen::Vector2i ClampedCell(const OccupancyGrid& grid, const Eigen::Vector2d& p_map) {
  const Pose2& o = grid.origin();
  const Eigen::Vector2d p_grid = o.Inverse() * p_map;
  const int ix = static_cast<int>(std::floor(p_grid.x() / grid.resolution()));
  const int iy = static_cast<int>(std::floor(p_grid.y() / grid.resolution()));
  return {std::clamp(ix, 0, std::max(0, grid.width() - 1)), std::clamp(iy, 0, std::max(0, grid.height() - 1))};
}

}  // namespace locstudio
