#pragma once
// The simulator's static world: wall segments (cast exactly) or an occupancy
// grid (cast with maps/raycast.h), and always a grid for the map the
// localizers get and for the people's free-space checks.
//
// A grid rasterized from walls has its cell centres on multiples of the
// resolution (origin offset by half a cell), so an axis-aligned wall on a
// round coordinate is one cell thick, centred on the wall. Cells the walls
// touch are occupied (100), cells reachable from the seed points without
// crossing a wall are free (0), the rest is unknown (-1).

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/sim/scenario.h"
#include "maps/distance_field.h"
#include "maps/occupancy_grid.h"

namespace locstudio {

class World {
 public:
  World() = default;

  // Rasterizes `walls`; `seeds` are points known to be in free space (the
  // robot's waypoints, kidnap poses): the free area is what they reach.
  // Each wall's empty appearance is resolved from `regions` (the region that
  // contains the wall's midpoint; the first wins) or `default_appearance`.
  static Expected<World> FromWalls(std::vector<WallSegment> walls, const std::vector<AppearanceRegion>& regions,
                                   const std::string& default_appearance, double resolution_m, double margin_m,
                                   const std::vector<Eigen::Vector2d>& seeds);
  static Expected<World> FromGrid(OccupancyGrid grid);

  bool has_walls() const { return !walls_.empty(); }
  const std::vector<WallSegment>& walls() const { return walls_; }
  const OccupancyGrid& grid() const { return grid_; }

  // Range from `origin` along `angle_rad` (world frame) to the first wall,
  // or max_range_m when nothing is hit within range.
  double CastRay(const Eigen::Vector2d& origin, double angle_rad, double max_range_m) const;

  // A disc of `radius_m` at `p` lies in known free space (people moves).
  bool IsFree(const Eigen::Vector2d& p, double radius_m) const;

  // Where the straight segment a-b first meets a wall: the wall's index in
  // walls() for a world of walls (-1 for a grid, whose occupied cell at `at`
  // stops it). `crosses` is false when the segment is clear.
  struct Crossing {
    bool crosses = false;
    int wall = -1;
    Eigen::Vector2d at = Eigen::Vector2d::Zero();
  };
  Crossing FirstCrossing(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;

 private:
  struct PreparedWall {
    Eigen::Vector2d a;
    Eigen::Vector2d d;  // b - a
  };
  std::vector<WallSegment> walls_;
  std::vector<PreparedWall> prepared_;
  OccupancyGrid grid_;
  DistanceField clearance_;
};

// Distance along the unit ray o + t u to the segment [a, a + d], or a
// negative value when the ray misses it (parallel rays miss).
inline double RaySegmentDistance(const Eigen::Vector2d& o, const Eigen::Vector2d& u, const Eigen::Vector2d& a,
                                 const Eigen::Vector2d& d) {
  // o + t u = a + s d  =>  t = cross(a - o, d) / cross(u, d), s = cross(a - o, u) / cross(u, d).
  const double denom = u.x() * d.y() - u.y() * d.x();
  if (denom == 0.0) return -1.0;
  const Eigen::Vector2d w = a - o;
  const double t = (w.x() * d.y() - w.y() * d.x()) / denom;
  const double s = (w.x() * u.y() - w.y() * u.x()) / denom;
  if (t < 0.0 || s < 0.0 || s > 1.0) return -1.0;
  return t;
}

// Distance along the unit ray o + t u to the circle (c, r): the first
// crossing ahead, 0 when o is inside, negative when the ray misses.
inline double RayCircleDistance(const Eigen::Vector2d& o, const Eigen::Vector2d& u, const Eigen::Vector2d& c,
                                double r) {
  const Eigen::Vector2d w = o - c;
  const double b = u.dot(w);
  const double q = w.squaredNorm() - r * r;
  if (q <= 0.0) return 0.0;  // inside
  const double disc = b * b - q;
  if (disc < 0.0 || b > 0.0) return -1.0;  // misses, or the circle is behind
  return -b - std::sqrt(disc);
}

}  // namespace locstudio
