#pragma once
// INTERNAL to engine/render: text for labels, legend and title. FreeType
// rasterizes DejaVu Sans (bundled: resources/fonts, compiled in) into one glyph atlas
// per pixel size (ASCII, Latin-1, Greek and a few symbols); text is drawn as
// textured quads at whole pixels, 1 texel per pixel.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/core/status.h"
#include "engine/render/draw_list.h"

namespace locstudio {

struct GlFunctions;

struct TextExtent {
  float width = 0.0f;
  float ascent = 0.0f;   // above the baseline
  float descent = 0.0f;  // below the baseline (positive)
  float height() const { return ascent + descent; }
};

class TextRenderer {
 public:
  // The font: the file `font_path` when not empty, else the bundled DejaVu
  // Sans (no file is read: the program carries it).
  static Expected<std::unique_ptr<TextRenderer>> Create(const GlFunctions* gl, const std::string& font_path);
  ~TextRenderer();
  TextRenderer(const TextRenderer&) = delete;
  TextRenderer& operator=(const TextRenderer&) = delete;

  // UTF-8; characters outside the atlas are drawn as '?'.
  TextExtent Measure(const std::string& text, float px);
  // Draws in pixel coordinates of a width x height viewport (blending on).
  Status Draw(const std::vector<TextItem>& items, int width_px, int height_px);

 private:
  TextRenderer() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// UTF-8 -> code points; invalid bytes become U+FFFD.
std::vector<char32_t> DecodeUtf8(const std::string& text);

}  // namespace locstudio
