#include "engine/scanmatch/correlative_scan_matcher.h"

#include <algorithm>
#include <cmath>

#include "engine/core/check.h"

namespace locstudio {

const FieldTable<CorrelativeSearchParams>& CorrelativeSearchParams::Fields() {
  using C = CorrelativeSearchParams;
  static const auto table =
      FieldTable<C>()
          .Double("linear_window", &C::linear_window_m, "m", 0.0, 5.0, "correlative search +- in x and y")
          .Double("angular_window", &C::angular_window_rad, "rad", 0.0, 3.14, "correlative search +- in heading")
          .Double("angular_step", &C::angular_step_rad, "rad", 0.0, 0.5,
                  "heading step of the search (0 = one cell at the 90th-percentile range)")
          .Double("translation_cost_weight", &C::translation_cost_weight, "1/m", 0.0, 100.0,
                  "search penalty on distance from the prediction")
          .Double("rotation_cost_weight", &C::rotation_cost_weight, "1/rad", 0.0, 100.0,
                  "search penalty on rotation from the prediction");
  return table;
}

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

CorrelativeRotations CorrelativeSearchRotations(const std::vector<Eigen::Vector2d>& points_base,
                                                const CorrelativeSearchParams& params, double resolution_m,
                                                std::vector<double>* ranges) {
  ranges->clear();
  for (const auto& p : points_base) ranges->push_back(p.norm());
  double step = params.angular_step_rad > 0 ? params.angular_step_rad : AutoAngularStep(*ranges, resolution_m);
  step = std::clamp(step, 1e-4, std::max(1e-4, params.angular_window_rad));
  const int na = std::min(1000, static_cast<int>(std::ceil(params.angular_window_rad / step - 1e-9)));
  return {step, na};
}

int CorrelativeWindowCells(const CorrelativeSearchParams& params, double resolution_m) {
  return static_cast<int>(std::ceil(params.linear_window_m / resolution_m - 1e-9));
}

double CorrelativeScanMatcher::NodeScore(const MatchGrid& grid, const Rotation& rot, int level, int dx0,
                                         int dy0) const {
  const float* L = grid.MaxLevelData(level) + (dy0 * width_ + dx0);
  float sum = 0.0f;
  for (std::size_t i = rot.begin; i < rot.end; ++i) sum += L[cells_[i]];
  return static_cast<double>(sum) * inv_n_;
}

void CorrelativeScanMatcher::Descend(const MatchGrid& grid, const Rotation& rot, int rotation, int level, int dx0,
                                     int dy0, const Pose2& predicted, const CorrelativeSearchParams& params,
                                     CorrelativeMatch* best) {
  const double res = resolution_;
  if (level == 0) {  // one candidate, scored as the exhaustive search does
    ++best->candidates;
    const double score = NodeScore(grid, rot, 0, dx0, dy0);
    const double cost = std::hypot(dx0, dy0) * res * params.translation_cost_weight + rot.rot_cost;
    const double weighted = score * std::exp(-cost * cost);
    if (weighted > best->weighted_score) {
      best->weighted_score = weighted;
      best->score = score;
      best->T_map_base = Pose2(predicted.x() + dx0 * res, predicted.y() + dy0 * res, predicted.yaw() + rot.dtheta);
    }
    return;
  }
  // The four half-size blocks inside the window, best bound first.
  const int half = 1 << (level - 1);
  Node children[4];
  int count = 0;
  for (int cy = 0; cy < 2; ++cy) {
    for (int cx = 0; cx < 2; ++cx) {
      const int x0 = dx0 + cx * half, y0 = dy0 + cy * half;
      if (x0 > window_ || y0 > window_) continue;
      children[count++] = {rotation, x0, y0, NodeBound(grid, rot, level - 1, x0, y0, params)};
    }
  }
  for (int i = 1; i < count; ++i) {  // insertion sort: stable, no allocation
    for (int j = i; j > 0 && children[j].bound > children[j - 1].bound; --j) std::swap(children[j], children[j - 1]);
  }
  for (int i = 0; i < count; ++i) {
    if (!(children[i].bound > best->weighted_score)) break;  // nor can the rest
    Descend(grid, rot, rotation, level - 1, children[i].dx0, children[i].dy0, predicted, params, best);
  }
}

double CorrelativeScanMatcher::NodeBound(const MatchGrid& grid, const Rotation& rot, int level, int dx0, int dy0,
                                         const CorrelativeSearchParams& params) const {
  // Largest delta cost weight in the block: at its cell nearest the prediction.
  const int size = 1 << level;
  const int nx = std::clamp(0, dx0, std::min(dx0 + size - 1, window_));
  const int ny = std::clamp(0, dy0, std::min(dy0 + size - 1, window_));
  const double cost = std::hypot(nx, ny) * resolution_ * params.translation_cost_weight + rot.rot_cost;
  return NodeScore(grid, rot, level, dx0, dy0) * std::exp(-cost * cost);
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
  int top = 0;  // level whose one block covers the window [-w, w]
  while ((1 << top) < 2 * w + 1) ++top;
  LS_CHECK(grid.max_level() >= top) << "MatchGrid has too few search levels";
  const CorrelativeRotations rotations = CorrelativeSearchRotations(points_base, params, res, &ranges_);
  const double step = rotations.step;
  const int na = rotations.count;
  const int width = grid.width(), height = grid.height();
  window_ = w;
  width_ = width;
  resolution_ = res;
  inv_n_ = 1.0 / static_cast<double>(points_base.size());
  const double inv = 1.0 / res;
  const Eigen::Vector2d t0 = (predicted.translation() - grid.origin()) * inv;
  // Points at each rotation, in cells; those whose window could leave the
  // valid interior contribute 0 (the border is empty, see MatchGrid).
  cells_.clear();
  rotations_.clear();
  nodes_.clear();
  for (int ka = -na; ka <= na; ++ka) {
    Rotation rot;
    rot.dtheta = ka * step;
    rot.rot_cost = std::abs(rot.dtheta) * params.rotation_cost_weight;
    rot.begin = cells_.size();
    const double c = std::cos(predicted.yaw() + rot.dtheta), s = std::sin(predicted.yaw() + rot.dtheta);
    for (const Eigen::Vector2d& p : points_base) {
      const double ux = t0.x() + (c * p.x() - s * p.y()) * inv;
      const double uy = t0.y() + (s * p.x() + c * p.y()) * inv;
      if (!(ux >= w && uy >= w && ux < width - w && uy < height - w)) continue;
      cells_.push_back(static_cast<int>(uy) * width + static_cast<int>(ux));
    }
    rot.end = cells_.size();
    rotations_.push_back(rot);
  }
  // Branch and bound: the rotations' whole windows, best bound first (ties:
  // in rotation order); a block is opened only while its bound beats the
  // best candidate so far.
  for (std::size_t r = 0; r < rotations_.size(); ++r) {
    const int ri = static_cast<int>(r);
    nodes_.push_back({ri, -w, -w, NodeBound(grid, rotations_[r], top, -w, -w, params)});
  }
  std::sort(nodes_.begin(), nodes_.end(), [](const Node& a, const Node& b) {
    return a.bound > b.bound || (a.bound == b.bound && a.rotation < b.rotation);
  });
  for (const Node& node : nodes_) {
    if (!(node.bound > best.weighted_score)) break;
    const Rotation& rot = rotations_[static_cast<std::size_t>(node.rotation)];
    Descend(grid, rot, node.rotation, top, node.dx0, node.dy0, predicted, params, &best);
  }
  return best;
}

}  // namespace locstudio
