#include "engine/render/camera_renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>

#include "engine/render/gl_functions.h"
#include "engine/render/gl_program.h"
#include "engine/render/person_mesh.h"
#include "engine/render/shaders.h"

namespace locstudio {

namespace {

constexpr int kMaxSide = 8192;
constexpr int kMaxMipLevel = 6;
constexpr GLenum kTextureMaxAnisotropy = 0x84FE;  // GL 4.6 / EXT_texture_filter_anisotropic

// p_c = u_view p_w; the fragment writes the optical z as linear depth.

// Plain surfaces get only a faint (1 %) low-frequency shading.

Eigen::Matrix4f ToFloat(const Eigen::Matrix4d& m) { return m.cast<float>(); }

// 2x2 box filter of an RGB8 level (odd sizes keep their last row / column).
Image HalfSize(const Image& in) {
  Image out;
  out.width = std::max(1, in.width / 2);
  out.height = std::max(1, in.height / 2);
  out.channels = 3;
  out.data.resize(static_cast<std::size_t>(out.width) * out.height * 3);
  for (int y = 0; y < out.height; ++y) {
    const int y0 = std::min(2 * y, in.height - 1), y1 = std::min(2 * y + 1, in.height - 1);
    for (int x = 0; x < out.width; ++x) {
      const int x0 = std::min(2 * x, in.width - 1), x1 = std::min(2 * x + 1, in.width - 1);
      for (int c = 0; c < 3; ++c) {
        auto at = [&](int xx, int yy) {
          return static_cast<int>(in.data[(static_cast<std::size_t>(yy) * in.width + xx) * 3 + c]);
        };
        out.data[(static_cast<std::size_t>(y) * out.width + x) * 3 + c] =
            static_cast<std::uint8_t>((at(x0, y0) + at(x1, y0) + at(x0, y1) + at(x1, y1) + 2) / 4);
      }
    }
  }
  return out;
}

}  // namespace

Status PinholeIntrinsics::Validate() const {
  if (width < 1 || height < 1 || width > kMaxSide || height > kMaxSide) {
    return InvalidArgument("camera: image size " + std::to_string(width) + " x " + std::to_string(height) +
                           " is outside 1..8192");
  }
  if (!(fx > 0.0 && fy > 0.0 && std::isfinite(fx) && std::isfinite(fy) && std::isfinite(cx) && std::isfinite(cy))) {
    return InvalidArgument("camera: fx and fy must be positive and cx, cy finite");
  }
  if (!(near_m > 0.0 && far_m > near_m && std::isfinite(far_m))) {
    return InvalidArgument("camera: expected 0 < near < far");
  }
  return Status::Ok();
}

Eigen::Matrix4d CameraRenderer::ProjectionMatrix(const PinholeIntrinsics& k) {
  // Pixel u = fx x/z + cx has its centre at NDC x = 2 (u + 0.5) / W - 1; row
  // v = 0 is the top, at NDC y = 1 - 2 (v + 0.5) / H (glReadPixels returns
  // the bottom row first; the readback flips it). Clip w = z.
  const double w = k.width, h = k.height, n = k.near_m, f = k.far_m;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = 2.0 * k.fx / w;
  p(0, 2) = 2.0 * (k.cx + 0.5) / w - 1.0;
  p(1, 1) = -2.0 * k.fy / h;
  p(1, 2) = 1.0 - 2.0 * (k.cy + 0.5) / h;
  p(2, 2) = (f + n) / (f - n);
  p(2, 3) = -2.0 * f * n / (f - n);
  p(3, 2) = 1.0;
  return p;
}

// Two entry points beyond the shared table (gl_functions.h): the second
// colour attachment needs glDrawBuffers, its readback glReadBuffer.
using DrawBuffersFn = void (*)(GLsizei, const GLenum*);
using ReadBufferFn = void (*)(GLenum);

struct CameraRenderer::Impl {
  GlFunctions gl;
  DrawBuffersFn draw_buffers = nullptr;
  ReadBufferFn read_buffer = nullptr;
  GlProgram world_program, person_program;
  VertexStream world_stream, person_stream;
  GLuint atlas = 0, fbo = 0, color_rb = 0, linear_rb = 0, depth_rb = 0;
  GLsizei world_vertices = 0, person_vertices = 0;
  std::vector<std::uint8_t> color_readback;  // RGBA8, bottom row first
  std::vector<float> depth_readback;         // R32F, bottom row first
  std::vector<float> instances;              // 22 floats per person
  Eigen::Matrix4f proj;

