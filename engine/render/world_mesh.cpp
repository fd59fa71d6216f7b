#include "engine/render/world_mesh.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

namespace locstudio {

namespace {

constexpr std::size_t kMaxWalls = 1000000;
constexpr int kAtlasWidth = 4096;
constexpr int kMaxAtlasHeight = 8192;
constexpr int kPad = 4;  // texels replicated around each chunk (filtering and mip levels)
constexpr double kMinTexelsPerM = 8.0;

struct Rgb {
  float r, g, b;
};

// A rectangle in wall coordinates: s along the wall from its start, h above the floor.
struct PaintRect {
  double s0, h0, s1, h1;
  Rgb c;
};

// A piece of a textured wall that has its own box in the atlas.
struct Chunk {
  std::size_t wall = 0;
  double s0 = 0.0, s1 = 0.0;
  int x0 = 0, y0 = 0, w = 0;  // inner box (without the padding)
};

bool Near(const Eigen::Vector2d& p, const Eigen::Vector2d& q) { return (p - q).norm() <= 1e-9; }

std::mt19937_64 WallRng(std::uint64_t seed, std::size_t wall) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(wall), 0x9e3779b9u};
  return std::mt19937_64(seq);
}

double U(std::mt19937_64& rng, double lo, double hi) {
  // Explicit, portable mapping (std::uniform_real_distribution is not
  // specified bit for bit across standard libraries).
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

Rgb RandomColor(std::mt19937_64& rng) {
  return {static_cast<float>(U(rng, 0.0, 1.0)), static_cast<float>(U(rng, 0.0, 1.0)),
          static_cast<float>(U(rng, 0.0, 1.0))};
}

Rgb Dark(std::mt19937_64& rng) {
  return {static_cast<float>(U(rng, 0.0, 0.25)), static_cast<float>(U(rng, 0.0, 0.25)),
          static_cast<float>(U(rng, 0.0, 0.3))};
}

// Posters along one wall: checkerboards, random rectangles and text-like
// rows of blobs, on a painted background with a dark skirting board.
std::vector<PaintRect> WallPaint(std::uint64_t seed, std::size_t index, double length, double height) {
  std::mt19937_64 rng = WallRng(seed, index);
  std::vector<PaintRect> rects;
  const float tint = static_cast<float>(U(rng, -0.06, 0.06));
  rects.push_back({0, 0, length, height, {0.80f + tint, 0.78f, 0.72f - tint}});
  rects.push_back({0, 0, length, 0.08, {0.22f, 0.20f, 0.18f}});
  double s = U(rng, 0.1, 0.8);
  while (true) {
    const double w = U(rng, 0.5, 1.3);
    if (s + w > length - 0.05) break;
    const double h0 = U(rng, 0.6, 1.1);
    const double h1 = std::min(h0 + U(rng, 0.5, 1.0), height - 0.15);
    if (h1 - h0 < 0.2) break;
    const int type = static_cast<int>(rng() % 3);
    rects.push_back({s - 0.02, h0 - 0.02, s + w + 0.02, h1 + 0.02, Dark(rng)});  // frame
    if (type == 0) {                                                             // checkerboard
      const double cell = U(rng, 0.04, 0.12);
      const Rgb a = RandomColor(rng), b = Dark(rng);
      int row = 0;
      for (double y = h0; y < h1; y += cell, ++row) {
        int col = 0;
        for (double x = s; x < s + w; x += cell, ++col) {
          rects.push_back({x, y, std::min(x + cell, s + w), std::min(y + cell, h1), (row + col) % 2 ? a : b});
        }
      }
    } else if (type == 1) {  // random rectangles
      rects.push_back({s, h0, s + w, h1, RandomColor(rng)});
      const int n = 25 + static_cast<int>(rng() % 30);
      for (int k = 0; k < n; ++k) {
        const double rw = U(rng, 0.03, 0.25), rh = U(rng, 0.03, 0.25);
        const double x = U(rng, s, s + w - rw), y = U(rng, h0, h1 - rh);
        if (rw < w && rh < h1 - h0) rects.push_back({x, y, x + rw, y + rh, RandomColor(rng)});
      }
    } else {  // text-like: rows of dark "words" on white
      rects.push_back({s, h0, s + w, h1, {0.95f, 0.95f, 0.93f}});
      const double line = U(rng, 0.035, 0.07);
      const Rgb ink = Dark(rng);
      for (double y = h1 - 1.5 * line; y > h0 + 0.5 * line; y -= line) {
        double x = s + 0.04;
        while (true) {
          const double ww = U(rng, 0.02, 0.14);
          if (x + ww > s + w - 0.04) break;
          rects.push_back({x, y, x + ww, y + 0.6 * line, ink});
          x += ww + U(rng, 0.012, 0.03);
        }
      }
    }
    s += w + U(rng, 0.3, 1.4);
  }
  return rects;
}

std::uint8_t ToByte(float v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); }

