#include "engine/scanmatch/match_grid.h"

#include <algorithm>
#include <cmath>

namespace locstudio {

const FieldTable<MatchGridParams>& MatchGridParams::Fields() {
  using C = MatchGridParams;
  static const auto table = FieldTable<C>()
                                .Double("occupied_prob", &C::occupied_prob, "", 0.01, 0.99,
                                        "submap cells above this probability are what scans are matched to")
                                .Double("max_distance", &C::max_distance_m, "m", 0.02, 5.0,
                                        "distance field truncation; points farther from any obstacle are outliers")
                                .Double("sigma", &C::sigma_m, "m", 0.005, 2.0,
                                        "endpoint noise: likelihood width and refinement residual standard deviation")
                                .Double("normal_radius", &C::normal_radius_m, "m", 0.02, 2.0,
                                        "neighbourhood of the line / blob fit to the submap's obstacles");
  return table;
}

namespace {

// A neighbourhood is a line when its smaller principal spread is below this
// fraction of the larger one.
constexpr double kLineEigenRatio = 0.1;

}  // namespace

void MatchGrid::PrepareKernels(double res, const MatchGridParams& params) {
  if (!kernel_.empty() && kernel_resolution_ == res && kernel_params_ == params) return;
  kernel_.clear();
  const int radius = static_cast<int>(std::floor(params.max_distance_m / res));
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      const double d = std::hypot(dx, dy) * res;
      if (d > params.max_distance_m) continue;
      const double l = std::exp(-0.5 * d * d / (params.sigma_m * params.sigma_m));
      kernel_.push_back({dx, dy, static_cast<float>(d), static_cast<float>(l)});
    }
  }
  neighbourhood_.clear();
  const int nr = static_cast<int>(std::floor(params.normal_radius_m / res));
  for (int dy = -nr; dy <= nr; ++dy) {
    for (int dx = -nr; dx <= nr; ++dx) {
      if (std::hypot(dx, dy) * res <= params.normal_radius_m) neighbourhood_.emplace_back(dx, dy);
    }
  }
  kernel_resolution_ = res;
  kernel_params_ = params;
}

void MatchGrid::FitSurface(std::size_t k) const {
  const double res = resolution_m_;
  const Eigen::Vector2i c = obstacle_cells_[k];
  // Principal components of the obstacle cells around (in cells, relative
  // to c, so the sums stay small). Obstacle cells are the ones at distance 0.
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  for (const Eigen::Vector2i& d : neighbourhood_) {
    const int x = c.x() + d.x(), y = c.y() + d.y();
    if (x < 0 || y < 0 || x >= width_ || y >= height_ || distance_[Index(x, y)] != 0.0f) continue;
    n += 1;
    sx += d.x();
    sy += d.y();
    sxx += d.x() * d.x();
    sxy += d.x() * d.y();
    syy += d.y() * d.y();
  }
  fitted_[k] = 1;
  Obstacle& o = obstacles_[k];
  o.point = origin_m_ + res * (c.cast<double>() + Eigen::Vector2d::Constant(0.5));
  o.normal = Eigen::Vector2d::Zero();
  o.surface = Surface::kIsolated;
  if (n < 3) return;
  const double mx = sx / n, my = sy / n;
  const double cxx = sxx / n - mx * mx, cxy = sxy / n - mx * my, cyy = syy / n - my * my;
  // Eigenvalues of [[cxx, cxy], [cxy, cyy]].
  const double half_tr = 0.5 * (cxx + cyy);
  const double disc = std::sqrt(std::max(0.0, 0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy));
  const double l_max = half_tr + disc, l_min = std::max(0.0, half_tr - disc);
  o.point += res * Eigen::Vector2d(mx, my);
  if (l_max > 0.0 && l_min <= kLineEigenRatio * l_max) {
    // Normal: eigenvector of l_min, i.e. perpendicular to that of l_max.
    Eigen::Vector2d dir = std::abs(cxy) > 1e-12 ? Eigen::Vector2d(cxy, l_max - cxx)
                                                : (cxx >= cyy ? Eigen::Vector2d(1, 0) : Eigen::Vector2d(0, 1));
    dir.normalize();
    o.normal = Eigen::Vector2d(-dir.y(), dir.x());
    o.surface = Surface::kLine;
  } else {
    o.surface = Surface::kBlob;
  }
}

