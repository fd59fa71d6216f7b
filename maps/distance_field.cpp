#include "maps/distance_field.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace locstudio {

namespace {

// One-dimensional squared Euclidean distance transform of a sampled
// function f (Felzenszwalb & Huttenlocher 2012, Algorithm "DT(f)"): the lower
// envelope of the parabolas rooted at each sample.
void DistanceTransform1D(const double* f, int n, double* d, int* v, double* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    double s;
    while (true) {
      const int p = v[k];
      s = ((f[q] + q * q) - (f[p] + p * p)) / (2.0 * (q - p));
      if (s > z[k] || k == 0) break;
      --k;
    }
    if (s <= z[k]) {  // k == 0 and the new parabola dominates from -inf
      v[0] = q;
      z[0] = -std::numeric_limits<double>::infinity();
      z[1] = std::numeric_limits<double>::infinity();
      continue;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

DistanceField::DistanceField(const OccupancyGrid& grid, double max_distance_m, int occupied_min)
    : width_(grid.width()),
      height_(grid.height()),
      resolution_m_(grid.resolution()),
      inv_resolution_(1.0 / grid.resolution()),
      max_distance_m_(max_distance_m),
      origin_(grid.origin()) {
  const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  dist_.assign(n, static_cast<float>(max_distance_m));
  unknown_.assign(n, 0);
  if (n == 0) return;
  // Squared distances in cells; "infinity" is any value larger than the
  // clamp, which keeps the arithmetic finite.
  const double max_cells = max_distance_m * inv_resolution_ + 2.0;
  const double big = std::min(1e12, max_cells * max_cells + 1.0 + static_cast<double>(width_) * width_ +
                                        static_cast<double>(height_) * height_);
  std::vector<double> sq(n);
  for (int iy = 0; iy < height_; ++iy) {
    for (int ix = 0; ix < width_; ++ix) {
      const std::int8_t c = grid.At(ix, iy);
      sq[Index(ix, iy)] = c >= occupied_min ? 0.0 : big;
      unknown_[Index(ix, iy)] = c < 0 ? 1 : 0;
    }
  }
  const int longest = std::max(width_, height_);
  std::vector<double> f(static_cast<std::size_t>(longest)), d(static_cast<std::size_t>(longest));
  std::vector<double> z(static_cast<std::size_t>(longest) + 1);
  std::vector<int> v(static_cast<std::size_t>(longest));
  // Columns, then rows.
  for (int ix = 0; ix < width_; ++ix) {
    for (int iy = 0; iy < height_; ++iy) f[static_cast<std::size_t>(iy)] = sq[Index(ix, iy)];
    DistanceTransform1D(f.data(), height_, d.data(), v.data(), z.data());
    for (int iy = 0; iy < height_; ++iy) sq[Index(ix, iy)] = d[static_cast<std::size_t>(iy)];
  }
  for (int iy = 0; iy < height_; ++iy) {
    const double* row = &sq[Index(0, iy)];
    DistanceTransform1D(row, width_, d.data(), v.data(), z.data());
    for (int ix = 0; ix < width_; ++ix) {
      const double meters = std::sqrt(d[static_cast<std::size_t>(ix)]) * resolution_m_;
      dist_[Index(ix, iy)] = static_cast<float>(std::min(meters, max_distance_m));
    }
  }
}

float DistanceField::At(const Eigen::Vector2d& p_map) const {
  const Eigen::Vector2d g = origin_.Inverse() * p_map;
  return AtGrid(g.x(), g.y());
}

}  // namespace locstudio
