#pragma once
// Renderer: draws a RenderScene into the CURRENT OpenGL 3.3 core context
// (an OffscreenContext in batch, a QOpenGLWidget in the GUI), into the draw
// framebuffer bound when Render is called, at (0, 0) .. (width, height).
//
// GL resources (shaders, buffers, the grid's textures, glyph atlases) live
// between frames; the grid is re-uploaded only when its pointer, size or
// RenderScene::grid_version changes. Create, Render and destroy the Renderer
// with the same context current. Not thread-safe.
//
// GL state on return: the caller's draw and read framebuffers are bound
// again; blending and depth test are off, program 0 and VAO 0 are bound; the
// viewport, texture bindings and unpack alignment are left as drawing set
// them (a QOpenGLWidget sets its own state before each paint).

#include <memory>
#include <string>

#include "engine/core/status.h"
#include "engine/render/gl_proc.h"
#include "engine/render/render_scene.h"

namespace locstudio {

struct RendererOptions {
  // Multisample anti-aliasing through an internal framebuffer, resolved into
  // the caller's framebuffer; 0 draws straight into it (aliased).
  int msaa_samples = 4;
  // Grid tiles are at most this many cells a side (and GL_MAX_TEXTURE_SIZE).
  int max_tile_cells = 4096;
  // Empty: the bundled DejaVu Sans (resources/fonts, compiled in).
  std::string font_path;
};

class Renderer {
 public:
  static Expected<std::unique_ptr<Renderer>> Create(const GlGetProcFn& get_proc, const RendererOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  Status Render(const RenderScene& scene, int width_px, int height_px);

  // For tests and diagnostics.
  int grid_tile_count() const;
  int grid_upload_count() const;
  int max_texture_size() const;

 private:
  Renderer();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace locstudio
