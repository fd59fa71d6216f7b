#include "engine/mapping/log_odds_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/core/check.h"

namespace locstudio {

namespace {

// Largest grid GrowToContain builds (cells); bigger requests are refused.
constexpr double kMaxCells = 2.0e8;

double Logit(double p) { return std::log(p / (1.0 - p)); }

enum class BeamKind : std::uint8_t { kSkip = 0, kHit, kFreeOnly };

struct Beam {
  BeamKind kind = BeamKind::kSkip;
  double length_m = 0.0;
};

// The beam rules of the header comment.
Beam ClassifyBeam(float reading, const LaserScan& scan, const LogOddsModel& m) {
  const double r = static_cast<double>(reading);
  if (!std::isfinite(r) || r <= 0.0 || r < static_cast<double>(scan.range_min_m)) return {};
  const bool no_return = scan.range_max_m > 0.0f && reading >= scan.range_max_m;
  if (no_return) {
    const double len = std::min(m.no_return_free_m, m.max_range_m);
    return len > 0.0 ? Beam{BeamKind::kFreeOnly, len} : Beam{};
  }
  if (r > m.max_range_m) return {BeamKind::kFreeOnly, m.max_range_m};
  return {BeamKind::kHit, r};
}

// Clips the segment a + t (b - a), t in [0, 1], to the box [0, w] x [0, h]
// (Liang & Barsky 1984). False when it misses the box.
bool ClipSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double w, double h, double* t0, double* t1) {
  const Eigen::Vector2d d = b - a;
  *t0 = 0.0;
  *t1 = 1.0;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a.x(), w - a.x(), a.y(), h - a.y()};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0.0) {
      if (q[k] < 0.0) return false;
      continue;
    }
    const double r = q[k] / p[k];
    if (p[k] < 0.0) {
      *t0 = std::max(*t0, r);
    } else {
      *t1 = std::min(*t1, r);
    }
  }
  return *t0 <= *t1;
}

}  // namespace

LogOddsGrid::LogOddsGrid(int width, int height, double resolution_m, const Eigen::Vector2d& origin_m,
                         const LogOddsModel& model)
    : width_(width), height_(height), resolution_m_(resolution_m), origin_m_(origin_m), model_(model) {
  LS_CHECK(width >= 0 && height >= 0 && resolution_m > 0.0) << width << "x" << height << " @" << resolution_m;
  LS_CHECK(model.prob_hit > 0.0 && model.prob_hit < 1.0 && model.prob_miss > 0.0 && model.prob_miss < 1.0 &&
           model.clamp_min > 0.0 && model.clamp_min < model.clamp_max && model.clamp_max < 1.0)
      << "invalid log-odds model";
  l_hit_ = static_cast<float>(Logit(model.prob_hit));
  l_miss_ = static_cast<float>(Logit(model.prob_miss));
  l_min_ = static_cast<float>(Logit(model.clamp_min));
  l_max_ = static_cast<float>(Logit(model.clamp_max));
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  log_odds_.assign(n, 0.0f);
  observations_.assign(n, 0);
  last_update_.assign(n, 0);
}

double LogOddsGrid::Probability(int ix, int iy) const {
  return 1.0 / (1.0 + std::exp(-static_cast<double>(LogOdds(ix, iy))));
}

std::optional<Eigen::AlignedBox2d> LogOddsGrid::ScanBounds(const LaserScan& scan, const Pose2& T_map_base,
                                                           const LogOddsModel& model) {
  const Pose2 T_map_laser = T_map_base * scan.T_base_laser;
  Eigen::AlignedBox2d box;
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const Beam beam = ClassifyBeam(scan.ranges_m[i], scan, model);
    if (beam.kind == BeamKind::kSkip) continue;
    const double a = static_cast<double>(scan.angle_min_rad) +
                     static_cast<double>(i) * static_cast<double>(scan.angle_increment_rad);
    box.extend(T_map_laser * Eigen::Vector2d(beam.length_m * std::cos(a), beam.length_m * std::sin(a)));
  }
  if (box.isEmpty()) return std::nullopt;
  box.extend(T_map_laser.translation());
  return box;
}

void LogOddsGrid::ApplyHit(std::size_t index) {
  last_update_[index] = update_id_;
  log_odds_[index] = std::min(log_odds_[index] + l_hit_, l_max_);
  if (observations_[index] < std::numeric_limits<std::uint16_t>::max()) ++observations_[index];
}

void LogOddsGrid::ApplyMiss(std::size_t index) {
  last_update_[index] = update_id_;
  log_odds_[index] = std::max(log_odds_[index] + l_miss_, l_min_);
  if (observations_[index] < std::numeric_limits<std::uint16_t>::max()) ++observations_[index];
}

