#include "engine/sim/world.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "maps/raycast.h"

namespace locstudio {

namespace {

constexpr double kMaxCells = 2.5e7;
constexpr double kClearanceMax_m = 2.5;  // > the largest person radius
constexpr int kOccupiedMin = 65;
constexpr int kFreeMax = 20;

// Marks every cell the segment a-b passes through (Amanatides & Woo 1987
// traversal, as in maps/raycast.cpp), so a wall is 4-connected and no ray
// can slip between two diagonal cells.
void RasterizeSegment(OccupancyGrid& grid, const Eigen::Vector2d& a_map, const Eigen::Vector2d& b_map) {
  const double res = grid.resolution();
  const Eigen::Vector2d a = grid.origin().Inverse() * a_map / res;
  const Eigen::Vector2d b = grid.origin().Inverse() * b_map / res;
  const Eigen::Vector2d d = b - a;
  const double length = d.norm();
  int ix = static_cast<int>(std::floor(a.x()));
  int iy = static_cast<int>(std::floor(a.y()));
  const int end_x = static_cast<int>(std::floor(b.x()));
  const int end_y = static_cast<int>(std::floor(b.y()));
  if (grid.InBounds(ix, iy)) grid.Set(ix, iy, OccupancyGrid::kOccupied);
  if (length == 0.0) return;
  const double dx = d.x() / length, dy = d.y() / length;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int step_x = dx > 0 ? 1 : -1;
  const int step_y = dy > 0 ? 1 : -1;
  const double t_delta_x = dx != 0 ? std::abs(1.0 / dx) : kInf;
  const double t_delta_y = dy != 0 ? std::abs(1.0 / dy) : kInf;
  double t_max_x = dx > 0 ? (ix + 1 - a.x()) * t_delta_x : dx < 0 ? (a.x() - ix) * t_delta_x : kInf;
  double t_max_y = dy > 0 ? (iy + 1 - a.y()) * t_delta_y : dy < 0 ? (a.y() - iy) * t_delta_y : kInf;
  const long max_steps = std::abs(end_x - ix) + std::abs(end_y - iy);
  for (long step = 0; step < max_steps; ++step) {
    if (std::min(t_max_x, t_max_y) > length) break;
    if (t_max_x < t_max_y) {
      t_max_x += t_delta_x;
      ix += step_x;
    } else {
      t_max_y += t_delta_y;
      iy += step_y;
    }
    if (grid.InBounds(ix, iy)) grid.Set(ix, iy, OccupancyGrid::kOccupied);
  }
}

// 4-connected flood fill of unknown cells from the seeds.
void FloodFree(OccupancyGrid& grid, const std::vector<Eigen::Vector2d>& seeds) {
  std::deque<Eigen::Vector2i> queue;
  for (const auto& s : seeds) {
    const auto c = grid.WorldToCell(s);
    if (c && grid.At(c->x(), c->y()) == OccupancyGrid::kUnknown) {
      grid.Set(c->x(), c->y(), OccupancyGrid::kFree);
      queue.push_back(*c);
    }
  }
  if (queue.empty()) {  // nothing to start from: all but the walls is free
    for (auto& v : grid.mutable_cells()) {
      if (v == OccupancyGrid::kUnknown) v = OccupancyGrid::kFree;
    }
    return;
  }
  constexpr int kDx[] = {1, -1, 0, 0};
  constexpr int kDy[] = {0, 0, 1, -1};
  while (!queue.empty()) {
    const Eigen::Vector2i c = queue.front();
    queue.pop_front();
    for (int k = 0; k < 4; ++k) {
      const int nx = c.x() + kDx[k], ny = c.y() + kDy[k];
      if (grid.InBounds(nx, ny) && grid.At(nx, ny) == OccupancyGrid::kUnknown) {
        grid.Set(nx, ny, OccupancyGrid::kFree);
        queue.emplace_back(nx, ny);
      }
    }
  }
}

std::string ResolveAppearance(const WallSegment& w, const std::vector<AppearanceRegion>& regions,
                              const std::string& fallback) {
  if (!w.appearance.empty()) return w.appearance;
  const Eigen::Vector2d mid = 0.5 * (w.a + w.b);
  for (const auto& r : regions) {
    if (mid.x() >= r.min.x() && mid.x() <= r.max.x() && mid.y() >= r.min.y() && mid.y() <= r.max.y()) {
      return r.appearance;
    }
  }
  return fallback;
}

}  // namespace

Expected<World> World::FromWalls(std::vector<WallSegment> walls, const std::vector<AppearanceRegion>& regions,
                                 const std::string& default_appearance, double resolution_m, double margin_m,
                                 const std::vector<Eigen::Vector2d>& seeds) {
  if (walls.empty()) return InvalidArgument("world: no walls");
  if (!(resolution_m > 0.0) || !(margin_m >= 0.0)) return InvalidArgument("world: bad resolution or margin");
  Eigen::Vector2d lo = walls.front().a, hi = walls.front().a;
  for (const auto& w : walls) {
    lo = lo.cwiseMin(w.a).cwiseMin(w.b);
    hi = hi.cwiseMax(w.a).cwiseMax(w.b);
  }
  for (const auto& s : seeds) {
    lo = lo.cwiseMin(s);
    hi = hi.cwiseMax(s);
  }
  // Cell centres on multiples of the resolution.
  const double ox = std::floor((lo.x() - margin_m) / resolution_m) * resolution_m - 0.5 * resolution_m;
  const double oy = std::floor((lo.y() - margin_m) / resolution_m) * resolution_m - 0.5 * resolution_m;
  const double w_cells = std::ceil((hi.x() + margin_m - ox) / resolution_m) + 1.0;
  const double h_cells = std::ceil((hi.y() + margin_m - oy) / resolution_m) + 1.0;
  if (w_cells * h_cells > kMaxCells) {
    return InvalidArgument("world: the walls span " + std::to_string(static_cast<long>(w_cells)) + " x " +
                           std::to_string(static_cast<long>(h_cells)) +
                           " cells at this resolution (limit 2.5e7); raise world.resolution");
  }
  World world;
  world.grid_ = OccupancyGrid(static_cast<int>(w_cells), static_cast<int>(h_cells), resolution_m, Pose2(ox, oy, 0.0),
                              OccupancyGrid::kUnknown);
  for (auto& w : walls) {
    RasterizeSegment(world.grid_, w.a, w.b);
    w.appearance = ResolveAppearance(w, regions, default_appearance);
    world.prepared_.push_back({w.a, w.b - w.a});
  }
  FloodFree(world.grid_, seeds);
  world.walls_ = std::move(walls);
  world.clearance_ = DistanceField(world.grid_, kClearanceMax_m, kOccupiedMin);
  return world;
}

Expected<World> World::FromGrid(OccupancyGrid grid) {
  if (grid.empty()) return InvalidArgument("world: the map is empty");
  if (static_cast<double>(grid.width()) * grid.height() > 4 * kMaxCells) {
    return InvalidArgument("world: the map has more than 1e8 cells");
  }
  World world;
  world.grid_ = std::move(grid);
  world.clearance_ = DistanceField(world.grid_, kClearanceMax_m, kOccupiedMin);
  return world;
}

double World::CastRay(const Eigen::Vector2d& origin, double angle_rad, double max_range_m) const {
  if (prepared_.empty()) return locstudio::CastRay(grid_, origin, angle_rad, max_range_m, kOccupiedMin);
  const Eigen::Vector2d u(std::cos(angle_rad), std::sin(angle_rad));
  double best = max_range_m;
  for (const auto& w : prepared_) {
    const double t = RaySegmentDistance(origin, u, w.a, w.d);
    if (t >= 0.0 && t < best) best = t;
  }
  return best;
}

bool World::IsFree(const Eigen::Vector2d& p, double radius_m) const {
  const auto c = grid_.WorldToCell(p);
  if (!c) return false;
  const int v = grid_.At(c->x(), c->y());
  if (v < 0 || v > kFreeMax) return false;
  return static_cast<double>(clearance_.AtCell(c->x(), c->y())) > radius_m;
}

World::Crossing World::FirstCrossing(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  Crossing first;
  const double length = (b - a).norm();
  if (length == 0.0) return first;
  const Eigen::Vector2d u = (b - a) / length;
  if (!prepared_.empty()) {
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < prepared_.size(); ++i) {
      const double t = RaySegmentDistance(a, u, prepared_[i].a, prepared_[i].d);
      if (t >= 0.0 && t <= length && t < nearest) {
        nearest = t;
        first = {true, static_cast<int>(i), a + t * u};
      }
    }
    return first;
  }
  // A grid: every half cell along the segment, the first occupied cell.
  const double step = 0.5 * grid_.resolution();
  const auto steps = static_cast<long>(std::ceil(length / step));
  for (long k = 0; k <= steps; ++k) {
    const Eigen::Vector2d p = a + std::min(length, static_cast<double>(k) * step) * u;
    const auto c = grid_.WorldToCell(p);
    if (c && grid_.At(c->x(), c->y()) >= kOccupiedMin) return {true, -1, p};
  }
  return first;
}

}  // namespace locstudio
