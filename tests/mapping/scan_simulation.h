#pragma once
// Synthetic worlds and laser scans for the mapping and scan matching tests:
// worlds are occupancy grids drawn with boxes, scans are cast with
// maps/raycast.h CastRay from known poses.

#include <cmath>
#include <vector>

#include "engine/core/rng.h"
#include "engine/sensors/sensor_types.h"
#include "maps/occupancy_grid.h"
#include "maps/raycast.h"

namespace locstudio::testing {

// A free world of w x h metres, origin at (0, 0).
inline OccupancyGrid MakeFreeWorld(double w_m, double h_m, double resolution_m) {
  return OccupancyGrid(static_cast<int>(std::lround(w_m / resolution_m)),
                       static_cast<int>(std::lround(h_m / resolution_m)), resolution_m, Pose2(), OccupancyGrid::kFree);
}

// Marks every cell whose centre lies in [x0, x1] x [y0, y1] occupied.
inline void FillBox(OccupancyGrid& g, double x0, double y0, double x1, double y1) {
  for (int iy = 0; iy < g.height(); ++iy) {
    for (int ix = 0; ix < g.width(); ++ix) {
      const Eigen::Vector2d c = g.CellCenter(ix, iy);
      if (c.x() >= x0 && c.x() <= x1 && c.y() >= y0 && c.y() <= y1) g.Set(ix, iy, OccupancyGrid::kOccupied);
    }
  }
}

// Walls of thickness t along the outline of [x0, x1] x [y0, y1].
inline void DrawWalls(OccupancyGrid& g, double x0, double y0, double x1, double y1, double t) {
  FillBox(g, x0, y0, x1, y0 + t);
  FillBox(g, x0, y1 - t, x1, y1);
  FillBox(g, x0, y0, x0 + t, y1);
  FillBox(g, x1 - t, y0, x1, y1);
}

struct ScanSimConfig {
  int beams = 360;
  double fov_rad = 2.0 * M_PI;
  double max_range_m = 15.0;
  double noise_sigma_m = 0.0;
};

// A scan from T_world_base (laser at the base); no-hit beams read range_max.
inline LaserScan SimulateScan(const OccupancyGrid& world, const Pose2& T_world_base, const ScanSimConfig& c, Rng* rng,
                              Timestamp stamp = 0) {
  LaserScan scan;
  scan.stamp = stamp;
  scan.angle_increment_rad = static_cast<float>(c.fov_rad / c.beams);
  scan.angle_min_rad = static_cast<float>(c.fov_rad >= 2.0 * M_PI - 1e-9 ? -M_PI : -0.5 * c.fov_rad);
  scan.range_min_m = 0.05f;
  scan.range_max_m = static_cast<float>(c.max_range_m);
  scan.ranges_m.resize(static_cast<std::size_t>(c.beams));
  for (int i = 0; i < c.beams; ++i) {
    const double a = T_world_base.yaw() + static_cast<double>(scan.AngleOf(static_cast<std::size_t>(i)));
    double r = CastRay(world, T_world_base.translation(), a, c.max_range_m);
    if (r < c.max_range_m && rng != nullptr && c.noise_sigma_m > 0) r += rng->Gaussian(0.0, c.noise_sigma_m);
    scan.ranges_m[static_cast<std::size_t>(i)] = r >= c.max_range_m ? scan.range_max_m : static_cast<float>(r);
  }
  return scan;
}

// Poses every `step_m` along the polyline through `waypoints` (heading along
// the segment; the heading turns in place at the corners in steps of at
// most `turn_step_rad`).
inline std::vector<Pose2> PathThrough(const std::vector<Eigen::Vector2d>& waypoints, double step_m,
                                      double turn_step_rad) {
  std::vector<Pose2> path;
  if (waypoints.size() < 2) return path;
  double yaw = std::atan2((waypoints[1] - waypoints[0]).y(), (waypoints[1] - waypoints[0]).x());
  for (std::size_t k = 0; k + 1 < waypoints.size(); ++k) {
    const Eigen::Vector2d a = waypoints[k], b = waypoints[k + 1];
    const double target = std::atan2((b - a).y(), (b - a).x());
    while (std::abs(AngleDiff(target, yaw)) > 1e-9) {
      const double d = AngleDiff(target, yaw);
      yaw += std::abs(d) > turn_step_rad ? std::copysign(turn_step_rad, d) : d;
      path.emplace_back(a.x(), a.y(), yaw);
    }
    const double len = (b - a).norm();
    const int n = static_cast<int>(std::floor(len / step_m));
    for (int i = path.empty() ? 0 : 1; i <= n; ++i) {
      const Eigen::Vector2d p = a + (b - a) * (i * step_m / len);
      path.emplace_back(p.x(), p.y(), target);
    }
  }
  return path;
}

}  // namespace locstudio::testing
