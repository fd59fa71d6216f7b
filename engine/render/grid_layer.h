#pragma once
// INTERNAL to engine/render: the occupancy grid as GL_R8 textures holding
// the raw cell bytes (-1 -> 255), split into tiles of at most
// `max_tile_cells` a side (and GL_MAX_TEXTURE_SIZE), each with a max-pooled
// mip chain. The fragment shader colours cells (free light, occupied dark,
// unknown grey); when a pixel covers several cells it shows the most
// occupied of them, so one-cell walls survive zooming out.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "engine/render/gl_program.h"
#include "engine/render/render_scene.h"

namespace locstudio {

class GridLayer {
 public:
  Status Init(const GlFunctions& gl, int max_tile_cells);
  void Destroy(const GlFunctions& gl);
  // Uploads when the grid pointer, data, size or version changed.
  Status Update(const GlFunctions& gl, const OccupancyGrid* grid, std::uint64_t version);
  void Draw(const GlFunctions& gl, const Eigen::Matrix4f& view_projection) const;

  int tile_count() const { return static_cast<int>(tiles_.size()); }
  int upload_count() const { return uploads_; }
  int tile_cells() const { return tile_cells_; }

 private:
  struct Tile {
    GLuint texture = 0;
    int x0 = 0, y0 = 0, w = 0, h = 0;  // cell range
  };
  void Clear(const GlFunctions& gl);

  GlProgram program_;
  VertexStream stream_;
  std::vector<Tile> tiles_;
  std::vector<float> vertices_;  // 6 vertices per tile: x, y, cell u, cell v
  int tile_cells_ = 4096;
  int uploads_ = 0;
  const OccupancyGrid* grid_ = nullptr;
  const void* data_ = nullptr;
  int width_ = 0, height_ = 0;
  std::uint64_t version_ = 0;
};

}  // namespace locstudio
