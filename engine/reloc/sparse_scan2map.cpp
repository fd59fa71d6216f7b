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

// p(m_hit) of the beam ending at `p_map`: the best occupied value within
// the radius, / 100; 0 when none (no hit).
double HitProbability(const OccupancyGrid& map, const Eigen::Vector2d& p_map, const SparseScan2MapConfig& c) {
  const auto cell = map.WorldToCell(p_map);
  if (!cell) return 0.0;
  int best = 0;
  for (int dy = -c.hit_radius_cells; dy <= c.hit_radius_cells; ++dy) {
    for (int dx = -c.hit_radius_cells; dx <= c.hit_radius_cells; ++dx) {
      const int ix = cell->x() + dx, iy = cell->y() + dy;
      if (!map.InBounds(ix, iy)) continue;
      const int v = map.At(ix, iy);
      if (v >= c.occupied_min) best = std::max(best, v);
    }
  }
  return best / 100.0;
}

}  // namespace

Scan2MapScore SparseScan2MapScore(const LaserScan& scan, const Pose2& T_map_base, const OccupancyGrid& map,
                                  const SparseScan2MapConfig& config) {
  Scan2MapScore s;
  s.beams = scan.ranges_m.size();
  if (map.empty()) return s;
  const Pose2 T_map_laser = T_map_base * scan.T_base_laser;
  const std::size_t step = static_cast<std::size_t>(std::max(1, config.beam_interval));
  std::size_t k = 0;
  while (k < s.beams) {
    const float r = scan.ranges_m[k];
    double p = 0.0;
    if (std::isfinite(r) && r > scan.range_min_m && r < scan.range_max_m) {
      const double a = scan.AngleOf(k), range = r;
      p = HitProbability(map, T_map_laser * Eigen::Vector2d(range * std::cos(a), range * std::sin(a)), config);
    }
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

}  // namespace locstudio
