#pragma once
// DistanceField: for every cell of an occupancy grid, the Euclidean distance
// in metres to the nearest occupied cell centre, clamped at max_distance_m.
// The likelihood-field sensor model (Thrun et al., Probabilistic Robotics,
// Table 6.3) and the scan matchers read it; it is computed once per map with
// the exact linear-time transform of Felzenszwalb & Huttenlocher (2012).

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "maps/occupancy_grid.h"

namespace locstudio {

class DistanceField {
 public:
  DistanceField() = default;
  // Cells with value >= occupied_min count as obstacles. Unknown cells are not
  // obstacles (they are flagged, see IsUnknown()).
  DistanceField(const OccupancyGrid& grid, double max_distance_m, int occupied_min = 65);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_m_; }
  double max_distance() const { return max_distance_m_; }
  const Pose2& origin() const { return origin_; }

  // Distance at a cell (metres, <= max_distance()).
  float AtCell(int ix, int iy) const { return dist_[Index(ix, iy)]; }
  // Distance at a map-frame point: nearest cell; max_distance() outside.
  float At(const Eigen::Vector2d& p_map) const;
  // Same for a point already in grid coordinates (metres from the grid's
  // lower-left corner, along its axes) — the fast path for scan loops.
  float AtGrid(double gx_m, double gy_m) const {
    const int ix = static_cast<int>(std::floor(gx_m * inv_resolution_));
    const int iy = static_cast<int>(std::floor(gy_m * inv_resolution_));
    if (ix < 0 || iy < 0 || ix >= width_ || iy >= height_) return static_cast<float>(max_distance_m_);
    return dist_[Index(ix, iy)];
  }
  bool IsUnknownCell(int ix, int iy) const { return unknown_[Index(ix, iy)] != 0; }
  bool IsOccupiedCell(int ix, int iy) const { return dist_[Index(ix, iy)] == 0.0f; }

 private:
  std::size_t Index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(ix);
  }
  int width_ = 0;
  int height_ = 0;
  double resolution_m_ = 0.05;
  double inv_resolution_ = 20.0;
  double max_distance_m_ = 0.0;
  Pose2 origin_;
  std::vector<float> dist_;
  std::vector<std::uint8_t> unknown_;
};

}  // namespace locstudio
