#pragma once
// INTERNAL to engine/render: CPU-side geometry for one pass (no GL).
// Filled triangles carry their colour per vertex; lines are stored as
// segments that the line shader widens in screen space to `width_px`.

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/render/render_scene.h"

namespace locstudio {

struct TriVertex {
  float x, y, z;
  float r, g, b, a;
};

// Six of these per segment (two triangles); see kLineVertexShader.
struct LineVertex {
  float ax, ay, az;
  float bx, by, bz;
  float side, end, width_px;
  float r, g, b, a;
};

struct TextItem {
  std::string text;
  Eigen::Vector2f top_left = Eigen::Vector2f::Zero();  // pixel coordinates of the line box
  float px = 13.0f;
  Rgba color;
};

class DrawList {
 public:
  void Triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, const Rgba& color);
  void Quad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, const Eigen::Vector3d& d,
            const Rgba& color);
  // Axis-aligned rectangle on the z = 0 plane.
  void Rect(double x0, double y0, double x1, double y1, const Rgba& color);
  void Disc(const Eigen::Vector3d& center, double radius, const Rgba& color, int segments = 20);
  void Line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, float width_px, const Rgba& color);
  // Skips non-finite points (the line breaks there). Points closer than
  // `min_step` (map units) to the last kept one are dropped, except the
  // last: at a pixel's size that keeps the look and bounds the segment count
  // by the line's length in pixels.
  void Polyline(const std::vector<Eigen::Vector2d>& points, double z, float width_px, const Rgba& color,
                double min_step = 0.0);
  void Circle(const Eigen::Vector3d& center, double radius, float width_px, const Rgba& color, int segments = 32);

  void Clear();

  // Draw order: runs of triangles and of lines, in the order they were
  // added (so a marker added after a line covers it).
  struct Batch {
    bool lines = false;
    std::size_t first = 0;  // index into tris or lines
    std::size_t count = 0;
  };

  std::vector<TriVertex> tris;
  std::vector<LineVertex> lines;
  std::vector<Batch> batches;
  std::vector<TextItem> texts;

 private:
  void Extend(bool is_line, std::size_t vertices);
};

}  // namespace locstudio