  ~Impl() {
    world_program.Destroy(gl);
    person_program.Destroy(gl);
    world_stream.Destroy(gl);
    person_stream.Destroy(gl);
    if (atlas != 0) gl.DeleteTextures(1, &atlas);
    if (fbo != 0) gl.DeleteFramebuffers(1, &fbo);
    if (color_rb != 0) gl.DeleteRenderbuffers(1, &color_rb);
    if (linear_rb != 0) gl.DeleteRenderbuffers(1, &linear_rb);
    if (depth_rb != 0) gl.DeleteRenderbuffers(1, &depth_rb);
  }

  Status CreateFbo(int w, int h) {
    gl.GenFramebuffers(1, &fbo);
    gl.GenRenderbuffers(1, &color_rb);
    gl.GenRenderbuffers(1, &linear_rb);
    gl.GenRenderbuffers(1, &depth_rb);
    gl.BindRenderbuffer(GL_RENDERBUFFER, color_rb);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, 0, GL_RGBA8, w, h);
    gl.BindRenderbuffer(GL_RENDERBUFFER, linear_rb);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, 0, GL_R32F, w, h);
    gl.BindRenderbuffer(GL_RENDERBUFFER, depth_rb);
    gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, 0, GL_DEPTH_COMPONENT32F, w, h);
    gl.BindRenderbuffer(GL_RENDERBUFFER, 0);
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, linear_rb);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb);
    const GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      return Status(StatusCode::kInternal, "camera renderer: the RGBA8 + R32F framebuffer is incomplete");
    }
    return gl.CheckError("camera renderer framebuffer");
  }

  void BeginFrame(int w, int h) {
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo);
    static const GLenum kTargets[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    draw_buffers(2, kTargets);
    gl.Viewport(0, 0, w, h);
    gl.Disable(GL_BLEND);
    gl.Disable(GL_CULL_FACE);  // walls are seen from both sides
    gl.Enable(GL_DEPTH_TEST);
    gl.DepthFunc(GL_LESS);
    gl.DepthMask(GL_TRUE);
    gl.ClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  }

  void DrawWorld(const Eigen::Matrix4f& view) {
    gl.UseProgram(world_program.id());
    gl.UniformMatrix4fv(world_program.Uniform(gl, "u_view"), 1, GL_FALSE, view.data());
    gl.UniformMatrix4fv(world_program.Uniform(gl, "u_proj"), 1, GL_FALSE, proj.data());
    gl.Uniform1i(world_program.Uniform(gl, "u_atlas"), 0);
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(GL_TEXTURE_2D, atlas);
    world_stream.Bind(gl);
    gl.DrawArrays(GL_TRIANGLES, 0, world_vertices);
  }

  void DrawPeople(const Eigen::Matrix4f& view, const std::vector<CameraPerson>& people) {
    if (!people.empty()) {
      instances.clear();
      for (const CameraPerson& p : people) {
        const std::array<float, 16> look = PersonLook(p.id);
        instances.insert(instances.end(), {static_cast<float>(p.position.x()), static_cast<float>(p.position.y()),
                                           static_cast<float>(p.radius_m), static_cast<float>(p.height_m),
                                           static_cast<float>(p.heading_rad), static_cast<float>(p.walk_phase_rad)});
        instances.insert(instances.end(), look.begin(), look.end());
      }
      gl.UseProgram(person_program.id());
      gl.Uniform2f(person_program.Uniform(gl, "u_swing"), static_cast<float>(kLegSwingRad),
                   static_cast<float>(kArmSwingRad));
      gl.UniformMatrix4fv(person_program.Uniform(gl, "u_view"), 1, GL_FALSE, view.data());
      gl.UniformMatrix4fv(person_program.Uniform(gl, "u_proj"), 1, GL_FALSE, proj.data());
      person_stream.UploadInstances(gl, instances.data(), instances.size() * sizeof(float));
      person_stream.Bind(gl);
      gl.DrawArraysInstanced(GL_TRIANGLES, 0, person_vertices, static_cast<GLsizei>(people.size()));
    }
    gl.BindVertexArray(0);
    gl.UseProgram(0);
    gl.BindTexture(GL_TEXTURE_2D, 0);
  }

  Status ReadBack(int w, int h, bool color, bool depth) {
    gl.PixelStorei(GL_PACK_ALIGNMENT, 4);
    if (color) {
      read_buffer(GL_COLOR_ATTACHMENT0);
      gl.ReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, color_readback.data());
    }
    if (depth) {
      read_buffer(GL_COLOR_ATTACHMENT1);
      gl.ReadPixels(0, 0, w, h, GL_RED, GL_FLOAT, depth_readback.data());
    }
    read_buffer(GL_COLOR_ATTACHMENT0);
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    return gl.CheckError("camera render");
  }

  // The read-back rows (bottom first) into top-row-first images.
  void CopyOut(int w, int h, Image* rgb, Image* depth_m) const {
    const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    if (rgb != nullptr) {
      rgb->width = w;
      rgb->height = h;
      rgb->channels = 3;
      rgb->type = PixelType::kU8;
      rgb->data.resize(n * 3);
    }
    if (depth_m != nullptr) {
      depth_m->width = w;
      depth_m->height = h;
      depth_m->channels = 1;
      depth_m->type = PixelType::kF32;
      depth_m->data.resize(n * sizeof(float));
    }
    for (int row = 0; row < h; ++row) {
      const std::size_t first = static_cast<std::size_t>(row) * static_cast<std::size_t>(w);
      const std::size_t src_first = static_cast<std::size_t>(h - 1 - row) * static_cast<std::size_t>(w);
      if (rgb != nullptr) {
        const std::uint8_t* src = color_readback.data() + src_first * 4;
        std::uint8_t* dst = rgb->data.data() + first * 3;
        for (int x = 0; x < w; ++x, src += 4, dst += 3) {
          dst[0] = src[0];
          dst[1] = src[1];
          dst[2] = src[2];
        }
      }
      if (depth_m != nullptr) {
        std::memcpy(depth_m->data.data() + first * sizeof(float), depth_readback.data() + src_first,
                    static_cast<std::size_t>(w) * sizeof(float));
      }
    }
  }

  Status UploadAtlas(const Image& level0) {
    gl.GenTextures(1, &atlas);
    gl.BindTexture(GL_TEXTURE_2D, atlas);
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    Image level = level0;
    int levels = 0;
    for (int l = 0; l <= kMaxMipLevel; ++l) {
      gl.TexImage2D(GL_TEXTURE_2D, l, GL_RGB8, level.width, level.height, 0, GL_RGB, GL_UNSIGNED_BYTE,
                    level.data.data());
      levels = l;
      if (level.width == 1 && level.height == 1) break;
      if (l < kMaxMipLevel) level = HalfSize(level);
    }
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, levels);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    LS_RETURN_IF_ERROR(gl.CheckError("camera renderer atlas"));
    // Sharper walls at grazing angles where supported; harmless otherwise.
    gl.TexParameteri(GL_TEXTURE_2D, kTextureMaxAnisotropy, 1);
    (void)gl.CheckError("anisotropic filtering");
    gl.BindTexture(GL_TEXTURE_2D, 0);
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
    return Status::Ok();
  }
};