// Paints `rects` (wall coordinates) into the chunk's inner box, then
// replicates its edge texels into the padding.
void PaintChunk(const Chunk& c, const std::vector<PaintRect>& rects, double tpm, int row_h, Image* atlas) {
  const int inner_h = row_h - 2 * kPad;
  auto px = [&](int x, int y) {
    return atlas->data.data() +
           (static_cast<std::size_t>(y) * static_cast<std::size_t>(atlas->width) + static_cast<std::size_t>(x)) * 3;
  };
  for (const PaintRect& r : rects) {
    if (r.s1 <= c.s0 || r.s0 >= c.s1) continue;
    // Texel i covers s = s0 + (i + 0.5) / tpm: painted when r.s0 <= s < r.s1.
    const int i0 = std::max(0, static_cast<int>(std::ceil((r.s0 - c.s0) * tpm - 0.5)));
    const int i1 = std::min(c.w, static_cast<int>(std::ceil((r.s1 - c.s0) * tpm - 0.5)));
    const int j0 = std::max(0, static_cast<int>(std::ceil(r.h0 * tpm - 0.5)));
    const int j1 = std::min(inner_h, static_cast<int>(std::ceil(r.h1 * tpm - 0.5)));
    const std::uint8_t rgb[3] = {ToByte(r.c.r), ToByte(r.c.g), ToByte(r.c.b)};
    for (int j = j0; j < j1; ++j) {
      std::uint8_t* p = px(c.x0 + i0, c.y0 + j);
      for (int i = i0; i < i1; ++i, p += 3) std::copy(rgb, rgb + 3, p);
    }
  }
  for (int j = 0; j < inner_h; ++j) {
    for (int k = 1; k <= kPad; ++k) {
      std::copy(px(c.x0, c.y0 + j), px(c.x0, c.y0 + j) + 3, px(c.x0 - k, c.y0 + j));
      std::copy(px(c.x0 + c.w - 1, c.y0 + j), px(c.x0 + c.w - 1, c.y0 + j) + 3, px(c.x0 + c.w - 1 + k, c.y0 + j));
    }
  }
  const std::size_t span = static_cast<std::size_t>(c.w + 2 * kPad) * 3;
  for (int k = 1; k <= kPad; ++k) {
    std::copy(px(c.x0 - kPad, c.y0), px(c.x0 - kPad, c.y0) + span, px(c.x0 - kPad, c.y0 - k));
    std::copy(px(c.x0 - kPad, c.y0 + inner_h - 1), px(c.x0 - kPad, c.y0 + inner_h - 1) + span,
              px(c.x0 - kPad, c.y0 + inner_h - 1 + k));
  }
}

// Shelf packing of the textured walls' chunks; false if it needs more than
// kMaxAtlasHeight rows of texels.
bool Layout(const std::vector<MeshWall>& walls, double tpm, int row_h, std::vector<Chunk>* chunks, int* rows) {
  chunks->clear();
  const double max_len = (kAtlasWidth - 2 * kPad - 1) / tpm;
  int x = 0, row = 0;
  for (std::size_t i = 0; i < walls.size(); ++i) {
    if (walls[i].look != WallLook::kTextured) continue;
    const double len = (walls[i].b - walls[i].a).norm();
    const int pieces = std::max(1, static_cast<int>(std::ceil(len / max_len)));
    for (int k = 0; k < pieces; ++k) {
      Chunk c;
      c.wall = i;
      c.s0 = len * k / pieces;
      c.s1 = len * (k + 1) / pieces;
      c.w = std::max(1, static_cast<int>(std::ceil((c.s1 - c.s0) * tpm)));
      if (x + c.w + 2 * kPad > kAtlasWidth) {
        x = 0;
        ++row;
      }
      if ((row + 1) * row_h > kMaxAtlasHeight) return false;
      c.x0 = x + kPad;
      c.y0 = row * row_h + kPad;
      x += c.w + 2 * kPad;
      chunks->push_back(c);
    }
  }
  *rows = chunks->empty() ? 0 : row + 1;
  return true;
}

