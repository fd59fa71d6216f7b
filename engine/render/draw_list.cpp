#include "engine/render/draw_list.h"

#include <cmath>

namespace locstudio {
namespace {

TriVertex V(const Eigen::Vector3d& p, const Rgba& c) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()), c.r, c.g, c.b, c.a};
}

}  // namespace

void DrawList::Clear() {
  tris.clear();
  lines.clear();
  batches.clear();
  texts.clear();
}

void DrawList::Extend(bool is_line, std::size_t vertices) {
  if (batches.empty() || batches.back().lines != is_line) {
    batches.push_back({is_line, is_line ? lines.size() - vertices : tris.size() - vertices, 0});
  }
  batches.back().count += vertices;
}

void DrawList::Triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                        const Rgba& color) {
  tris.push_back(V(a, color));
  tris.push_back(V(b, color));
  tris.push_back(V(c, color));
  Extend(false, 3);
}

void DrawList::Quad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                    const Eigen::Vector3d& d, const Rgba& color) {
  Triangle(a, b, c, color);
  Triangle(a, c, d, color);
}

void DrawList::Rect(double x0, double y0, double x1, double y1, const Rgba& color) {
  Quad({x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}, color);
}

void DrawList::Disc(const Eigen::Vector3d& center, double radius, const Rgba& color, int segments) {
  for (int i = 0; i < segments; ++i) {
    const double a0 = 2.0 * M_PI * i / segments;
    const double a1 = 2.0 * M_PI * (i + 1) / segments;
    Triangle(center, center + radius * Eigen::Vector3d(std::cos(a0), std::sin(a0), 0),
             center + radius * Eigen::Vector3d(std::cos(a1), std::sin(a1), 0), color);
  }
}

void DrawList::Line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, float width_px, const Rgba& color) {
  const float ax = static_cast<float>(a.x()), ay = static_cast<float>(a.y()), az = static_cast<float>(a.z());
  const float bx = static_cast<float>(b.x()), by = static_cast<float>(b.y()), bz = static_cast<float>(b.z());
  auto add = [&](float side, float end) {
    lines.push_back({ax, ay, az, bx, by, bz, side, end, width_px, color.r, color.g, color.b, color.a});
  };
  add(-1, 0);
  add(1, 0);
  add(1, 1);
  add(-1, 0);
  add(1, 1);
  add(-1, 1);
  Extend(true, 6);
}

void DrawList::Polyline(const std::vector<Eigen::Vector2d>& points, double z, float width_px, const Rgba& color,
                        double min_step) {
  const double min_step2 = min_step * min_step;
  const Eigen::Vector2d* kept = nullptr;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d& q = points[i];
    if (!q.allFinite()) {
      kept = nullptr;
      continue;
    }
    if (kept == nullptr) {
      kept = &q;
      continue;
    }
    const bool last = i + 1 == points.size() || !points[i + 1].allFinite();
    if (!last && (q - *kept).squaredNorm() < min_step2) continue;
    Line({kept->x(), kept->y(), z}, {q.x(), q.y(), z}, width_px, color);
    kept = &q;
  }
}

void DrawList::Circle(const Eigen::Vector3d& center, double radius, float width_px, const Rgba& color, int segments) {
  for (int i = 0; i < segments; ++i) {
    const double a0 = 2.0 * M_PI * i / segments;
    const double a1 = 2.0 * M_PI * (i + 1) / segments;
    Line(center + radius * Eigen::Vector3d(std::cos(a0), std::sin(a0), 0),
         center + radius * Eigen::Vector3d(std::cos(a1), std::sin(a1), 0), width_px, color);
  }
}

}  // namespace locstudio
