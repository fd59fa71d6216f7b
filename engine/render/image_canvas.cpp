#include "engine/render/image_canvas.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>

#include "engine/core/check.h"
#include "engine/render/text.h"
#include "resources/embedded.h"

namespace locstudio {

namespace {

std::uint8_t* PixelAt(Image& image, int x, int y) {
  return image.data.data() +
         (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(x)) * 3;
}

void Blend(Image& image, int x, int y, Rgb8 color, int alpha) {
  if (x < 0 || y < 0 || x >= image.width || y >= image.height || alpha <= 0) return;
  std::uint8_t* p = PixelAt(image, x, y);
  for (int c = 0; c < 3; ++c) p[c] = static_cast<std::uint8_t>((p[c] * (255 - alpha) + color[c] * alpha) / 255);
}

}  // namespace

Image FilledImage(int width_px, int height_px, Rgb8 color) {
  Image image;
  image.width = std::max(0, width_px);
  image.height = std::max(0, height_px);
  image.channels = 3;
  image.type = PixelType::kU8;
  image.data.resize(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3);
  FillRect(image, 0, 0, image.width, image.height, color);
  return image;
}

void FillRect(Image& image, int x, int y, int w, int h, Rgb8 color) {
  LS_CHECK(image.channels == 3 && image.type == PixelType::kU8);
  const int x0 = std::max(0, x), y0 = std::max(0, y);
  const int x1 = std::min(image.width, x + w), y1 = std::min(image.height, y + h);
  for (int r = y0; r < y1; ++r) {
    for (int c = x0; c < x1; ++c) std::copy(color.begin(), color.end(), PixelAt(image, c, r));
  }
}

void FrameRect(Image& image, int x, int y, int w, int h, Rgb8 color, int thickness) {
  FillRect(image, x, y, w, thickness, color);
  FillRect(image, x, y + h - thickness, w, thickness, color);
  FillRect(image, x, y, thickness, h, color);
  FillRect(image, x + w - thickness, y, thickness, h, color);
}

void DrawImageFitted(Image& image, const Image& source, int x, int y, int w, int h) {
  LS_CHECK(image.channels == 3 && image.type == PixelType::kU8);
  if (source.empty() || source.type != PixelType::kU8 || (source.channels != 1 && source.channels != 3)) return;
  const double scale = std::min(static_cast<double>(w) / source.width, static_cast<double>(h) / source.height);
  const int dw = std::max(1, static_cast<int>(source.width * scale));
  const int dh = std::max(1, static_cast<int>(source.height * scale));
  const int ox = x + (w - dw) / 2, oy = y + (h - dh) / 2;
  const int sc = source.channels;
  for (int r = 0; r < dh; ++r) {
    const int sy0 = static_cast<int>(r / scale), sy1 = std::max(sy0 + 1, static_cast<int>((r + 1) / scale));
    for (int c = 0; c < dw; ++c) {
      const int sx0 = static_cast<int>(c / scale), sx1 = std::max(sx0 + 1, static_cast<int>((c + 1) / scale));
      int sum[3] = {0, 0, 0}, n = 0;
      for (int sy = sy0; sy < std::min(sy1, source.height); ++sy) {
        for (int sx = sx0; sx < std::min(sx1, source.width); ++sx) {
          const std::uint8_t* s = source.data.data() + (static_cast<std::size_t>(sy) * source.width + sx) * sc;
          for (int k = 0; k < 3; ++k) sum[k] += s[sc == 3 ? k : 0];
          ++n;
        }
      }
      if (n == 0 || ox + c < 0 || oy + r < 0 || ox + c >= image.width || oy + r >= image.height) continue;
      std::uint8_t* p = PixelAt(image, ox + c, oy + r);
      for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>(sum[k] / n);
    }
  }
}

struct TextPainter::Impl {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  ~Impl() {
    if (face != nullptr) FT_Done_Face(face);
    if (library != nullptr) FT_Done_FreeType(library);
  }
};

Expected<std::unique_ptr<TextPainter>> TextPainter::Create() {
  std::unique_ptr<TextPainter> painter(new TextPainter());
  painter->impl_ = std::make_unique<Impl>();
  Impl& im = *painter->impl_;
  if (FT_Init_FreeType(&im.library) != 0) return Status(StatusCode::kInternal, "text: FreeType does not start");
  const std::string_view ttf = resources::Find("fonts/DejaVuSans.ttf");
  if (ttf.empty()) return Status(StatusCode::kInternal, "text: fonts/DejaVuSans.ttf is not embedded");
  if (FT_New_Memory_Face(im.library, reinterpret_cast<const FT_Byte*>(ttf.data()), static_cast<FT_Long>(ttf.size()), 0,
                         &im.face) != 0) {
    return Status(StatusCode::kInternal, "text: FreeType cannot read the bundled DejaVu Sans");
  }
  return painter;
}

TextPainter::~TextPainter() = default;

int TextPainter::Draw(Image& image, int x, int y, const std::string& text, int px, Rgb8 color) {
  FT_Face face = impl_->face;
  FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(px));
  double pen = x;
  for (char32_t ch : DecodeUtf8(text)) {
    if (FT_Load_Char(face, ch, FT_LOAD_RENDER | FT_LOAD_TARGET_LIGHT) != 0) continue;
    const FT_GlyphSlot g = face->glyph;
    const int left = static_cast<int>(std::lround(pen)) + g->bitmap_left, top = y - g->bitmap_top;
    for (unsigned r = 0; r < g->bitmap.rows; ++r) {
      const unsigned char* row = g->bitmap.buffer + static_cast<std::ptrdiff_t>(r) * g->bitmap.pitch;
      for (unsigned c = 0; c < g->bitmap.width; ++c) {
        Blend(image, left + static_cast<int>(c), top + static_cast<int>(r), color, row[c]);
      }
    }
    pen += static_cast<double>(g->advance.x) / 64.0;
  }
  return static_cast<int>(std::lround(pen)) - x;
}

int TextPainter::Width(const std::string& text, int px) {
  FT_Face face = impl_->face;
  FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(px));
  double pen = 0.0;
  for (char32_t ch : DecodeUtf8(text)) {
    if (FT_Load_Char(face, ch, FT_LOAD_DEFAULT) == 0) pen += static_cast<double>(face->glyph->advance.x) / 64.0;
  }
  return static_cast<int>(std::lround(pen));
}

}  // namespace locstudio
