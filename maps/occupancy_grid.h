#pragma once
// OccupancyGrid: a 2-D grid of occupancy values in the ROS convention.
//
//  * cell value -1 = unknown, 0 = free ... 100 = occupied (percent);
//  * cell (0, 0) is the lower-left cell; ix grows along the grid's x-axis,
//    iy along its y-axis (so image row r of a map_server PGM is
//    iy = height - 1 - r);
//  * `origin` is T_map_grid: the pose in the map frame of the lower-left
//    corner of cell (0, 0) (map_server's `origin: [x, y, yaw]`).

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "engine/core/pose.h"

namespace locstudio {

class OccupancyGrid {
 public:
  static constexpr std::int8_t kUnknown = -1;
  static constexpr std::int8_t kFree = 0;
  static constexpr std::int8_t kOccupied = 100;

  OccupancyGrid() = default;
  OccupancyGrid(int width, int height, double resolution_m, const Pose2& origin, std::int8_t fill = kUnknown);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_m_; }
  const Pose2& origin() const { return origin_; }
  bool empty() const { return width_ == 0 || height_ == 0; }

  bool InBounds(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < width_ && iy < height_; }
  std::int8_t At(int ix, int iy) const { return cells_[Index(ix, iy)]; }
  void Set(int ix, int iy, std::int8_t value) { cells_[Index(ix, iy)] = value; }
  const std::vector<std::int8_t>& cells() const { return cells_; }
  std::vector<std::int8_t>& mutable_cells() { return cells_; }

  // Map-frame point -> cell containing it, nullopt outside the grid.
  std::optional<Eigen::Vector2i> WorldToCell(const Eigen::Vector2d& p_map) const;
  // Centre of a cell in the map frame.
  Eigen::Vector2d CellCenter(int ix, int iy) const;
  // Width and height in metres.
  double WidthM() const { return width_ * resolution_m_; }
  double HeightM() const { return height_ * resolution_m_; }

  struct CellCounts {
    std::size_t free = 0;
    std::size_t occupied = 0;
    std::size_t unknown = 0;
    std::size_t intermediate = 0;  // known but neither free nor occupied
  };
  // free: value <= free_max; occupied: value >= occupied_min.
  CellCounts Count(int free_max = 0, int occupied_min = 100) const;

  bool operator==(const OccupancyGrid& o) const;

 private:
  std::size_t Index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(ix);
  }
  int width_ = 0;
  int height_ = 0;
  double resolution_m_ = 0.05;
  Pose2 origin_;
  std::vector<std::int8_t> cells_;
};

}  // namespace locstudio