Expected<std::unique_ptr<CameraRenderer>> CameraRenderer::Create(const GlGetProcFn& get_proc, const WorldMesh& mesh,
                                                                 const PinholeIntrinsics& intrinsics) {
  LS_RETURN_IF_ERROR(intrinsics.Validate());
  if (mesh.vertices().empty()) return InvalidArgument("camera renderer: the world mesh is empty");
  LS_ASSIGN_OR_RETURN(GlFunctions gl, GlFunctions::Load(get_proc));
  std::unique_ptr<CameraRenderer> r(new CameraRenderer());
  r->intrinsics_ = intrinsics;
  r->impl_ = std::make_unique<Impl>();
  Impl& im = *r->impl_;
  im.gl = gl;
  im.draw_buffers = reinterpret_cast<DrawBuffersFn>(get_proc("glDrawBuffers"));
  im.read_buffer = reinterpret_cast<ReadBufferFn>(get_proc("glReadBuffer"));
  if (im.draw_buffers == nullptr || im.read_buffer == nullptr) {
    return Unsupported("OpenGL loader: glDrawBuffers / glReadBuffer are not available");
  }
  (void)gl.CheckError("before camera renderer");  // drain what others left
  LS_ASSIGN_OR_RETURN(im.world_program,
                      GlProgram::Create(gl, "camera world", Shader("camera_world.vert"), Shader("camera_world.frag")));
  LS_ASSIGN_OR_RETURN(im.person_program, GlProgram::Create(gl, "camera people", Shader("camera_person.vert"),
                                                           Shader("camera_person.frag")));

  im.world_stream.Init(gl, {{0, 3, 0}, {1, 2, 3}, {2, 3, 5}, {3, 1, 8}}, 9);
  static_assert(sizeof(MeshVertex) == 9 * sizeof(float));
  im.world_stream.UploadVertices(gl, mesh.vertices().data(), mesh.vertices().size() * sizeof(MeshVertex),
                                 GL_STATIC_DRAW);
  im.world_vertices = static_cast<GLsizei>(mesh.vertices().size());
  im.person_stream.Init(gl,
                        {{0, 4, 0},
                         {1, 3, 4},
                         {2, 4, 0, true},
                         {3, 2, 4, true},
                         {4, 3, 6, true},
                         {5, 3, 9, true},
                         {6, 3, 12, true},
                         {7, 3, 15, true},
                         {8, 4, 18, true}},
                        7, 22);
  const std::vector<PersonVertex> body = BuildPersonMesh();
  im.person_stream.UploadVertices(gl, body.data(), body.size() * sizeof(PersonVertex), GL_STATIC_DRAW);
  im.person_vertices = static_cast<GLsizei>(body.size());
  LS_RETURN_IF_ERROR(gl.CheckError("camera renderer buffers"));
  LS_RETURN_IF_ERROR(im.UploadAtlas(mesh.atlas()));
  LS_RETURN_IF_ERROR(im.CreateFbo(intrinsics.width, intrinsics.height));
  im.color_readback.resize(static_cast<std::size_t>(intrinsics.width) * intrinsics.height * 4);
  im.depth_readback.resize(static_cast<std::size_t>(intrinsics.width) * intrinsics.height);
  im.proj = ToFloat(ProjectionMatrix(intrinsics));
  return r;
}

CameraRenderer::~CameraRenderer() = default;

Status CameraRenderer::Render(const Pose3& T_world_camera, const std::vector<CameraPerson>& people, Image* rgb,
                              Image* depth_m) {
  Impl& im = *impl_;
  const int w = intrinsics_.width, h = intrinsics_.height;
  const Eigen::Matrix4f view = ToFloat(T_world_camera.Inverse().Matrix());
  // 1. Clear the colour + linear-depth framebuffer, 2. draw the walls and
  // floor, 3. the people (instanced), 4. read both attachments back,
  // 5. flip them into top-row-first images.
  im.BeginFrame(w, h);
  im.DrawWorld(view);
  im.DrawPeople(view, people);
  LS_RETURN_IF_ERROR(im.ReadBack(w, h, rgb != nullptr, depth_m != nullptr));
  im.CopyOut(w, h, rgb, depth_m);
  return Status::Ok();
}

}  // namespace locstudio
