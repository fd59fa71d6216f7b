#include "engine/render/renderer.h"

#include <algorithm>
#include <cmath>

#include "engine/render/draw_list.h"
#include "engine/render/gl_functions.h"
#include "engine/render/gl_program.h"
#include "engine/render/shaders.h"
#include "engine/render/grid_layer.h"
#include "engine/render/scene_builder.h"
#include "engine/render/text.h"
#include "engine/render/voxel_layer.h"

namespace locstudio {
namespace {

// Each segment A-B is a quad widened in screen space by width_px, with
// square caps (half a width past each end) so polylines join without gaps.

Eigen::Matrix4d PixelMatrix(int w, int h) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = 2.0 / w;
  m(0, 3) = -1.0;
  m(1, 1) = -2.0 / h;
  m(1, 3) = 1.0;
  m(3, 3) = 1.0;
  return m;
}

}  // namespace

struct Renderer::Impl {
  GlFunctions gl;
  RendererOptions options;
  GlProgram tri_program, line_program;
  VertexStream tri_stream, line_stream;
  GridLayer grid;
  VoxelLayer voxels;
  std::unique_ptr<TextRenderer> text;
  GLint max_texture_size = 0;
  // Multisampled target.
  GLuint fbo = 0, color_rb = 0, depth_rb = 0;
  int fbo_w = 0, fbo_h = 0, fbo_samples = 0;
  DrawList world, overlay;

  ~Impl() {
    tri_program.Destroy(gl);
    line_program.Destroy(gl);
    tri_stream.Destroy(gl);
    line_stream.Destroy(gl);
    grid.Destroy(gl);
    voxels.Destroy(gl);
    text.reset();
    DestroyFbo();
  }

  void DestroyFbo() {
    if (fbo != 0) gl.DeleteFramebuffers(1, &fbo);
    if (color_rb != 0) gl.DeleteRenderbuffers(1, &color_rb);
    if (depth_rb != 0) gl.DeleteRenderbuffers(1, &depth_rb);
    fbo = color_rb = depth_rb = 0;
  }

  Status EnsureFbo(int w, int h, int samples) {
    if (fbo != 0 && w == fbo_w && h == fbo_h && samples == fbo_samples) return Status::Ok();
    DestroyFbo();
    gl.GenFramebuffers(1, &fbo);
    gl.GenRenderbuffers(1, &color_rb);
    gl.GenRenderbuffers(1, &depth_rb);
    gl.BindRenderbuffer(GL_RENDERBUFFER, color_rb);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
    gl.BindRenderbuffer(GL_RENDERBUFFER, depth_rb);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH24_STENCIL8, w, h);
    gl.BindRenderbuffer(GL_RENDERBUFFER, 0);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo);
    gl.FramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb);
    gl.FramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth_rb);
    const GLenum status = gl.CheckFramebufferStatus(GL_DRAW_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      DestroyFbo();
      return Status(StatusCode::kInternal, "render: multisampled framebuffer is incomplete");
    }
    fbo_w = w;
    fbo_h = h;
    fbo_samples = samples;
    return gl.CheckError("multisampled framebuffer");
  }

  void DrawLists(const DrawList& list, const Eigen::Matrix4f& mvp, int w, int h) {
    if (!list.tris.empty()) {
      gl.UseProgram(tri_program.id());
      gl.UniformMatrix4fv(tri_program.Uniform(gl, "u_mvp"), 1, GL_FALSE, mvp.data());
      tri_stream.UploadVertices(gl, list.tris.data(), list.tris.size() * sizeof(TriVertex));
    }
    if (!list.lines.empty()) {
      gl.UseProgram(line_program.id());
      gl.UniformMatrix4fv(line_program.Uniform(gl, "u_mvp"), 1, GL_FALSE, mvp.data());
      gl.Uniform2f(line_program.Uniform(gl, "u_viewport"), static_cast<float>(w), static_cast<float>(h));
      line_stream.UploadVertices(gl, list.lines.data(), list.lines.size() * sizeof(LineVertex));
    }
    for (const DrawList::Batch& b : list.batches) {
      gl.UseProgram(b.lines ? line_program.id() : tri_program.id());
      (b.lines ? line_stream : tri_stream).Bind(gl);
      gl.DrawArrays(GL_TRIANGLES, static_cast<GLint>(b.first), static_cast<GLsizei>(b.count));
    }
    gl.BindVertexArray(0);
  }
};

Renderer::Renderer() = default;
Renderer::~Renderer() = default;