void LogOddsGrid::TraceFree(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  double t0 = 0.0, t1 = 1.0;
  if (!ClipSegment(a, b, width_, height_, &t0, &t1)) return;
  const Eigen::Vector2d d = b - a;
  const Eigen::Vector2d s = a + t0 * d;
  const Eigen::Vector2d e = a + t1 * d;
  auto cell = [](double v, int n) { return std::clamp(static_cast<int>(std::floor(v)), 0, n - 1); };
  int ix = cell(s.x(), width_), iy = cell(s.y(), height_);
  const int ex = cell(e.x(), width_), ey = cell(e.y(), height_);
  // Amanatides & Woo (1987): step to whichever cell border the ray meets
  // first; once one axis reached the end cell only the other one moves, so
  // the walk ends in exactly |ex - ix| + |ey - iy| steps.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int step_x = d.x() > 0 ? 1 : -1;
  const int step_y = d.y() > 0 ? 1 : -1;
  const double t_delta_x = d.x() != 0.0 ? std::abs(1.0 / d.x()) : kInf;
  const double t_delta_y = d.y() != 0.0 ? std::abs(1.0 / d.y()) : kInf;
  double t_max_x = d.x() > 0 ? (ix + 1 - s.x()) * t_delta_x : d.x() < 0 ? (s.x() - ix) * t_delta_x : kInf;
  double t_max_y = d.y() > 0 ? (iy + 1 - s.y()) * t_delta_y : d.y() < 0 ? (s.y() - iy) * t_delta_y : kInf;
  const int steps = std::abs(ex - ix) + std::abs(ey - iy);
  for (int k = 0;; ++k) {
    const std::size_t index = Index(ix, iy);
    if (last_update_[index] != update_id_) ApplyMiss(index);
    if (k == steps) break;
    if (ix == ex || (iy != ey && t_max_y <= t_max_x)) {
      t_max_y += t_delta_y;
      iy += step_y;
    } else {
      t_max_x += t_delta_x;
      ix += step_x;
    }
  }
}

void LogOddsGrid::Integrate(const LaserScan& scan, const Pose2& T_map_base) {
  ++scans_integrated_;
  if (width_ == 0 || height_ == 0) return;
  if (++update_id_ == 0) {  // wrapped: forget the old marks
    std::fill(last_update_.begin(), last_update_.end(), 0u);
    update_id_ = 1;
  }
  if (last_update_.size() != log_odds_.size()) last_update_.assign(log_odds_.size(), 0u);  // after Cropped()
  const double inv_res = 1.0 / resolution_m_;
  const Pose2 T_map_laser = T_map_base * scan.T_base_laser;
  const Eigen::Vector2d o = (T_map_laser.translation() - origin_m_) * inv_res;
  constexpr double kFar = 1e8;  // cells; beyond it int conversion is unsafe
  if (!o.allFinite() || std::abs(o.x()) > kFar || std::abs(o.y()) > kFar) return;
  const std::size_t n = scan.ranges_m.size();
  scratch_ends_.resize(n);
  scratch_hit_.resize(n);
  const Eigen::AlignedBox2d grid_box(Eigen::Vector2d::Zero(), Eigen::Vector2d(width_, height_));
  Eigen::AlignedBox2d updated;
  // Pass 1: endpoints, hits.
  for (std::size_t i = 0; i < n; ++i) {
    const Beam beam = ClassifyBeam(scan.ranges_m[i], scan, model_);
    scratch_hit_[i] = static_cast<std::uint8_t>(beam.kind);
    if (beam.kind == BeamKind::kSkip) continue;
    const double a = T_map_laser.yaw() + static_cast<double>(scan.angle_min_rad) +
                     static_cast<double>(i) * static_cast<double>(scan.angle_increment_rad);
    const Eigen::Vector2d end = o + (beam.length_m * inv_res) * Eigen::Vector2d(std::cos(a), std::sin(a));
    scratch_ends_[i] = end;
    updated.extend(end);
    if (beam.kind != BeamKind::kHit) continue;
    const double fx = std::floor(end.x()), fy = std::floor(end.y());
    if (fx < 0 || fy < 0 || fx >= width_ || fy >= height_) continue;
    const std::size_t index = Index(static_cast<int>(fx), static_cast<int>(fy));
    if (last_update_[index] != update_id_) ApplyHit(index);
  }
  if (updated.isEmpty()) return;
  // Pass 2: free space along every beam (hit cells are marked, so skipped).
  for (std::size_t i = 0; i < n; ++i) {
    if (scratch_hit_[i] != static_cast<std::uint8_t>(BeamKind::kSkip)) TraceFree(o, scratch_ends_[i]);
  }
  updated.extend(o);
  updated = updated.intersection(grid_box);
  if (updated.isEmpty()) return;
  auto cell = [](double v, int size) { return std::clamp(static_cast<int>(std::floor(v)), 0, size - 1); };
  touched_.extend(Eigen::Vector2i(cell(updated.min().x(), width_), cell(updated.min().y(), height_)));
  touched_.extend(Eigen::Vector2i(cell(updated.max().x(), width_), cell(updated.max().y(), height_)));
}

