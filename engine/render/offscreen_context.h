#pragma once
// OffscreenContext: an OpenGL 3.3+ core-profile context without a display,
// rendered on the CPU by Mesa's OSMesa (llvmpipe). It owns its colour buffer;
// the default framebuffer (0) of the context draws into it.
//
//   LS_ASSIGN_OR_RETURN(auto ctx, OffscreenContext::Create(640, 480));
//   LS_RETURN_IF_ERROR(ctx->MakeCurrent());
//   ... draw with a Renderer created from ctx->GetProcFn() ...
//   LS_ASSIGN_OR_RETURN(Image rgb, ctx->ReadPixels());
//
// One context is current per thread at a time (OSMesa's rule).

#include <memory>

#include "engine/core/status.h"
#include "engine/render/gl_proc.h"
#include "engine/sensors/image.h"

namespace locstudio {

class OffscreenContext {
 public:
  // Sizes from 1 to 16384 pixels a side. Fails with a clear message when
  // OSMesa cannot create a 3.3 core-profile context.
  static Expected<std::unique_ptr<OffscreenContext>> Create(int width, int height);
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }

  // Binds the context and its buffer to the calling thread.
  Status MakeCurrent();
  // Reallocates the colour buffer (contents are lost) and makes it current.
  Status Resize(int width, int height);

  // OSMesaGetProcAddress, for Renderer::Create / GlFunctions::Load.
  static GlGetProcFn GetProcFn();

  // Finishes drawing and copies the buffer: top row first, kU8, 3 channels
  // (RGB) or 4 (RGBA) with `with_alpha`.
  Expected<Image> ReadPixels(bool with_alpha = false);

  // "4.5 (Core Profile) Mesa 22.3.6 / llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string Description() const;

 private:
  OffscreenContext() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_ = 0;
  int height_ = 0;
};

}  // namespace locstudio