void AddQuad(const Eigen::Vector2d& a, const Eigen::Vector2d& b, float z0, float z1, const float uv[4], const Rgb& c,
             float material, std::vector<MeshVertex>* out) {
  const auto f = [](double v) { return static_cast<float>(v); };
  const MeshVertex v00{f(a.x()), f(a.y()), z0, uv[0], uv[1], c.r, c.g, c.b, material};
  const MeshVertex v10{f(b.x()), f(b.y()), z0, uv[2], uv[1], c.r, c.g, c.b, material};
  const MeshVertex v11{f(b.x()), f(b.y()), z1, uv[2], uv[3], c.r, c.g, c.b, material};
  const MeshVertex v01{f(a.x()), f(a.y()), z1, uv[0], uv[3], c.r, c.g, c.b, material};
  out->insert(out->end(), {v00, v10, v11, v00, v11, v01});
}

void AddHorizontal(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, float z, const Rgb& c,
                   std::vector<MeshVertex>* out) {
  const auto f = [](double v) { return static_cast<float>(v); };
  const MeshVertex a{f(lo.x()), f(lo.y()), z, 0, 0, c.r, c.g, c.b, 1.0f};
  const MeshVertex b{f(hi.x()), f(lo.y()), z, 0, 0, c.r, c.g, c.b, 1.0f};
  const MeshVertex d{f(hi.x()), f(hi.y()), z, 0, 0, c.r, c.g, c.b, 1.0f};
  const MeshVertex e{f(lo.x()), f(hi.y()), z, 0, 0, c.r, c.g, c.b, 1.0f};
  out->insert(out->end(), {a, b, d, a, d, e});
}

}  // namespace

std::vector<MeshWall> MergeCollinearWalls(const std::vector<MeshWall>& walls) {
  std::vector<MeshWall> out;
  for (const MeshWall& w : walls) {
    if (Near(w.a, w.b)) continue;
    if (!out.empty()) {
      MeshWall& last = out.back();
      const Eigen::Vector2d d0 = last.b - last.a, d1 = w.b - w.a;
      const double cross = d0.x() * d1.y() - d0.y() * d1.x();
      if (last.look == w.look && Near(last.b, w.a) && d0.dot(d1) > 0.0 &&
          std::abs(cross) <= 1e-9 * d0.norm() * d1.norm()) {
        last.b = w.b;
        continue;
      }
    }
    out.push_back(w);
  }
  return out;
}

std::vector<MeshWall> GridWallSegments(const OccupancyGrid& grid, WallLook look, int occupied_min) {
  std::vector<MeshWall> out;
  const int w = grid.width(), h = grid.height();
  const double res = grid.resolution();
  const auto occ = [&](int x, int y) { return grid.InBounds(x, y) && grid.At(x, y) >= occupied_min; };
  const auto world = [&](int x, int y) { return grid.origin() * Eigen::Vector2d(x * res, y * res); };
  for (int y = 0; y <= h; ++y) {  // edges between rows y - 1 and y
    int start = -1;
    for (int x = 0; x <= w; ++x) {
      const bool edge = x < w && occ(x, y - 1) != occ(x, y);
      if (edge && start < 0) start = x;
      if (!edge && start >= 0) {
        out.push_back({world(start, y), world(x, y), look});
        start = -1;
      }
    }
  }
  for (int x = 0; x <= w; ++x) {  // edges between columns x - 1 and x
    int start = -1;
    for (int y = 0; y <= h; ++y) {
      const bool edge = y < h && occ(x - 1, y) != occ(x, y);
      if (edge && start < 0) start = y;
      if (!edge && start >= 0) {
        out.push_back({world(x, start), world(x, y), look});
        start = -1;
      }
    }
  }
  return out;
}

Expected<WorldMesh> WorldMesh::FromGrid(const OccupancyGrid& grid, WallLook look, const WorldMeshOptions& options,
                                        int occupied_min) {
  if (grid.empty()) return InvalidArgument("world mesh: the grid is empty");
  return FromWalls(GridWallSegments(grid, look, occupied_min), options);
}

