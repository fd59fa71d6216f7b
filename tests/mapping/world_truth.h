#pragma once
// The simulator's true geometry for map accuracy checks: distances from a
// point to the world's wall segments (2-D), and to its 3-D surfaces (the
// walls extruded from the floor to wall_height, the floor z = 0 and the
// ceiling z = wall_height, as the RGB-D camera renders them:
// engine/render/world_mesh.h). Computed from the segments, never from a
// built or rasterized grid.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "engine/sim/scenario.h"

namespace locstudio::mapping_testing {

inline double SegmentDistance(const Eigen::Vector2d& p, const WallSegment& w) {
  const Eigen::Vector2d d = w.b - w.a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - w.a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (p - (w.a + t * d)).norm();
}

inline double WallDistance2D(const Eigen::Vector2d& p, const std::vector<WallSegment>& walls) {
  double best = std::numeric_limits<double>::infinity();
  for (const WallSegment& w : walls) best = std::min(best, SegmentDistance(p, w));
  return best;
}

struct SurfaceDistances {
  double wall = 0.0;   // to the nearest wall rectangle
  double floor = 0.0;  // to z = 0
  double ceiling = 0.0;
  double Min() const { return std::min({wall, floor, ceiling}); }
};

inline SurfaceDistances DistancesToSurfaces(const Eigen::Vector3d& p, const std::vector<WallSegment>& walls,
                                            double wall_height_m) {
  SurfaceDistances d;
  const double dz = std::max({0.0, -p.z(), p.z() - wall_height_m});
  d.wall = std::hypot(WallDistance2D(p.head<2>(), walls), dz);
  d.floor = std::abs(p.z());
  d.ceiling = std::abs(p.z() - wall_height_m);
  return d;
}

}  // namespace locstudio::mapping_testing
