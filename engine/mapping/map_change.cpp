// The map-change layer: steps 1-3 of map_change.h per beam, then the
// ratio test per cell.

#include "engine/mapping/map_change.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

namespace locstudio {

const FieldTable<MapChangeConfig>& MapChangeConfig::Fields() {
  static const auto table =
      FieldTable<MapChangeConfig>()
          .Double("ratio", &MapChangeConfig::ratio, "", 0.01, 1.0,
                  "share of a cell's observations that must disagree with the map for a change")
          .Int("min_observations", &MapChangeConfig::min_observations, "", 1, 1000000,
               "observations a cell needs before it can be a change")
          .Double("match_radius", &MapChangeConfig::match_radius_m, "m", 0.0, 5.0,
                  "an endpoint this close to a mapped obstacle agrees with the map")
          .Double("min_incidence", &MapChangeConfig::min_incidence_deg, "deg", 0.0, 90.0,
                  "beams crossing a mapped surface at a shallower angle do not count as passing through it")
          .Int("scan_stride", &MapChangeConfig::scan_stride, "", 1, 100000, "use every n-th scan")
          .Int("beam_stride", &MapChangeConfig::beam_stride, "", 1, 100000, "use every n-th beam of a scan")
          .Int("free_max", &MapChangeConfig::free_max, "", 0, 100, "map cell values up to this are free")
          .Int("occupied_min", &MapChangeConfig::occupied_min, "", 0, 100, "map cell values from this are occupied");
  return table;
}

Status MapChangeConfig::Validate() const {
  if (!(ratio > 0.0 && ratio <= 1.0)) return InvalidArgument("ratio: must be in (0, 1]");
  if (min_observations < 1) return InvalidArgument("min_observations: must be >= 1");
  if (!(match_radius_m >= 0.0) || !std::isfinite(match_radius_m))
    return InvalidArgument("match_radius: must be >= 0 m");
  if (scan_stride < 1) return InvalidArgument("scan_stride: must be >= 1");
  if (beam_stride < 1) return InvalidArgument("beam_stride: must be >= 1");
  if (free_max >= occupied_min) return InvalidArgument("free_max: must be below occupied_min");
  return Status::Ok();
}

Eigen::Vector2d MapChange::CellCenter(const MapChangeCell& c) const {
  return origin * Eigen::Vector2d((c.ix + 0.5) * resolution_m, (c.iy + 0.5) * resolution_m);
}

namespace {

constexpr double kMinCrossing = 0.5;  // cells of a beam inside an occupied cell to count as passing through it

// A square dilation of the map's occupied cells by r cells, row pass then column pass.
std::vector<std::uint8_t> DilateOccupied(const OccupancyGrid& map, int occupied_min, int r) {
  const int w = map.width(), h = map.height();
  std::vector<std::uint8_t> rows(static_cast<std::size_t>(w) * h, 0), out(rows.size(), 0);
  auto at = [w](int x, int y) { return static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + x; };
  for (int y = 0; y < h; ++y) {
    int last = std::numeric_limits<int>::min() / 2;  // x of the last occupied cell seen from the left
    for (int x = 0; x < w + r; ++x) {
      if (x < w && map.At(x, y) >= occupied_min) last = x;
      // Cells x - r .. x see an occupied cell at `last` when it is within r.
      const int c = x - r;
      if (c >= 0 && c < w && x - last <= 2 * r) rows[at(c, y)] = 1;
    }
  }
  for (int x = 0; x < w; ++x) {
    int last = std::numeric_limits<int>::min() / 2;
    for (int y = 0; y < h + r; ++y) {
      if (y < h && rows[at(x, y)]) last = y;
      const int c = y - r;
      if (c >= 0 && c < h && y - last <= 2 * r) out[at(x, c)] = 1;
    }
  }
  return out;
}

// Calls fn(ix, iy, inside) for each cell the segment a -> b (grid cell
// units) crosses, from a's cell on (Amanatides & Woo 1987), b's cell
// included; `inside` is the length of the segment in the cell (cells).
template <typename Fn>
void WalkCells(const Eigen::Vector2d& a, const Eigen::Vector2d& b, Fn&& fn) {
  const Eigen::Vector2d d = b - a;
  const double length = d.norm();
  int ix = static_cast<int>(std::floor(a.x())), iy = static_cast<int>(std::floor(a.y()));
  const int end_x = static_cast<int>(std::floor(b.x())), end_y = static_cast<int>(std::floor(b.y()));
  if (length < 1e-12) {
    fn(ix, iy, 0.0);
    return;
  }
  const double dx = d.x() / length, dy = d.y() / length;
  const int step_x = dx > 0 ? 1 : -1, step_y = dy > 0 ? 1 : -1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double t_delta_x = dx != 0 ? std::abs(1.0 / dx) : kInf;
  const double t_delta_y = dy != 0 ? std::abs(1.0 / dy) : kInf;
  double t_max_x = dx > 0 ? (ix + 1 - a.x()) * t_delta_x : dx < 0 ? (a.x() - ix) * t_delta_x : kInf;
  double t_max_y = dy > 0 ? (iy + 1 - a.y()) * t_delta_y : dy < 0 ? (a.y() - iy) * t_delta_y : kInf;
  const int max_steps = std::abs(end_x - ix) + std::abs(end_y - iy) + 1;
  double t = 0.0;  // where the segment entered the current cell
  for (int i = 0; i < max_steps; ++i) {
    const double exit = std::min({t_max_x, t_max_y, length});
    fn(ix, iy, exit - t);
    if ((ix == end_x && iy == end_y) || exit >= length) return;
    t = exit;
    if (t_max_x < t_max_y) {
      t_max_x += t_delta_x;
      ix += step_x;
    } else {
      t_max_y += t_delta_y;
      iy += step_y;
    }
  }
}

}  // namespace

MapChangeDetector::MapChangeDetector(const OccupancyGrid& map, const MapChangeConfig& config)
    : map_(map), config_(config) {
  radius_cells_ =
      map.resolution() > 0 ? static_cast<int>(std::ceil(config.match_radius_m / map.resolution() - 1e-9)) : 0;
  near_occupied_ = DilateOccupied(map, config.occupied_min, radius_cells_);
  observations_.assign(map.cells().size(), 0);
  disagreements_.assign(map.cells().size(), 0);
}

bool MapChangeDetector::Grazing(int ix, int iy, const Eigen::Vector2d& direction) const {
  // The principal axis of the occupied cells in the 5 x 5 cells around.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  int n = 0;
  for (int y = std::max(0, iy - 2); y <= std::min(map_.height() - 1, iy + 2); ++y) {
    for (int x = std::max(0, ix - 2); x <= std::min(map_.width() - 1, ix + 2); ++x) {
      if (!Occupied(x, y)) continue;
      const Eigen::Vector2d p(x, y);
      mean += p;
      scatter += p * p.transpose();
      ++n;
    }
  }
  if (n < 3) return false;
  mean /= n;
  const Eigen::Matrix2d cov = scatter / n - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  if (!(eig.eigenvalues()(1) > 2.0 * eig.eigenvalues()(0))) return false;  // a blob or a corner: no one surface
  const double cos_angle = std::abs(eig.eigenvectors().col(1).dot(direction));
  return cos_angle > std::cos(config_.min_incidence_deg * M_PI / 180.0);
}

void MapChangeDetector::AddBeam(const Eigen::Vector2d& laser_map, const Eigen::Vector2d& end_map, double range_m) {
  const double res = map_.resolution();
  const Pose2 T_grid_map = map_.origin().Inverse();
  const Eigen::Vector2d a = T_grid_map * laser_map / res;
  const Eigen::Vector2d e = T_grid_map * end_map / res;
  const int ex = static_cast<int>(std::floor(e.x())), ey = static_cast<int>(std::floor(e.y()));
  // 1-2. The endpoint's cell, and the mapped obstacles around it.
  if (map_.InBounds(ex, ey)) {
    const std::size_t i = Index(ex, ey);
    if (Free(ex, ey)) {
      ++observations_[i];
      if (!near_occupied_[i]) ++disagreements_[i];
    }
    for (int y = std::max(0, ey - radius_cells_); y <= std::min(map_.height() - 1, ey + radius_cells_); ++y) {
      for (int x = std::max(0, ex - radius_cells_); x <= std::min(map_.width() - 1, ex + radius_cells_); ++x) {
        if (Occupied(x, y)) ++observations_[Index(x, y)];
      }
    }
  }
  // 3. The cells crossed, up to match_radius short of the endpoint.
  const double pass_m = range_m - config_.match_radius_m - 0.5 * res;
  if (pass_m <= 0.0) return;
  const Eigen::Vector2d b = a + (e - a) * (pass_m / range_m);
  const Eigen::Vector2d direction = (e - a).normalized();
  WalkCells(a, b, [&](int x, int y, double inside) {
    if (!map_.InBounds(x, y)) return;
    const std::size_t i = Index(x, y);
    if (Occupied(x, y)) {
      // A beam that only clips the cell's corner (a wall drawn a little
      // thicker than it is, a beam along it) is no evidence either way.
      if (inside < kMinCrossing || Grazing(x, y, direction)) return;
      ++observations_[i];
      ++disagreements_[i];
    } else if (Free(x, y)) {
      ++observations_[i];
    }
  });
}

void MapChangeDetector::AddScan(const LaserScan& scan, const Pose2& T_map_base) {
  if (scans_seen_++ % static_cast<std::size_t>(config_.scan_stride) != 0 || map_.empty()) return;
  ++scans_used_;
  const Pose2 T_map_laser = T_map_base * scan.T_base_laser;
  const Eigen::Vector2d laser = T_map_laser.translation();
  for (std::size_t b = 0; b < scan.ranges_m.size(); b += static_cast<std::size_t>(config_.beam_stride)) {
    const float range = scan.ranges_m[b];
    if (!std::isfinite(range) || range <= scan.range_min_m || range >= scan.range_max_m) continue;
    const double r = range;
    const double angle = scan.AngleOf(b);
    const Eigen::Vector2d end = T_map_laser * Eigen::Vector2d(r * std::cos(angle), r * std::sin(angle));
    AddBeam(laser, end, r);
  }
}

MapChange MapChangeDetector::Result() const {
  MapChange out;
  out.width = map_.width();
  out.height = map_.height();
  out.resolution_m = map_.resolution();
  out.origin = map_.origin();
  out.scans = scans_used_;
  const auto min_obs = static_cast<std::uint32_t>(config_.min_observations);
  for (int iy = 0; iy < map_.height(); ++iy) {
    for (int ix = 0; ix < map_.width(); ++ix) {
      const std::size_t i = Index(ix, iy);
      if (observations_[i] < min_obs) continue;
      ++out.observed_cells;
      const MapChangeCell c{ix, iy, Occupied(ix, iy) ? MapChangeKind::kVanished : MapChangeKind::kAppeared,
                            observations_[i], disagreements_[i]};
      if (c.disagreements == 0 || c.ratio() < config_.ratio) continue;
      ++(c.kind == MapChangeKind::kVanished ? out.vanished : out.appeared);
      out.cells.push_back(c);
    }
  }
  return out;
}

Expected<MapChange> DetectMapChanges(SensorStream& stream, const OccupancyGrid& map, const Trajectory& poses,
                                     const MapChangeConfig& config) {
  LS_RETURN_IF_ERROR(config.Validate());
  if (map.empty()) return InvalidArgument("map change: the map is empty");
  if (poses.empty()) return InvalidArgument("map change: no poses to put the scans at");
  MapChangeDetector detector(map, config);
  LS_RETURN_IF_ERROR(ForEachEvent<LaserScan>(stream, [&](const LaserScan& scan) {
    if (const auto pose = poses.At(scan.stamp, InterpolationMode::kSE2)) detector.AddScan(scan, pose->ToPose2());
  }));
  return detector.Result();
}

}  // namespace locstudio
