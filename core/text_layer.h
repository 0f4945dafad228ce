// Text drawn into fcv images (SDOF layers, thesis §6.5.2: the file browser's names, the chess tutor's
// glyphs; process instruments, ch. 7; axis labels): a string rendered with FreeType in a TrueType font (text_layer.cpp says
// why not OpenImageIO's render_text), returned as a premultiplied RGBA layer cropped to the
// text's bounding box (the union of its glyphs' bitmaps) and where that box sits relative to
// the pen origin.
#pragma once
#include "core/image.h"

#include <array>
#include <filesystem>
#include <string>

namespace fcv {

// DejaVu Sans from Debian's fonts-dejavu-core: it has the Latin names and the chess glyphs
// U+2654..U+265F.
inline const std::filesystem::path kDefaultFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

struct TextLayer {
  Image layer;       // premultiplied RGBA, the text's bounding box
  int dx = 0, dy = 0;  // the layer's top-left pixel relative to the pen origin (left end of the baseline)
};

// `text` (UTF-8) at `font_size` pixels in `colour` (straight RGB and an opacity, each in
// [0, 1]). An empty text gives an empty layer. InputError naming the font file when it is
// missing or FreeType cannot read it.
TextLayer render_text_layer(const std::string& text, int font_size, const std::array<float, 4>& colour,
                            const std::filesystem::path& font = kDefaultFont);

// The bounding box size of `text` at `font_size` (width, height) without rendering it.
std::array<int, 2> text_extent(const std::string& text, int font_size, const std::filesystem::path& font = kDefaultFont);

}  // namespace fcv
