#include "engine/render/grid_layer.h"

#include <algorithm>

#include "engine/render/shaders.h"

namespace locstudio {
namespace {

// The grid shader (resources/shaders/grid.frag) reads one mip level of the
// block-maximum texture built here: see the comment there.

constexpr int kMaxLevel = 5;  // blocks of up to 32 x 32 cells
constexpr int kBlock = 1 << kMaxLevel;

int RoundUp(int v, int m) { return (v + m - 1) / m * m; }

// Level k+1 from level k (both w x h tightly packed, w and h even).
void Pool(const std::vector<std::int8_t>& in, int w, int h, std::vector<std::int8_t>* out) {
  const int ow = w / 2, oh = h / 2;
  out->resize(static_cast<std::size_t>(ow) * static_cast<std::size_t>(oh));
  for (int y = 0; y < oh; ++y) {
    const std::int8_t* r0 = in.data() + static_cast<std::size_t>(2 * y) * static_cast<std::size_t>(w);
    const std::int8_t* r1 = r0 + w;
    std::int8_t* o = out->data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(ow);
    for (int x = 0; x < ow; ++x) {
      o[x] = std::max(std::max(r0[2 * x], r0[2 * x + 1]), std::max(r1[2 * x], r1[2 * x + 1]));
    }
  }
}

}  // namespace

Status GridLayer::Init(const GlFunctions& gl, int max_tile_cells) {
  LS_ASSIGN_OR_RETURN(program_, GlProgram::Create(gl, "grid", Shader("grid.vert"), Shader("grid.frag")));
  stream_.Init(gl, {{0, 2, 0}, {1, 2, 2}}, 4);
  GLint max_size = 0;
  gl.GetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  tile_cells_ = std::max(kBlock, std::min(max_tile_cells, static_cast<int>(max_size)) / kBlock * kBlock);
  return gl.CheckError("grid layer setup");
}

void GridLayer::Clear(const GlFunctions& gl) {
  for (Tile& t : tiles_) gl.DeleteTextures(1, &t.texture);
  tiles_.clear();
  vertices_.clear();
}

void GridLayer::Destroy(const GlFunctions& gl) {
  Clear(gl);
  program_.Destroy(gl);
  stream_.Destroy(gl);
}

Status GridLayer::Update(const GlFunctions& gl, const OccupancyGrid* grid, std::uint64_t version) {
  const void* data = grid != nullptr ? grid->cells().data() : nullptr;
  const int w = grid != nullptr ? grid->width() : 0;
  const int h = grid != nullptr ? grid->height() : 0;
  if (grid == grid_ && data == data_ && w == width_ && h == height_ && version == version_) return Status::Ok();
  grid_ = grid;
  data_ = data;
  width_ = w;
  height_ = h;
  version_ = version;
  Clear(gl);
  if (grid == nullptr || grid->empty()) return Status::Ok();
  if (grid->cells().size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h)) {
    return InvalidArgument("render: occupancy grid has " + std::to_string(grid->cells().size()) + " cells, expected " +
                           std::to_string(w) + "x" + std::to_string(h));
  }
  ++uploads_;
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const double r = grid->resolution();
  std::vector<std::int8_t> level, next;
  for (int y0 = 0; y0 < h; y0 += tile_cells_) {
    for (int x0 = 0; x0 < w; x0 += tile_cells_) {
      Tile t;
      t.x0 = x0;
      t.y0 = y0;
      t.w = std::min(tile_cells_, w - x0);
      t.h = std::min(tile_cells_, h - y0);
      // Level 0: the tile's cells, padded with unknown to whole blocks.
      // Cell (ix, iy) -> texel (ix - x0, iy - y0): texture row 0 is iy = y0.
      int lw = RoundUp(t.w, kBlock), lh = RoundUp(t.h, kBlock);
      level.assign(static_cast<std::size_t>(lw) * static_cast<std::size_t>(lh), OccupancyGrid::kUnknown);
      for (int iy = 0; iy < t.h; ++iy) {
        const std::int8_t* src = grid->cells().data() +
                                 static_cast<std::size_t>(y0 + iy) * static_cast<std::size_t>(w) +
                                 static_cast<std::size_t>(x0);
        std::copy(src, src + t.w, level.begin() + static_cast<std::ptrdiff_t>(iy) * lw);
      }
      gl.GenTextures(1, &t.texture);
      gl.BindTexture(GL_TEXTURE_2D, t.texture);
      for (int k = 0; k <= kMaxLevel; ++k) {
        if (k > 0) {
          Pool(level, lw, lh, &next);
          level.swap(next);
          lw /= 2;
          lh /= 2;
        }
        gl.TexImage2D(GL_TEXTURE_2D, k, GL_R8, lw, lh, 0, GL_RED, GL_UNSIGNED_BYTE, level.data());
      }
      gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST_MIPMAP_NEAREST);
      gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0);
      gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, kMaxLevel);
      tiles_.push_back(t);
      // The tile's quad in the map frame (origin = T_map_grid).
      const Eigen::Vector2d c00 = grid->origin() * Eigen::Vector2d(x0 * r, y0 * r);
      const Eigen::Vector2d c10 = grid->origin() * Eigen::Vector2d((x0 + t.w) * r, y0 * r);
      const Eigen::Vector2d c11 = grid->origin() * Eigen::Vector2d((x0 + t.w) * r, (y0 + t.h) * r);
      const Eigen::Vector2d c01 = grid->origin() * Eigen::Vector2d(x0 * r, (y0 + t.h) * r);
      const float fw = static_cast<float>(t.w), fh = static_cast<float>(t.h);
      auto add = [&](const Eigen::Vector2d& p, float u, float v) {
        vertices_.insert(vertices_.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), u, v});
      };
      add(c00, 0, 0);
      add(c10, fw, 0);
      add(c11, fw, fh);
      add(c00, 0, 0);
      add(c11, fw, fh);
      add(c01, 0, fh);
    }
  }
  stream_.UploadVertices(gl, vertices_.data(), vertices_.size() * sizeof(float), GL_STATIC_DRAW);
  return gl.CheckError("grid upload");
}

void GridLayer::Draw(const GlFunctions& gl, const Eigen::Matrix4f& view_projection) const {
  if (tiles_.empty()) return;
  gl.UseProgram(program_.id());
  gl.UniformMatrix4fv(program_.Uniform(gl, "u_mvp"), 1, GL_FALSE, view_projection.data());
  gl.Uniform1i(program_.Uniform(gl, "u_cells"), 0);
  gl.Uniform4f(program_.Uniform(gl, "u_free"), 0.996f, 0.996f, 0.996f, 1.0f);
  gl.Uniform4f(program_.Uniform(gl, "u_occupied"), 0.08f, 0.08f, 0.10f, 1.0f);
  gl.Uniform4f(program_.Uniform(gl, "u_unknown"), 0.74f, 0.75f, 0.77f, 1.0f);
  const GLint size_loc = program_.Uniform(gl, "u_size");
  gl.Uniform1i(program_.Uniform(gl, "u_max_level"), kMaxLevel);
  gl.ActiveTexture(GL_TEXTURE0);
  stream_.Bind(gl);
  for (std::size_t i = 0; i < tiles_.size(); ++i) {
    const Tile& t = tiles_[i];
    gl.BindTexture(GL_TEXTURE_2D, t.texture);
    gl.Uniform2i(size_loc, t.w, t.h);
    gl.DrawArrays(GL_TRIANGLES, static_cast<GLint>(6 * i), 6);
  }
  gl.BindVertexArray(0);
}

}  // namespace locstudio
