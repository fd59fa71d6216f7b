#include "engine/render/text.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <unordered_map>

#include "engine/render/gl_functions.h"
#include "engine/render/gl_program.h"
#include "engine/render/shaders.h"
#include "resources/embedded.h"

namespace locstudio {
namespace {

constexpr int kAtlasWidth = 512;
constexpr const char* kBundledFont = "fonts/DejaVuSans.ttf";

struct Glyph {
  int x = 0, y = 0, w = 0, h = 0;  // in the atlas
  int left = 0, top = 0;           // bitmap offset from the pen (top: above the baseline)
  float advance = 0.0f;
};

struct Atlas {
  int height = 0;
  std::vector<std::uint8_t> pixels;  // kAtlasWidth x height, row 0 first
  std::unordered_map<char32_t, Glyph> glyphs;
  float ascent = 0.0f, descent = 0.0f;
  GLuint texture = 0;
  bool uploaded = false;
};

std::vector<char32_t> AtlasCharset() {
  std::vector<char32_t> cs;
  for (char32_t c = 32; c < 127; ++c) cs.push_back(c);
  for (char32_t c = 160; c < 256; ++c) cs.push_back(c);
  for (char32_t c = 0x391; c <= 0x3C9; ++c) cs.push_back(c);
  for (char32_t c :
       {0x2013, 0x2014, 0x2022, 0x2026, 0x2190, 0x2191, 0x2192, 0x2193, 0x2212, 0x2248, 0x2264, 0x2265, 0xFFFD}) {
    cs.push_back(c);
  }
  return cs;
}

}  // namespace

std::vector<char32_t> DecodeUtf8(const std::string& text) {
  std::vector<char32_t> out;
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = s[i];
    int len = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    if (len == 0 || i + static_cast<std::size_t>(len) > n) {
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    char32_t cp = len == 1 ? c : len == 2 ? (c & 0x1f) : len == 3 ? (c & 0x0f) : (c & 0x07);
    bool ok = true;
    for (int k = 1; k < len; ++k) {
      const unsigned char cc = s[i + static_cast<std::size_t>(k)];
      if ((cc >> 6) != 2) ok = false;
      cp = (cp << 6) | (cc & 0x3f);
    }
    out.push_back(ok ? cp : 0xFFFD);
    i += ok ? static_cast<std::size_t>(len) : 1;
  }
  return out;
}

struct TextRenderer::Impl {
  const GlFunctions* gl = nullptr;
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  std::map<int, Atlas> atlases;
  GlProgram program;
  VertexStream stream;
  std::vector<float> vertices;

  ~Impl() {
    if (gl != nullptr) {
      for (auto& [px, atlas] : atlases) {
        if (atlas.texture != 0) gl->DeleteTextures(1, &atlas.texture);
      }
      program.Destroy(*gl);
      stream.Destroy(*gl);
    }
    if (face != nullptr) FT_Done_Face(face);
    if (library != nullptr) FT_Done_FreeType(library);
  }

