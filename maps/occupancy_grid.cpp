#include "maps/occupancy_grid.h"

#include <cmath>

#include "engine/core/check.h"

namespace locstudio {

OccupancyGrid::OccupancyGrid(int width, int height, double resolution_m, const Pose2& origin, std::int8_t fill)
    : width_(width), height_(height), resolution_m_(resolution_m), origin_(origin) {
  LS_CHECK(width >= 0 && height >= 0) << width << "x" << height;
  LS_CHECK(resolution_m > 0.0) << resolution_m;
  cells_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill);
}

std::optional<Eigen::Vector2i> OccupancyGrid::WorldToCell(const Eigen::Vector2d& p_map) const {
  const Eigen::Vector2d p_grid = origin_.Inverse() * p_map;
  const double fx = std::floor(p_grid.x() / resolution_m_);
  const double fy = std::floor(p_grid.y() / resolution_m_);
  if (!(fx >= 0 && fy >= 0 && fx < width_ && fy < height_)) return std::nullopt;
  return Eigen::Vector2i(static_cast<int>(fx), static_cast<int>(fy));
}

Eigen::Vector2d OccupancyGrid::CellCenter(int ix, int iy) const {
  return origin_ * Eigen::Vector2d((ix + 0.5) * resolution_m_, (iy + 0.5) * resolution_m_);
}

OccupancyGrid::CellCounts OccupancyGrid::Count(int free_max, int occupied_min) const {
  CellCounts c;
  for (std::int8_t v : cells_) {
    if (v < 0) {
      ++c.unknown;
    } else if (v <= free_max) {
      ++c.free;
    } else if (v >= occupied_min) {
      ++c.occupied;
    } else {
      ++c.intermediate;
    }
  }
  return c;
}

bool OccupancyGrid::operator==(const OccupancyGrid& o) const {
  return width_ == o.width_ && height_ == o.height_ && resolution_m_ == o.resolution_m_ &&
         origin_.x() == o.origin_.x() && origin_.y() == o.origin_.y() && origin_.yaw() == o.origin_.yaw() &&
         cells_ == o.cells_;
}

}  // namespace locstudio