void MatchGrid::BuildMaxLevels() {
  // Levels the search needs: the first h with 2^h >= padding_cells + 1
  // (a window of padding_cells / 2 cells each way).
  int levels = 0;
  while ((1 << levels) < params_.padding_cells + 1) ++levels;
  if (params_.padding_cells <= 0) levels = 0;
  max_levels_.resize(static_cast<std::size_t>(levels));
  const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  const std::size_t w = static_cast<std::size_t>(width_);
  for (int h = 1; h <= levels; ++h) {
    // Block 2k = the four blocks k at (x, y), (x + k, y), (x, y + k), (x + k, y + k).
    const float* src = MaxLevelData(h - 1);
    std::vector<float>& dst = max_levels_[static_cast<std::size_t>(h - 1)];
    dst.resize(n);
    const int k = 1 << (h - 1);
    const std::size_t kx = static_cast<std::size_t>(std::min(k, width_));
    for (int y = 0; y < height_; ++y) {
      const float* __restrict__ a = src + static_cast<std::size_t>(y) * w;
      const float* __restrict__ b = a + (y + k < height_ ? static_cast<std::size_t>(k) * w : 0);  // row y + k, or y
      float* __restrict__ d = dst.data() + static_cast<std::size_t>(y) * w;
      const std::size_t inner = w - kx;  // cells whose right neighbour block is inside
      for (std::size_t x = 0; x < inner; ++x) {
        const float l = a[x] > b[x] ? a[x] : b[x];
        const float r = a[x + kx] > b[x + kx] ? a[x + kx] : b[x + kx];
        d[x] = l > r ? l : r;
      }
      for (std::size_t x = inner; x < w; ++x) d[x] = a[x] > b[x] ? a[x] : b[x];
    }
  }
}

void MatchGrid::Build(const LogOddsGrid& submap, const MatchGridParams& params, const Eigen::AlignedBox2d* region_m) {
  params_ = params;
  resolution_m_ = submap.resolution();
  obstacles_.clear();
  covered_m_.setEmpty();
  Eigen::AlignedBox2i touched = submap.touched_cells();
  if (region_m != nullptr && !touched.isEmpty() && !region_m->isEmpty()) {
    const Eigen::Vector2d lo_c = ((region_m->min() - submap.origin()) / resolution_m_).array().floor();
    const Eigen::Vector2d hi_c = ((region_m->max() - submap.origin()) / resolution_m_).array().floor();
    const Eigen::Vector2d t_lo = touched.min().cast<double>(), t_hi = touched.max().cast<double>();
    const Eigen::Vector2d a = lo_c.cwiseMax(t_lo), b = hi_c.cwiseMin(t_hi);
    touched.setEmpty();
    if ((a.array() <= b.array()).all()) touched = Eigen::AlignedBox2i(a.cast<int>(), b.cast<int>());
  }
  if (touched.isEmpty()) {
    width_ = height_ = 0;
    distance_.clear();
    likelihood_.clear();
    nearest_.clear();
    fitted_.clear();
    max_levels_.clear();
    return;
  }
  const double res = resolution_m_;
  PrepareKernels(res, params);
  const int radius = static_cast<int>(std::floor(params.max_distance_m / res));
  const int border = radius + params.padding_cells;
  const Eigen::Vector2i lo = touched.min();
  const Eigen::Vector2i hi = touched.max();
  width_ = hi.x() - lo.x() + 1 + 2 * border;
  height_ = hi.y() - lo.y() + 1 + 2 * border;
  origin_m_ = submap.origin() + res * (lo - Eigen::Vector2i::Constant(border)).cast<double>();
  covered_m_ = Eigen::AlignedBox2d(submap.origin() + res * lo.cast<double>(),
                                   submap.origin() + res * (hi + Eigen::Vector2i::Ones()).cast<double>());
  const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  distance_.assign(n, static_cast<float>(params.max_distance_m));
  likelihood_.assign(n, 0.0f);
  nearest_.assign(n, -1);
  // 1. Obstacle cells.
  const float l_occupied = static_cast<float>(std::log(params.occupied_prob / (1.0 - params.occupied_prob)));
  const float* log_odds = submap.log_odds().data();
  const std::uint16_t* observations = submap.observations().data();
  obstacle_cells_.clear();
  for (int sy = lo.y(); sy <= hi.y(); ++sy) {
    const std::size_t row = static_cast<std::size_t>(sy) * static_cast<std::size_t>(submap.width());
    for (int sx = lo.x(); sx <= hi.x(); ++sx) {
      const std::size_t s = row + static_cast<std::size_t>(sx);
      if (observations[s] == 0 || !(log_odds[s] > l_occupied)) continue;
      const Eigen::Vector2i c(sx - lo.x() + border, sy - lo.y() + border);
      nearest_[Index(c.x(), c.y())] = static_cast<std::int32_t>(obstacle_cells_.size());
      obstacle_cells_.push_back(c);
    }
  }
  // 2. Local surfaces: fitted on first use (NearestObstacle).
  obstacles_.resize(obstacle_cells_.size());
  fitted_.assign(obstacle_cells_.size(), 0);
  // 3. Distance, likelihood and nearest obstacle.
  for (std::size_t i = 0; i < obstacle_cells_.size(); ++i) {
    const Eigen::Vector2i c = obstacle_cells_[i];
    for (const KernelCell& k : kernel_) {
      const std::size_t m = Index(c.x() + k.dx, c.y() + k.dy);
      if (k.distance < distance_[m]) {  // ties: the earlier obstacle stays
        distance_[m] = k.distance;
        likelihood_[m] = k.likelihood;
        nearest_[m] = static_cast<std::int32_t>(i);
      }
    }
  }
  // 4. Levels of the branch-and-bound search.
  BuildMaxLevels();
}

