#include "engine/reloc/sparse_scan2map.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace locstudio {

const FieldTable<SparseScan2MapConfig>& SparseScan2MapConfig::Fields() {
  using C = SparseScan2MapConfig;
  static const auto table =
      FieldTable<C>()
          .Int("beam_interval", &C::beam_interval, "beams", 1, 10000,
               "s_LiDAR of Sec. 6.2: beams between two checks while no obstacle is hit (1: every beam)")
          .Int("occupied_min", &C::occupied_min, "", 1, 100, "map cell values at or above this are occupied")
          .Int("hit_radius", &C::hit_radius_cells, "cells", 0, 10,
               "an occupied cell this close to a beam's endpoint counts as its hit (0: the endpoint's cell only)");
  return table;
}

Status SparseScan2MapConfig::Validate() const {
  if (beam_interval < 1) return InvalidArgument("beam_interval: must be >= 1, got " + std::to_string(beam_interval));
  if (occupied_min < 1 || occupied_min > 100) {
    return InvalidArgument("occupied_min: must be in [1, 100], got " + std::to_string(occupied_min));
  }
  if (hit_radius_cells < 0) return InvalidArgument("hit_radius: must be >= 0, got " + std::to_string(hit_radius_cells));
  return Status::Ok();
}

namespace {

// A Pose2 with its cosine and sine computed once: the same arithmetic as
// Pose2::operator*, so the points come out bit for bit as there.
struct Rigid2 {
  explicit Rigid2(const Pose2& p) : x(p.x()), y(p.y()), c(std::cos(p.yaw())), s(std::sin(p.yaw())) {}
  Eigen::Vector2d operator*(const Eigen::Vector2d& v) const {
    return {x + c * v.x() - s * v.y(), y + s * v.x() + c * v.y()};
  }
  double x, y, c, s;
};

// p(m_hit) of the beam ending at `p_map`: the best occupied value within
// the radius, / 100; 0 when none (no hit). `T_grid_map`: the grid origin's
// inverse (as OccupancyGrid::WorldToCell takes it).
double HitProbability(const OccupancyGrid& map, const Rigid2& T_grid_map, const Eigen::Vector2d& p_map,
                      const SparseScan2MapConfig& c) {
  const Eigen::Vector2d p_grid = T_grid_map * p_map;
  const double fx = std::floor(p_grid.x() / map.resolution());
  const double fy = std::floor(p_grid.y() / map.resolution());
  if (!(fx >= 0 && fy >= 0 && fx < map.width() && fy < map.height())) return 0.0;
  const int cx = static_cast<int>(fx), cy = static_cast<int>(fy);
  int best = 0;
  for (int dy = -c.hit_radius_cells; dy <= c.hit_radius_cells; ++dy) {
    for (int dx = -c.hit_radius_cells; dx <= c.hit_radius_cells; ++dx) {
      const int ix = cx + dx, iy = cy + dy;
      if (!map.InBounds(ix, iy)) continue;
      const int v = map.At(ix, iy);
      if (v >= c.occupied_min) best = std::max(best, v);
    }
  }
  return best / 100.0;
}

// The beam schedule of Eq. 4 over `beams` beams; endpoint(k, &p_laser)
// gives beam k's endpoint in the laser frame, false without a return.
template <typename Endpoint>
Scan2MapScore Score(std::size_t beams, const Pose2& T_map_laser, const OccupancyGrid& map,
                    const SparseScan2MapConfig& config, Endpoint&& endpoint) {
  Scan2MapScore s;
  s.beams = beams;
  if (map.empty()) return s;
  const Rigid2 laser(T_map_laser), grid(map.origin().Inverse());
  const std::size_t step = static_cast<std::size_t>(std::max(1, config.beam_interval));
  std::size_t k = 0;
  Eigen::Vector2d p_laser;
  while (k < s.beams) {
    const double p = endpoint(k, &p_laser) ? HitProbability(map, grid, laser * p_laser, config) : 0.0;
    ++s.checked;
    if (p > 0.0) {
      s.score += p;
      ++s.hits;
      ++k;  // dense while the beams hit
    } else {
      k += step;  // back to the interval from this beam on
    }
  }
  return s;
}

bool HasReturn(const LaserScan& scan, std::size_t k) {
  const float r = scan.ranges_m[k];
  return std::isfinite(r) && r > scan.range_min_m && r < scan.range_max_m;
}

Eigen::Vector2d EndpointInLaser(const LaserScan& scan, std::size_t k) {
  const double a = scan.AngleOf(k), range = scan.ranges_m[k];
  return {range * std::cos(a), range * std::sin(a)};
}

}  // namespace

Scan2MapScore SparseScan2MapScore(const LaserScan& scan, const Pose2& T_map_base, const OccupancyGrid& map,
                                  const SparseScan2MapConfig& config) {
  return Score(scan.ranges_m.size(), T_map_base * scan.T_base_laser, map, config,
               [&](std::size_t k, Eigen::Vector2d* p) {
                 if (!HasReturn(scan, k)) return false;
                 *p = EndpointInLaser(scan, k);
                 return true;
               });
}

ScanEndpoints ScanEndpointsOf(const LaserScan& scan) {
  ScanEndpoints e;
  e.T_base_laser = scan.T_base_laser;
  e.p_laser.assign(scan.ranges_m.size(), Eigen::Vector2d::Zero());
  e.has_return.assign(scan.ranges_m.size(), false);
  for (std::size_t k = 0; k < scan.ranges_m.size(); ++k) {
    if (!HasReturn(scan, k)) continue;
    e.has_return[k] = true;
    e.p_laser[k] = EndpointInLaser(scan, k);
  }
  return e;
}

Scan2MapScore SparseScan2MapScore(const ScanEndpoints& scan, const Pose2& T_map_base, const OccupancyGrid& map,
                                  const SparseScan2MapConfig& config) {
  return Score(scan.p_laser.size(), T_map_base * scan.T_base_laser, map, config,
               [&](std::size_t k, Eigen::Vector2d* p) {
                 if (!scan.has_return[k]) return false;
                 *p = scan.p_laser[k];
                 return true;
               });
}

}  // namespace locstudio