Expected<std::unique_ptr<Renderer>> Renderer::Create(const GlGetProcFn& get_proc, const RendererOptions& options) {
  std::unique_ptr<Renderer> r(new Renderer());
  LS_ASSIGN_OR_RETURN(GlFunctions gl, GlFunctions::Load(get_proc));
  const char* version = reinterpret_cast<const char*>(gl.GetString(GL_VERSION));
  if (version == nullptr) return Unsupported("render: no current OpenGL context");
  r->impl_ = std::make_unique<Impl>();
  Impl& im = *r->impl_;
  im.gl = gl;
  im.options = options;
  (void)gl.GetError();  // clear anything left by the context's creator
  LS_ASSIGN_OR_RETURN(im.tri_program,
                      GlProgram::Create(gl, "triangles", Shader("triangles.vert"), Shader("color.frag")));
  LS_ASSIGN_OR_RETURN(im.line_program, GlProgram::Create(gl, "lines", Shader("lines.vert"), Shader("color.frag")));
  im.tri_stream.Init(gl, {{0, 3, 0}, {1, 4, 3}}, 7);
  im.line_stream.Init(gl, {{0, 3, 0}, {1, 3, 3}, {2, 3, 6}, {3, 4, 9}}, 13);
  LS_RETURN_IF_ERROR(im.grid.Init(gl, std::max(16, options.max_tile_cells)));
  LS_RETURN_IF_ERROR(im.voxels.Init(gl));
  LS_ASSIGN_OR_RETURN(im.text, TextRenderer::Create(&im.gl, options.font_path));
  gl.GetIntegerv(GL_MAX_TEXTURE_SIZE, &im.max_texture_size);
  if (options.msaa_samples > 0) {
    GLint max_samples = 0;
    gl.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
    im.options.msaa_samples = std::min(options.msaa_samples, static_cast<int>(max_samples));
  }
  LS_RETURN_IF_ERROR(gl.CheckError("renderer setup"));
  return r;
}

Status Renderer::Render(const RenderScene& scene, int width_px, int height_px) {
  if (width_px < 1 || height_px < 1 || width_px > 16384 || height_px > 16384) {
    return InvalidArgument("render: image size " + std::to_string(width_px) + "x" + std::to_string(height_px) +
                           " is outside 1..16384");
  }
  Impl& im = *impl_;
  const GlFunctions& gl = im.gl;
  GLint target_fbo = 0, read_fbo = 0;
  gl.GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &target_fbo);
  gl.GetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read_fbo);
  const bool msaa = im.options.msaa_samples > 0;
  if (msaa) {
    LS_RETURN_IF_ERROR(im.EnsureFbo(width_px, height_px, im.options.msaa_samples));
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, im.fbo);
  }
  gl.Viewport(0, 0, width_px, height_px);
  gl.ClearColor(scene.background.r, scene.background.g, scene.background.b, 1.0f);
  gl.Enable(GL_BLEND);
  gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);

  const bool three_d = scene.view == RenderScene::ViewMode::k3D;
  gl.Clear(three_d ? GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT : GL_COLOR_BUFFER_BIT);  // 2-D has no depth
  OverlayView ov;
  ov.width_px = width_px;
  ov.height_px = height_px;
  double m_per_px = 0.0;
  if (three_d) {
    const OrbitCamera cam = scene.fit_view ? FitOrbitCamera(scene, width_px, height_px) : scene.camera_3d;
    ov.view_projection = cam.ViewProjection(width_px, height_px);
    m_per_px = cam.MetresPerPixelAtTarget(height_px);
    ov.z = std::max(0.02, 2.0 * m_per_px);
    gl.Enable(GL_DEPTH_TEST);
    gl.DepthFunc(GL_LEQUAL);
  } else {
    const View2D view = scene.fit_view ? FitView2D(scene, width_px, height_px) : scene.view_2d;
    if (!(view.m_per_px > 0.0) || !std::isfinite(view.m_per_px) || !view.center.allFinite()) {
      return InvalidArgument("render: the 2-D view needs a finite centre and metres per pixel > 0");
    }
    ov.view_projection = view.ViewProjection(width_px, height_px);
    m_per_px = view.m_per_px;
    ov.m_per_px = m_per_px;
    gl.Disable(GL_DEPTH_TEST);
  }
  const Eigen::Matrix4f vp = ov.view_projection.cast<float>();

  LS_RETURN_IF_ERROR(im.grid.Update(gl, scene.grid, scene.grid_version));
  im.grid.Draw(gl, vp);
  if (three_d) im.voxels.Draw(gl, scene.voxels, vp);

  im.world.Clear();
  BuildWorldLayers(scene, m_per_px, ov.z, &im.world);
  im.DrawLists(im.world, vp, width_px, height_px);

  gl.Disable(GL_DEPTH_TEST);
  im.overlay.Clear();
  const MeasureTextFn measure = [&im](const std::string& s, float px) { return im.text->Measure(s, px); };
  BuildOverlay(scene, ov, measure, &im.overlay);
  im.DrawLists(im.overlay, PixelMatrix(width_px, height_px).cast<float>(), width_px, height_px);
  LS_RETURN_IF_ERROR(im.text->Draw(im.overlay.texts, width_px, height_px));

  if (msaa) {
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, im.fbo);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(target_fbo));
    gl.BlitFramebuffer(0, 0, width_px, height_px, 0, 0, width_px, height_px, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(read_fbo));
  }
  gl.Disable(GL_BLEND);
  gl.UseProgram(0);
  return gl.CheckError("rendering a scene");
}

int Renderer::grid_tile_count() const { return impl_->grid.tile_count(); }
int Renderer::grid_upload_count() const { return impl_->grid.upload_count(); }
int Renderer::max_texture_size() const { return impl_->max_texture_size; }

}  // namespace locstudio