  Atlas& AtlasFor(int px) {
    auto it = atlases.find(px);
    if (it != atlases.end()) return it->second;
    Atlas& atlas = atlases[px];
    FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(px));
    atlas.ascent = static_cast<float>(face->size->metrics.ascender) / 64.0f;
    atlas.descent = -static_cast<float>(face->size->metrics.descender) / 64.0f;
    int pen_x = 1, pen_y = 1, row_h = 0;
    std::vector<std::pair<char32_t, std::vector<std::uint8_t>>> bitmaps;
    for (char32_t c : AtlasCharset()) {
      const FT_UInt index = FT_Get_Char_Index(face, c);
      if (index == 0 && c != 0xFFFD) continue;
      if (FT_Load_Glyph(face, index, FT_LOAD_RENDER | FT_LOAD_TARGET_LIGHT) != 0) continue;
      const FT_GlyphSlot slot = face->glyph;
      Glyph g;
      g.w = static_cast<int>(slot->bitmap.width);
      g.h = static_cast<int>(slot->bitmap.rows);
      g.left = slot->bitmap_left;
      g.top = slot->bitmap_top;
      g.advance = static_cast<float>(slot->advance.x) / 64.0f;
      if (pen_x + g.w + 1 > kAtlasWidth) {
        pen_x = 1;
        pen_y += row_h + 1;
        row_h = 0;
      }
      g.x = pen_x;
      g.y = pen_y;
      pen_x += g.w + 1;
      row_h = std::max(row_h, g.h);
      std::vector<std::uint8_t> bmp(static_cast<std::size_t>(g.w) * static_cast<std::size_t>(g.h));
      for (int r = 0; r < g.h; ++r) {
        const unsigned char* src = slot->bitmap.buffer + static_cast<std::ptrdiff_t>(r) * slot->bitmap.pitch;
        std::copy(src, src + g.w, bmp.begin() + static_cast<std::ptrdiff_t>(r) * g.w);
      }
      bitmaps.emplace_back(c, std::move(bmp));
      atlas.glyphs[c] = g;
    }
    atlas.height = pen_y + row_h + 1;
    atlas.pixels.assign(static_cast<std::size_t>(kAtlasWidth) * static_cast<std::size_t>(atlas.height), 0);
    for (const auto& [c, bmp] : bitmaps) {
      const Glyph& g = atlas.glyphs[c];
      for (int r = 0; r < g.h; ++r) {
        std::copy(bmp.begin() + static_cast<std::ptrdiff_t>(r) * g.w,
                  bmp.begin() + static_cast<std::ptrdiff_t>(r + 1) * g.w,
                  atlas.pixels.begin() + static_cast<std::ptrdiff_t>(g.y + r) * kAtlasWidth + g.x);
      }
    }
    return atlas;
  }

  const Glyph* Find(Atlas& atlas, char32_t c) {
    auto it = atlas.glyphs.find(c);
    if (it == atlas.glyphs.end()) it = atlas.glyphs.find(U'?');
    return it == atlas.glyphs.end() ? nullptr : &it->second;
  }

  void Upload(Atlas& atlas) {
    if (atlas.uploaded) return;
    gl->GenTextures(1, &atlas.texture);
    gl->BindTexture(GL_TEXTURE_2D, atlas.texture);
    gl->PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl->PixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    gl->PixelStorei(GL_UNPACK_SKIP_PIXELS, 0);
    gl->PixelStorei(GL_UNPACK_SKIP_ROWS, 0);
    gl->TexImage2D(GL_TEXTURE_2D, 0, GL_R8, kAtlasWidth, atlas.height, 0, GL_RED, GL_UNSIGNED_BYTE,
                   atlas.pixels.data());
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    atlas.uploaded = true;
  }
};

namespace {

// The face: the bundled DejaVu Sans (resources/fonts, compiled in), or
// the file the caller named.
Status OpenFace(FT_Library library, const std::string& font_path, FT_Face* face) {
  if (font_path.empty()) {
    const std::string_view ttf = resources::Find(kBundledFont);
    if (ttf.empty()) return Status(StatusCode::kInternal, std::string("text: ") + kBundledFont + " is not embedded");
    if (FT_New_Memory_Face(library, reinterpret_cast<const FT_Byte*>(ttf.data()), static_cast<FT_Long>(ttf.size()), 0,
                           face) != 0) {
      return Status(StatusCode::kInternal, std::string("text: FreeType cannot read the bundled ") + kBundledFont);
    }
    return Status::Ok();
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(font_path, ec)) return NotFound("text: font file " + font_path + " not found");
  if (FT_New_Face(library, font_path.c_str(), 0, face) != 0) {
    return ParseError(font_path, 0, "not a font FreeType can read");
  }
  return Status::Ok();
}

}  // namespace