Expected<WorldMesh> WorldMesh::FromWalls(std::vector<MeshWall> walls, const WorldMeshOptions& options) {
  if (walls.empty()) return InvalidArgument("world mesh: no walls");
  if (walls.size() > kMaxWalls) return InvalidArgument("world mesh: more than 1e6 wall pieces");
  if (!(options.wall_height_m > 0.0 && options.wall_height_m <= 100.0) ||
      !(options.texels_per_m >= kMinTexelsPerM && options.texels_per_m <= 1000.0)) {
    return InvalidArgument("world mesh: wall height must be in (0, 100] m and texels per metre in [8, 1000]");
  }
  for (const auto& wall : walls) {
    if (!wall.a.allFinite() || !wall.b.allFinite()) return InvalidArgument("world mesh: non-finite wall coordinates");
  }
  WorldMesh mesh;
  mesh.wall_height_m_ = options.wall_height_m;
  mesh.walls_ = MergeCollinearWalls(walls);
  if (mesh.walls_.empty()) return InvalidArgument("world mesh: every wall has zero length");

  // Atlas layout; coarser texels if the walls do not fit.
  double tpm = options.texels_per_m;
  std::vector<Chunk> chunks;
  int rows = 0, row_h = 0;
  while (true) {
    row_h = static_cast<int>(std::ceil(options.wall_height_m * tpm)) + 2 * kPad;
    if (row_h <= kMaxAtlasHeight && Layout(mesh.walls_, tpm, row_h, &chunks, &rows)) break;
    tpm *= 0.5;
    if (tpm < kMinTexelsPerM) return InvalidArgument("world mesh: too many textured walls for the texture atlas");
  }
  int atlas_h = 1;
  while (atlas_h < std::max(1, rows * row_h)) atlas_h *= 2;
  mesh.atlas_.width = kAtlasWidth;
  mesh.atlas_.height = rows == 0 ? 1 : atlas_h;
  mesh.atlas_.channels = 3;
  mesh.atlas_.type = PixelType::kU8;
  mesh.atlas_.data.assign(static_cast<std::size_t>(mesh.atlas_.width) * mesh.atlas_.height * 3, 128);

  const float z1 = static_cast<float>(options.wall_height_m);
  const double aw = mesh.atlas_.width, ah = mesh.atlas_.height;
  std::size_t painted_wall = static_cast<std::size_t>(-1);
  std::vector<PaintRect> paint;
  for (const Chunk& c : chunks) {
    const MeshWall& wall = mesh.walls_[c.wall];
    const double len = (wall.b - wall.a).norm();
    if (c.wall != painted_wall) {
      paint = WallPaint(options.seed, c.wall, len, options.wall_height_m);
      painted_wall = c.wall;
    }
    PaintChunk(c, paint, tpm, row_h, &mesh.atlas_);
    const Eigen::Vector2d dir = (wall.b - wall.a) / len;
    const float uv[4] = {static_cast<float>(c.x0 / aw), static_cast<float>(c.y0 / ah),
                         static_cast<float>((c.x0 + (c.s1 - c.s0) * tpm) / aw),
                         static_cast<float>((c.y0 + options.wall_height_m * tpm) / ah)};
    AddQuad(wall.a + c.s0 * dir, wall.a + c.s1 * dir, 0.0f, z1, uv, {1, 1, 1}, 0.0f, &mesh.vertices_);
  }
  Eigen::Vector2d lo = mesh.walls_.front().a, hi = lo;
  for (std::size_t i = 0; i < mesh.walls_.size(); ++i) {
    const MeshWall& wall = mesh.walls_[i];
    lo = lo.cwiseMin(wall.a).cwiseMin(wall.b);
    hi = hi.cwiseMax(wall.a).cwiseMax(wall.b);
    if (wall.look != WallLook::kPlain) continue;
    const float v = static_cast<float>((i * 2654435761u) % 1000) * 0.00004f;  // pale, barely different per wall
    const float uv[4] = {0, 0, 0, 0};
    AddQuad(wall.a, wall.b, 0.0f, z1, uv, {0.74f + v, 0.73f + v, 0.70f}, 1.0f, &mesh.vertices_);
  }
  lo -= Eigen::Vector2d(1.0, 1.0);
  hi += Eigen::Vector2d(1.0, 1.0);
  AddHorizontal(lo, hi, 0.0f, {0.42f, 0.40f, 0.37f}, &mesh.vertices_);
  AddHorizontal(lo, hi, z1, {0.88f, 0.88f, 0.86f}, &mesh.vertices_);
  return mesh;
}

}  // namespace locstudio
