#include "engine/render/overlay_placement.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/render/view.h"

namespace locstudio {
namespace {

constexpr int kCell = 8;             // pixels per cost cell
constexpr double kGtWeight = 100.0;  // a GT point, its label or its error vector
constexpr double kTrajectoryWeight = 10.0;
constexpr double kMarkerWeight = 1.0;  // particles, keyframes, people
constexpr double kBlocked = 1e12;      // over a box already placed, or off the image

bool Overlaps(const PixelBox& a, const PixelBox& b) {
  return a.min().x() < b.max().x() && b.min().x() < a.max().x() && a.min().y() < b.max().y() &&
         b.min().y() < a.max().y();
}

// Liang-Barsky: clips a -> b to [0, w] x [0, h]; false when nothing is left.
bool Clip(Eigen::Vector2d* a, Eigen::Vector2d* b, double w, double h) {
  const Eigen::Vector2d d = *b - *a;
  double t0 = 0.0, t1 = 1.0;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a->x(), w - a->x(), a->y(), h - a->y()};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  const Eigen::Vector2d a0 = *a;
  *a = a0 + t0 * d;
  *b = a0 + t1 * d;
  return true;
}

}  // namespace

OverlayPlacement::OverlayPlacement(const RenderScene& scene, const Eigen::Matrix4d& view_projection, double z,
                                   int width_px, int height_px, const std::vector<PixelBox>& label_boxes)
    : width_px_(std::max(1, width_px)),
      height_px_(std::max(1, height_px)),
      cols_((width_px_ + kCell - 1) / kCell),
      rows_((height_px_ + kCell - 1) / kCell),
      cost_(static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_), 0.0) {
  const auto pixel = [&](const Eigen::Vector2d& p) {
    return p.allFinite() ? ProjectToPixel(view_projection, Eigen::Vector3d(p.x(), p.y(), z), width_px_, height_px_)
                         : std::nullopt;
  };
  for (const auto& t : scene.trajectories) {
    std::optional<Eigen::Vector2d> last;
    for (const auto& p : t.points) {
      const auto q = pixel(p);
      if (q && last) AddSegment(*last, *q, kTrajectoryWeight);
      last = q;
    }
  }
  for (const auto& g : scene.gt_points) {
    const auto q = pixel(g.gt);
    if (!q) continue;
    AddBox(PixelBox(*q - Eigen::Vector2d(8, 8), *q + Eigen::Vector2d(8, 8)), kGtWeight);
    if (g.estimate) {
      if (const auto e = pixel(*g.estimate)) AddSegment(*q, *e, kGtWeight);
    }
  }
  for (const PixelBox& b : label_boxes) AddBox(b, kGtWeight);
  for (const auto& p : scene.particles) {
    if (const auto q = pixel(p.pose.translation())) AddPoint(*q, kMarkerWeight);
  }
  for (const auto& k : scene.keyframes) {
    if (const auto q = pixel(k.translation())) AddPoint(*q, kMarkerWeight);
  }
  for (const auto& p : scene.people) {
    if (const auto q = pixel(p.center)) AddPoint(*q, kMarkerWeight);
  }
}

void OverlayPlacement::AddPoint(const Eigen::Vector2d& p, double weight) {
  if (!(p.x() >= 0.0 && p.y() >= 0.0 && p.x() < width_px_ && p.y() < height_px_)) return;
  cost_[static_cast<std::size_t>(static_cast<int>(p.y()) / kCell * cols_ + static_cast<int>(p.x()) / kCell)] += weight;
}

void OverlayPlacement::AddBox(const PixelBox& b, double weight) {
  const int c0 = std::max(0, static_cast<int>(std::floor(b.min().x() / kCell)));
  const int c1 = std::min(cols_ - 1, static_cast<int>(std::floor(b.max().x() / kCell)));
  const int r0 = std::max(0, static_cast<int>(std::floor(b.min().y() / kCell)));
  const int r1 = std::min(rows_ - 1, static_cast<int>(std::floor(b.max().y() / kCell)));
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) cost_[static_cast<std::size_t>(r * cols_ + c)] += weight;
  }
}

void OverlayPlacement::AddSegment(Eigen::Vector2d a, Eigen::Vector2d b, double weight) {
  if (!Clip(&a, &b, width_px_ - 1e-6, height_px_ - 1e-6)) return;
  // Samples at most half a cell apart, each cell counted once per segment.
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.5 * kCell))));
  int last = -1;
  for (int i = 0; i <= n; ++i) {
    const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(i) / n);
    const int cell = static_cast<int>(p.y()) / kCell * cols_ + static_cast<int>(p.x()) / kCell;
    if (cell == last) continue;
    last = cell;
    AddPoint(p, weight);
  }
}

double OverlayPlacement::Cost(const PixelBox& box) const {
  const int c0 = std::max(0, static_cast<int>(std::floor(box.min().x() / kCell)));
  const int c1 = std::min(cols_ - 1, static_cast<int>(std::ceil(box.max().x() / kCell)) - 1);
  const int r0 = std::max(0, static_cast<int>(std::floor(box.min().y() / kCell)));
  const int r1 = std::min(rows_ - 1, static_cast<int>(std::ceil(box.max().y() / kCell)) - 1);
  double sum = 0.0;
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) sum += cost_[static_cast<std::size_t>(r * cols_ + c)];
  }
  return sum;
}

PixelBox OverlayPlacement::Place(const Eigen::Vector2d& size, const std::vector<Corner>& preference, double margin_px) {
  const auto blocked = [&](const PixelBox& b) {
    if (b.min().y() < 0.0 || b.max().y() > height_px_) return true;
    return std::any_of(taken_.begin(), taken_.end(), [&](const PixelBox& t) { return Overlaps(b, t); });
  };
  PixelBox best;
  double best_cost = std::numeric_limits<double>::infinity();
  for (Corner corner : preference) {
    const bool left = corner == Corner::kTopLeft || corner == Corner::kBottomLeft;
    const bool top = corner == Corner::kTopLeft || corner == Corner::kTopRight;
    const double x = left ? margin_px : width_px_ - margin_px - size.x();
    double y = top ? margin_px : height_px_ - margin_px - size.y();
    PixelBox box(Eigen::Vector2d(x, y), Eigen::Vector2d(x, y) + size);
    // A box already placed in this corner (the title at the top): beside it, below or above it.
    for (const PixelBox& t : taken_) {
      if (!Overlaps(box, t)) continue;
      y = top ? std::max(y, t.max().y() + 6.0) : std::min(y, t.min().y() - 6.0 - size.y());
      box = PixelBox(Eigen::Vector2d(x, y), Eigen::Vector2d(x, y) + size);
    }
    const double cost = Cost(box) + (blocked(box) ? kBlocked : 0.0);
    if (cost < best_cost) {
      best_cost = cost;
      best = box;
    }
  }
  taken_.push_back(best);
  return best;
}

}  // namespace locstudio
