#pragma once
// Drawing on an RGB Image on the CPU, for figures composed of several
// images (the report's relocalization explainer): filled rectangles, an
// image scaled into a box, and text in the bundled DejaVu Sans (FreeType,
// the same font as the renderer's labels). No GL.

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "engine/core/status.h"
#include "engine/sensors/image.h"

namespace locstudio {

using Rgb8 = std::array<std::uint8_t, 3>;

// A width x height 8-bit RGB image filled with `color`.
Image FilledImage(int width_px, int height_px, Rgb8 color);
// Fills [x, x + w) x [y, y + h), clipped to the image (an 8-bit RGB image).
void FillRect(Image& image, int x, int y, int w, int h, Rgb8 color);
// A 1-pixel frame of `thickness` pixels inside [x, x + w) x [y, y + h).
void FrameRect(Image& image, int x, int y, int w, int h, Rgb8 color, int thickness = 1);
// `source` (8-bit grey or RGB) scaled to fit inside the box (aspect kept,
// centred; box averaging when shrinking), onto 8-bit RGB `image`.
void DrawImageFitted(Image& image, const Image& source, int x, int y, int w, int h);

class TextPainter {
 public:
  static Expected<std::unique_ptr<TextPainter>> Create();
  ~TextPainter();
  TextPainter(const TextPainter&) = delete;
  TextPainter& operator=(const TextPainter&) = delete;
  // UTF-8 text with its baseline at y, starting at x, `px` pixels high;
  // returns the advance in pixels.
  int Draw(Image& image, int x, int y, const std::string& text, int px, Rgb8 color);
  int Width(const std::string& text, int px);

 private:
  TextPainter() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace locstudio
