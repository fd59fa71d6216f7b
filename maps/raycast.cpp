#include "maps/raycast.h"

#include <cmath>
#include <limits>

namespace locstudio {

double CastRay(const OccupancyGrid& grid, const Eigen::Vector2d& origin_map, double angle_rad, double max_range_m,
               int occupied_min) {
  if (grid.empty()) return max_range_m;
  const double res = grid.resolution();
  // Work in grid coordinates (cells).
  const Eigen::Vector2d o = grid.origin().Inverse() * origin_map / res;
  const double a = angle_rad - grid.origin().yaw();
  const double dx = std::cos(a), dy = std::sin(a);
  int ix = static_cast<int>(std::floor(o.x()));
  int iy = static_cast<int>(std::floor(o.y()));
  const int step_x = dx > 0 ? 1 : -1;
  const int step_y = dy > 0 ? 1 : -1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double t_delta_x = dx != 0 ? std::abs(1.0 / dx) : kInf;
  const double t_delta_y = dy != 0 ? std::abs(1.0 / dy) : kInf;
  double t_max_x = dx > 0 ? (ix + 1 - o.x()) * t_delta_x : dx < 0 ? (o.x() - ix) * t_delta_x : kInf;
  double t_max_y = dy > 0 ? (iy + 1 - o.y()) * t_delta_y : dy < 0 ? (o.y() - iy) * t_delta_y : kInf;
  const double max_cells = max_range_m / res;
  double t = 0.0;  // distance travelled in cells to the entry of the current cell
  while (t <= max_cells) {
    if (!grid.InBounds(ix, iy)) {
      // Outside: the ray may still enter the grid if it started outside.
      const bool leaving = (ix < 0 && step_x < 0) || (ix >= grid.width() && step_x > 0) || (iy < 0 && step_y < 0) ||
                           (iy >= grid.height() && step_y > 0);
      if (leaving) return max_range_m;
    } else if (grid.At(ix, iy) >= occupied_min) {
      return std::min(t * res, max_range_m);
    }
    if (t_max_x < t_max_y) {
      t = t_max_x;
      t_max_x += t_delta_x;
      ix += step_x;
    } else {
      t = t_max_y;
      t_max_y += t_delta_y;
      iy += step_y;
    }
  }
  return max_range_m;
}

}  // namespace locstudio