double MatchGrid::Interpolate(const std::vector<float>& layer, double outside, const Eigen::Vector2d& p_map,
                              Eigen::Vector2d* gradient) const {
  if (gradient != nullptr) gradient->setZero();
  const double inv = 1.0 / resolution_m_;
  const double ux = (p_map.x() - origin_m_.x()) * inv - 0.5;
  const double uy = (p_map.y() - origin_m_.y()) * inv - 0.5;
  if (!(ux >= 0.0 && uy >= 0.0 && ux < width_ - 1 && uy < height_ - 1)) return outside;
  const int ix = static_cast<int>(ux), iy = static_cast<int>(uy);
  const double fx = ux - ix, fy = uy - iy;
  const std::size_t i00 = Index(ix, iy);
  const double v00 = static_cast<double>(layer[i00]);
  const double v10 = static_cast<double>(layer[i00 + 1]);
  const double v01 = static_cast<double>(layer[i00 + static_cast<std::size_t>(width_)]);
  const double v11 = static_cast<double>(layer[i00 + static_cast<std::size_t>(width_) + 1]);
  if (gradient != nullptr) {
    *gradient =
        inv * Eigen::Vector2d((1 - fy) * (v10 - v00) + fy * (v11 - v01), (1 - fx) * (v01 - v00) + fx * (v11 - v10));
  }
  return (1 - fy) * ((1 - fx) * v00 + fx * v10) + fy * ((1 - fx) * v01 + fx * v11);
}

double MatchGrid::Distance(const Eigen::Vector2d& p_map, Eigen::Vector2d* gradient) const {
  return Interpolate(distance_, params_.max_distance_m, p_map, gradient);
}

double MatchGrid::Likelihood(const Eigen::Vector2d& p_map) const {
  return Interpolate(likelihood_, 0.0, p_map, nullptr);
}

const MatchGrid::Obstacle* MatchGrid::NearestObstacle(const Eigen::Vector2d& p_map) const {
  const double inv = 1.0 / resolution_m_;
  const double ux = (p_map.x() - origin_m_.x()) * inv;
  const double uy = (p_map.y() - origin_m_.y()) * inv;
  if (!(ux >= 0.0 && uy >= 0.0 && ux < width_ && uy < height_)) return nullptr;
  const std::int32_t k = nearest_[Index(static_cast<int>(ux), static_cast<int>(uy))];
  if (k < 0) return nullptr;
  const std::size_t i = static_cast<std::size_t>(k);
  if (fitted_[i] == 0) FitSurface(i);
  return &obstacles_[i];
}

}  // namespace locstudio