bool LogOddsGrid::GrowToContain(const Eigen::AlignedBox2d& box_m, double padding_m) {
  if (box_m.isEmpty() || !box_m.min().allFinite() || !box_m.max().allFinite()) return false;
  const Eigen::Vector2d lo = box_m.min() - Eigen::Vector2d::Constant(padding_m);
  const Eigen::Vector2d hi = box_m.max() + Eigen::Vector2d::Constant(padding_m);
  const double res = resolution_m_;
  if (width_ == 0 || height_ == 0) {
    const Eigen::Vector2d origin = (lo / res).array().floor() * res;
    const Eigen::Vector2d cells = ((hi - origin) / res).array().ceil();
    if (cells.x() * cells.y() > kMaxCells) return false;
    LogOddsGrid grown(static_cast<int>(cells.x()), static_cast<int>(cells.y()), res, origin, model_);
    grown.scans_integrated_ = scans_integrated_;
    *this = std::move(grown);
    return true;
  }
  // New cell range relative to the old grid, as doubles (no int overflow).
  const double x0 = std::min(0.0, std::floor((lo.x() - origin_m_.x()) / res));
  const double y0 = std::min(0.0, std::floor((lo.y() - origin_m_.y()) / res));
  const double x1 = std::max(static_cast<double>(width_), std::ceil((hi.x() - origin_m_.x()) / res));
  const double y1 = std::max(static_cast<double>(height_), std::ceil((hi.y() - origin_m_.y()) / res));
  if (x0 == 0.0 && y0 == 0.0 && x1 == width_ && y1 == height_) return true;
  if ((x1 - x0) * (y1 - y0) > kMaxCells) return false;
  const int dx = static_cast<int>(-x0), dy = static_cast<int>(-y0);
  LogOddsGrid grown(static_cast<int>(x1 - x0), static_cast<int>(y1 - y0), res,
                    origin_m_ + Eigen::Vector2d(x0 * res, y0 * res), model_);
  for (int iy = 0; iy < height_; ++iy) {
    const std::size_t from = Index(0, iy);
    const std::size_t to = grown.Index(dx, iy + dy);
    std::copy_n(log_odds_.begin() + static_cast<std::ptrdiff_t>(from), width_,
                grown.log_odds_.begin() + static_cast<std::ptrdiff_t>(to));
    std::copy_n(observations_.begin() + static_cast<std::ptrdiff_t>(from), width_,
                grown.observations_.begin() + static_cast<std::ptrdiff_t>(to));
  }
  if (!touched_.isEmpty())
    grown.touched_ =
        Eigen::AlignedBox2i(touched_.min() + Eigen::Vector2i(dx, dy), touched_.max() + Eigen::Vector2i(dx, dy));
  grown.scans_integrated_ = scans_integrated_;
  *this = std::move(grown);
  return true;
}

LogOddsGrid LogOddsGrid::Cropped() const {
  if (touched_.isEmpty() || width_ == 0 || height_ == 0) {
    LogOddsGrid empty(0, 0, resolution_m_, origin_m_, model_);
    empty.scans_integrated_ = scans_integrated_;
    return empty;
  }
  const Eigen::Vector2i lo = touched_.min(), size = touched_.max() - touched_.min() + Eigen::Vector2i::Ones();
  LogOddsGrid out(size.x(), size.y(), resolution_m_, origin_m_ + resolution_m_ * lo.cast<double>(), model_);
  for (int iy = 0; iy < size.y(); ++iy) {
    const std::size_t from = Index(lo.x(), lo.y() + iy);
    const std::size_t to = out.Index(0, iy);
    std::copy_n(log_odds_.begin() + static_cast<std::ptrdiff_t>(from), size.x(),
                out.log_odds_.begin() + static_cast<std::ptrdiff_t>(to));
    std::copy_n(observations_.begin() + static_cast<std::ptrdiff_t>(from), size.x(),
                out.observations_.begin() + static_cast<std::ptrdiff_t>(to));
  }
  out.last_update_ = {};
  out.touched_ = Eigen::AlignedBox2i(Eigen::Vector2i::Zero(), size - Eigen::Vector2i::Ones());
  out.scans_integrated_ = scans_integrated_;
  return out;
}

OccupancyGrid LogOddsGrid::ToOccupancyGrid(const OccupancyThresholds& th) const {
  OccupancyGrid grid(width_, height_, resolution_m_, Pose2(origin_m_.x(), origin_m_.y(), 0.0));
  if (width_ == 0 || height_ == 0) return grid;
  const double l_occ = Logit(std::clamp(th.occupied, 1e-9, 1.0 - 1e-9));
  const double l_free = Logit(std::clamp(th.free, 1e-9, 1.0 - 1e-9));
  auto& cells = grid.mutable_cells();
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (observations_[i] == 0 || observations_[i] < th.min_observations) continue;  // stays unknown
    const double l = static_cast<double>(log_odds_[i]);
    if (th.trinary) {
      if (l >= l_occ) {
        cells[i] = OccupancyGrid::kOccupied;
      } else if (l <= l_free) {
        cells[i] = OccupancyGrid::kFree;
      }
    } else {
      cells[i] = static_cast<std::int8_t>(std::lround(100.0 / (1.0 + std::exp(-l))));
    }
  }
  return grid;
}

}  // namespace locstudio