Expected<std::unique_ptr<TextRenderer>> TextRenderer::Create(const GlFunctions* gl, const std::string& font_path) {
  std::unique_ptr<TextRenderer> text(new TextRenderer());
  text->impl_ = std::make_unique<Impl>();
  Impl& im = *text->impl_;
  if (FT_Init_FreeType(&im.library) != 0) return Status(StatusCode::kInternal, "text: FreeType does not start");
  LS_RETURN_IF_ERROR(OpenFace(im.library, font_path, &im.face));
  if (gl != nullptr) {
    LS_ASSIGN_OR_RETURN(im.program, GlProgram::Create(*gl, "text", Shader("text.vert"), Shader("text.frag")));
    im.gl = gl;
    im.stream.Init(*gl, {{0, 2, 0}, {1, 2, 2}, {2, 4, 4}}, 8);
  }
  return text;
}

TextRenderer::~TextRenderer() = default;

TextExtent TextRenderer::Measure(const std::string& text, float px) {
  Atlas& atlas = impl_->AtlasFor(std::max(4, static_cast<int>(std::lround(px))));
  TextExtent e;
  e.ascent = atlas.ascent;
  e.descent = atlas.descent;
  for (char32_t c : DecodeUtf8(text)) {
    if (const Glyph* g = impl_->Find(atlas, c)) e.width += g->advance;
  }
  return e;
}

Status TextRenderer::Draw(const std::vector<TextItem>& items, int width_px, int height_px) {
  Impl& im = *impl_;
  if (im.gl == nullptr || items.empty()) return Status::Ok();
  const GlFunctions& gl = *im.gl;
  std::map<int, std::vector<const TextItem*>> by_size;
  for (const TextItem& item : items) by_size[std::max(4, static_cast<int>(std::lround(item.px)))].push_back(&item);
  gl.UseProgram(im.program.id());
  gl.Uniform2f(im.program.Uniform(gl, "u_viewport"), static_cast<float>(width_px), static_cast<float>(height_px));
  gl.Uniform1i(im.program.Uniform(gl, "u_atlas"), 0);
  gl.ActiveTexture(GL_TEXTURE0);
  for (auto& [px, list] : by_size) {
    Atlas& atlas = im.AtlasFor(px);
    im.Upload(atlas);
    im.vertices.clear();
    const float iw = 1.0f / kAtlasWidth, ih = 1.0f / static_cast<float>(atlas.height);
    for (const TextItem* item : list) {
      float pen = std::round(item->top_left.x());
      const float baseline = std::round(item->top_left.y() + atlas.ascent);
      const Rgba& c = item->color;
      for (char32_t ch : DecodeUtf8(item->text)) {
        const Glyph* g = im.Find(atlas, ch);
        if (g == nullptr) continue;
        if (g->w > 0 && g->h > 0) {
          const float x0 = std::round(pen) + static_cast<float>(g->left), y0 = baseline - static_cast<float>(g->top);
          const float x1 = x0 + static_cast<float>(g->w), y1 = y0 + static_cast<float>(g->h);
          const float u0 = static_cast<float>(g->x) * iw, v0 = static_cast<float>(g->y) * ih;
          const float u1 = static_cast<float>(g->x + g->w) * iw, v1 = static_cast<float>(g->y + g->h) * ih;
          const float quad[6][4] = {{x0, y0, u0, v0}, {x1, y0, u1, v0}, {x1, y1, u1, v1},
                                    {x0, y0, u0, v0}, {x1, y1, u1, v1}, {x0, y1, u0, v1}};
          for (const auto& q : quad)
            im.vertices.insert(im.vertices.end(), {q[0], q[1], q[2], q[3], c.r, c.g, c.b, c.a});
        }
        pen += g->advance;
      }
    }
    if (im.vertices.empty()) continue;
    im.stream.UploadVertices(gl, im.vertices.data(), im.vertices.size() * sizeof(float));
    gl.BindTexture(GL_TEXTURE_2D, atlas.texture);
    im.stream.Bind(gl);
    gl.DrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(im.vertices.size() / 8));
  }
  gl.BindVertexArray(0);
  return gl.CheckError("text drawing");
}

}  // namespace locstudio
