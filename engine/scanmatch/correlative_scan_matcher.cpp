#include "engine/scanmatch/correlative_scan_matcher.h"

#include <algorithm>
#include <cmath>

#include "engine/core/check.h"

namespace locstudio {

namespace {

// Rotation step that moves the point at `range` by about one cell
// (Cartographer: acos(1 - res^2 / (2 r^2))).
double AutoAngularStep(std::vector<double>& ranges, double resolution_m) {
  if (ranges.empty()) return 0.01;
  const auto k = static_cast<std::ptrdiff_t>(0.9 * static_cast<double>(ranges.size() - 1));
  std::nth_element(ranges.begin(), ranges.begin() + k, ranges.end());
  const double r = std::max(ranges[static_cast<std::size_t>(k)], 2.0 * resolution_m);
  return std::acos(1.0 - resolution_m * resolution_m / (2.0 * r * r));
}

}  // namespace

int CorrelativeWindowCells(const CorrelativeSearchParams& params, double resolution_m) {
  return static_cast<int>(std::ceil(params.linear_window_m / resolution_m - 1e-9));
}

CorrelativeMatch CorrelativeScanMatcher::Match(const MatchGrid& grid, const std::vector<Eigen::Vector2d>& points_base,
                                               const Pose2& predicted, const CorrelativeSearchParams& params) {
  CorrelativeMatch best;
  best.T_map_base = predicted;
  best.weighted_score = -1.0;
  if (grid.empty() || points_base.empty()) return best;
  const double res = grid.resolution();
  const int w = CorrelativeWindowCells(params, res);
  LS_CHECK(grid.params().padding_cells >= 2 * w) << "MatchGrid padding too small for the search window";
  ranges_.clear();
  for (const auto& p : points_base) ranges_.push_back(p.norm());
  double step = params.angular_step_rad > 0 ? params.angular_step_rad : AutoAngularStep(ranges_, res);
  step = std::clamp(step, 1e-4, std::max(1e-4, params.angular_window_rad));
  const int na = std::min(1000, static_cast<int>(std::ceil(params.angular_window_rad / step - 1e-9)));
  const int width = grid.width(), height = grid.height();
  const double inv = 1.0 / res;
  const Eigen::Vector2d t0 = (predicted.translation() - grid.origin()) * inv;
  const float* L = grid.likelihood_data();
  const double inv_n = 1.0 / static_cast<double>(points_base.size());
  for (int ka = -na; ka <= na; ++ka) {
    const double dtheta = ka * step;
    const double c = std::cos(predicted.yaw() + dtheta), s = std::sin(predicted.yaw() + dtheta);
    // Points at this rotation, in cells; those whose window could leave the
    // valid interior contribute 0 (the border is empty, see MatchGrid).
    cells_.clear();
    for (const Eigen::Vector2d& p : points_base) {
      const double ux = t0.x() + (c * p.x() - s * p.y()) * inv;
      const double uy = t0.y() + (s * p.x() + c * p.y()) * inv;
      if (!(ux >= w && uy >= w && ux < width - w && uy < height - w)) continue;
      cells_.push_back(static_cast<int>(uy) * width + static_cast<int>(ux));
    }
    const double rot_cost = std::abs(dtheta) * params.rotation_cost_weight;
    for (int dy = -w; dy <= w; ++dy) {
      for (int dx = -w; dx <= w; ++dx) {
        const int offset = dy * width + dx;
        float sum = 0.0f;
        for (const int cell : cells_) sum += L[cell + offset];
        ++best.candidates;
        const double score = static_cast<double>(sum) * inv_n;
        const double cost = std::hypot(dx, dy) * res * params.translation_cost_weight + rot_cost;
        const double weighted = score * std::exp(-cost * cost);
        if (weighted > best.weighted_score) {
          best.weighted_score = weighted;
          best.score = score;
          best.T_map_base = Pose2(predicted.x() + dx * res, predicted.y() + dy * res, predicted.yaw() + dtheta);
        }
      }
    }
  }
  return best;
}

}  // namespace locstudio
