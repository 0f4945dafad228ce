// Text layers (text_layer.h) by FreeType: the UTF-8 text decoded to code points, each glyph
// rendered 8-bit anti-aliased (FT_LOAD_RENDER) at the pen position and advanced by its advance
// (no kerning), the coverage c of overlapping glyphs combined by `over` (c_total = c + c_prev
// (1 - c)); the layer is colour * opacity * c_total, opacity * c_total: premultiplied.
//
// Why not OpenImageIO's ImageBufAlgo::render_text: OIIO 2.4 here draws the font's .notdef box
// for every character beyond U+07FF (measured: U+2192, U+2500 and the chess symbols U+2654..
// U+265F all give the same box, while 'A' and U+00E9 render), so the chess tutor's glyphs would
// be lost. FreeType is what OIIO uses underneath, called directly.
#include "core/text_layer.h"

#include "core/error.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <climits>
#include <map>
#include <mutex>
#include <vector>

namespace fcv {

namespace text_layer_detail {

constexpr double kFreeTypeUnitsPerPixel = 64.0;  // FreeType's 26.6 fixed point

// The code points of UTF-8 text; a malformed byte becomes U+FFFD.
std::vector<char32_t> decode_utf8(const std::string& s) {
  std::vector<char32_t> out;
  for (std::size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    const int extra = c < 0x80 ? 0 : (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xE ? 2 : (c >> 3) == 0x1E ? 3 : -1;
    if (extra < 0 || i + std::size_t(extra) >= s.size() + (extra == 0)) {  // unknown lead byte, or cut short
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    char32_t cp = extra == 0 ? c : c & (0x3F >> extra);
    bool ok = true;
    for (int k = 1; k <= extra; ++k) {
      const unsigned char d = static_cast<unsigned char>(s[i + std::size_t(k)]);
      ok &= (d & 0xC0) == 0x80;
      cp = (cp << 6) | (d & 0x3F);
    }
    out.push_back(ok ? cp : char32_t(0xFFFD));
    i += ok ? std::size_t(extra) + 1 : 1;
  }
  return out;
}

// One FreeType library and one face per font file for the process; FreeType faces are not
// thread-safe, so every use holds the mutex (text is drawn while a frame is built, not timed).
struct Fonts {
  std::mutex mutex;
  FT_Library library = nullptr;
  std::map<std::string, FT_Face> faces;
  ~Fonts() {
    for (auto& [path, face] : faces) FT_Done_Face(face);
    if (library) FT_Done_FreeType(library);
  }
  FT_Face face(const std::filesystem::path& font) {
    if (!std::filesystem::is_regular_file(font))
      fail_input(font.string(), "font file not found (install Debian's fonts-dejavu-core, or name another TrueType font)");
    if (!library && FT_Init_FreeType(&library) != 0) fail_input(font.string(), "FreeType did not initialise");
    const auto it = faces.find(font.string());
    if (it != faces.end()) return it->second;
    FT_Face f = nullptr;
    if (FT_New_Face(library, font.c_str(), 0, &f) != 0) fail_input(font.string(), "FreeType could not read the font");
    faces[font.string()] = f;
    return f;
  }
};

Fonts& fonts() {
  static Fonts instance;
  return instance;
}

struct Glyph {
  int left = 0, top = 0;  // the bitmap's top-left relative to the pen origin (y down)
  int width = 0, rows = 0;
  std::vector<unsigned char> coverage;
};

// Every glyph of the text placed along the baseline (pen origin at 0, 0), under the font lock.
std::vector<Glyph> layout(const std::string& text, int font_size, const std::filesystem::path& font) {
  Fonts& f = fonts();
  std::lock_guard<std::mutex> lock(f.mutex);
  FT_Face face = f.face(font);
  if (FT_Set_Pixel_Sizes(face, 0, FT_UInt(std::max(1, font_size))) != 0) fail_input(font.string(), "FreeType cannot scale the font");
  std::vector<Glyph> glyphs;
  long pen = 0;  // 26.6
  for (char32_t cp : decode_utf8(text)) {
    if (FT_Load_Char(face, FT_ULong(cp), FT_LOAD_RENDER) != 0) continue;
    const FT_GlyphSlot g = face->glyph;
    Glyph out;
    out.left = int(pen / long(kFreeTypeUnitsPerPixel)) + g->bitmap_left;
    out.top = -g->bitmap_top;
    out.width = int(g->bitmap.width);
    out.rows = int(g->bitmap.rows);
    out.coverage.resize(std::size_t(out.width) * std::size_t(out.rows));
    for (int y = 0; y < out.rows; ++y)
      for (int x = 0; x < out.width; ++x)
        out.coverage[std::size_t(y) * std::size_t(out.width) + std::size_t(x)] = g->bitmap.buffer[y * g->bitmap.pitch + x];
    pen += g->advance.x;
    glyphs.push_back(std::move(out));
  }
  return glyphs;
}

struct Bounds {
  int x0 = INT_MAX, y0 = INT_MAX, x1 = INT_MIN, y1 = INT_MIN;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
};

Bounds bounds_of(const std::vector<Glyph>& glyphs) {
  Bounds b;
  for (const auto& g : glyphs) {
    if (g.width == 0 || g.rows == 0) continue;
    b.x0 = std::min(b.x0, g.left), b.y0 = std::min(b.y0, g.top);
    b.x1 = std::max(b.x1, g.left + g.width), b.y1 = std::max(b.y1, g.top + g.rows);
  }
  return b;
}

}  // namespace text_layer_detail

std::array<int, 2> text_extent(const std::string& text, int font_size, const std::filesystem::path& font) {
  const text_layer_detail::Bounds b = text_layer_detail::bounds_of(text_layer_detail::layout(text, font_size, font));
  if (b.empty()) return {0, 0};
  return {b.x1 - b.x0, b.y1 - b.y0};
}

TextLayer render_text_layer(const std::string& text, int font_size, const std::array<float, 4>& colour,
                            const std::filesystem::path& font) {
  using namespace text_layer_detail;
  const std::vector<Glyph> glyphs = layout(text, font_size, font);
  const Bounds b = bounds_of(glyphs);
  TextLayer out;
  if (b.empty()) return out;
  const int w = b.x1 - b.x0, h = b.y1 - b.y0;
  std::vector<float> coverage(std::size_t(w) * std::size_t(h), 0.0f);
  constexpr float kFullCoverage = 255.0f;
  for (const auto& g : glyphs)
    for (int y = 0; y < g.rows; ++y)
      for (int x = 0; x < g.width; ++x) {
        const float c = float(g.coverage[std::size_t(y) * std::size_t(g.width) + std::size_t(x)]) / kFullCoverage;
        float& t = coverage[std::size_t(g.top + y - b.y0) * std::size_t(w) + std::size_t(g.left + x - b.x0)];
        t = c + t * (1.0f - c);
      }
  out.layer = Image(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float a = colour[3] * coverage[std::size_t(y) * std::size_t(w) + std::size_t(x)];
      float* p = out.layer.at(x, y);
      for (int i = 0; i < 3; ++i) p[i] = colour[std::size_t(i)] * a;
      p[3] = a;
    }
  out.dx = b.x0;
  out.dy = b.y0;
  return out;
}

}  // namespace fcv
