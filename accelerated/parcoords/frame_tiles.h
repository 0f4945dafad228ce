// Pieces the fast parcoords variants share: the tiles a frame is split into (a gap's pixel
// columns cut into chunks; tiles own disjoint pixels, so any thread count gives the same image)
// and the rows' pixel heights on every axis in float.
#pragma once
#include "reference/parcoords/parcoords_scene.h"

#include <array>
#include <cstddef>
#include <vector>

namespace fcv::parcoords {

struct Tile {
  int gap = 0;
  int x0 = 0, x1 = 0;  // pixel columns [x0, x1)
};

// The tile width the fast variants split gaps into: wide enough to amortize a row's setup, narrow
// enough for a tile's accumulator rows to stay in cache and for two threads to share a gap.
constexpr int kTileColumns = 64;

// Every gap's columns in chunks of at most `chunk` columns, left to right.
std::vector<Tile> frame_tiles(const Layout& l, int chunk);

// Pixel height of each row on axis `a` (core/brush.h AxisMapping, parcoords_scene.h Layout) in
// float, in the order given (NaN for a missing cell).
std::vector<float> pixel_heights(const ParcoordsScene& s, std::size_t a, const std::vector<std::size_t>& rows, int threads);

// The scanline frame's work in one tile (scanline variant; incremental and progressive reuse it):
// every row k of `ys` (pixel heights per axis, in drawing order) with colour rgba[k] drawn by
// core/draw2d.h scanline_line_coverage clipped to the tile's columns, in order, into `acc` (4
// floats per pixel: over, dst = cov c + (1 - cov c_a) dst; density, dst += cov c). Rows with a
// NaN end are skipped. Returns {segments drawn, pixels touched, segments skipped}.
struct TileWork {
  double drawn = 0, touched = 0, skipped = 0;
};
TileWork scanline_tile(const ParcoordsScene& s, const Tile& tile, const std::vector<std::vector<float>>& ys,
                       const std::vector<std::array<float, 4>>& rgba, std::vector<float>& acc);

// Premultiplied float colours of the rows in `order` (parcoords_scene.h line_rgba).
std::vector<std::array<float, 4>> ordered_rgba(const Style& st, const std::vector<double>& doi, const std::vector<std::size_t>& order);

// The scanline frame's image from its accumulator (over: as is; density: density_tone_map), then
// the axes and background (finish_frame).
Image scanline_image(const ParcoordsScene& s, const std::vector<float>& acc);

}  // namespace fcv::parcoords
