#include "engine/render/offscreen_context.h"

#include <GL/osmesa.h>

#include <cstring>
#include <string>
#include <vector>

namespace locstudio {
namespace {

constexpr int kMaxSide = 16384;
// Own prototypes: <GL/osmesa.h> brings the legacy <GL/gl.h>, which has no
// PFN typedefs for GL 1.0 functions.
using FinishFn = void (*)();
using GetStringFn = const GLubyte* (*)(GLenum);

Status CheckSize(int width, int height) {
  if (width < 1 || height < 1 || width > kMaxSide || height > kMaxSide) {
    return InvalidArgument("offscreen context: size " + std::to_string(width) + "x" + std::to_string(height) +
                           " is outside 1.." + std::to_string(kMaxSide));
  }
  return Status::Ok();
}

}  // namespace

struct OffscreenContext::Impl {
  OSMesaContext context = nullptr;
  std::vector<std::uint8_t> buffer;  // RGBA, bottom row first (OSMesa's Y-up)
  ~Impl() {
    if (context != nullptr) OSMesaDestroyContext(context);
  }
};

Expected<std::unique_ptr<OffscreenContext>> OffscreenContext::Create(int width, int height) {
  LS_RETURN_IF_ERROR(CheckSize(width, height));
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         8,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  std::unique_ptr<OffscreenContext> ctx(new OffscreenContext());
  ctx->impl_ = std::make_unique<Impl>();
  ctx->impl_->context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (ctx->impl_->context == nullptr) {
    return Unsupported(
        "offscreen context: OSMesa could not create an OpenGL 3.3 core-profile context "
        "(is Mesa's libOSMesa with llvmpipe installed?)");
  }
  LS_RETURN_IF_ERROR(ctx->Resize(width, height));
  return ctx;
}

OffscreenContext::~OffscreenContext() {
  if (impl_ && impl_->context != nullptr && OSMesaGetCurrentContext() == impl_->context) {
    OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
  }
}

Status OffscreenContext::MakeCurrent() {
  if (!OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, width_, height_)) {
    return Status(StatusCode::kInternal, "offscreen context: OSMesaMakeCurrent failed");
  }
  return Status::Ok();
}

Status OffscreenContext::Resize(int width, int height) {
  LS_RETURN_IF_ERROR(CheckSize(width, height));
  width_ = width;
  height_ = height;
  impl_->buffer.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4, 0);
  return MakeCurrent();
}

GlGetProcFn OffscreenContext::GetProcFn() {
  return [](const char* name) -> GlProc { return OSMesaGetProcAddress(name); };
}

Expected<Image> OffscreenContext::ReadPixels(bool with_alpha) {
  LS_RETURN_IF_ERROR(MakeCurrent());
  auto finish = reinterpret_cast<FinishFn>(OSMesaGetProcAddress("glFinish"));
  if (finish == nullptr) return Unsupported("offscreen context: glFinish is not available");
  finish();
  Image image;
  image.width = width_;
  image.height = height_;
  image.channels = with_alpha ? 4 : 3;
  image.type = PixelType::kU8;
  const std::size_t w = static_cast<std::size_t>(width_);
  const std::size_t c = static_cast<std::size_t>(image.channels);
  image.data.resize(w * static_cast<std::size_t>(height_) * c);
  for (int row = 0; row < height_; ++row) {
    const std::uint8_t* src = impl_->buffer.data() + static_cast<std::size_t>(height_ - 1 - row) * w * 4;
    std::uint8_t* dst = image.data.data() + static_cast<std::size_t>(row) * w * c;
    if (with_alpha) {
      std::memcpy(dst, src, w * 4);
    } else {
      for (std::size_t x = 0; x < w; ++x) {
        dst[3 * x] = src[4 * x];
        dst[3 * x + 1] = src[4 * x + 1];
        dst[3 * x + 2] = src[4 * x + 2];
      }
    }
  }
  return image;
}

std::string OffscreenContext::Description() const {
  auto get_string = reinterpret_cast<GetStringFn>(OSMesaGetProcAddress("glGetString"));
  if (get_string == nullptr) return "unknown";
  const auto* version = reinterpret_cast<const char*>(get_string(GL_VERSION));
  const auto* renderer = reinterpret_cast<const char*>(get_string(GL_RENDERER));
  return std::string(version ? version : "?") + " / " + (renderer ? renderer : "?");
}

}  // namespace locstudio
