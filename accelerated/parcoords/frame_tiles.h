// Pieces the fast parcoords variants share: the tiles a frame is split into (a gap's pixel
// columns cut into chunks; tiles own disjoint pixels, so any thread count gives the same image)
// and the rows' pixel heights on every axis in float.
#pragma once
#include "reference/parcoords/parcoords_scene.h"

#include <cstddef>
#include <vector>

namespace fcv::parcoords {

struct Tile {
  int gap = 0;
  int x0 = 0, x1 = 0;  // pixel columns [x0, x1)
};

// Every gap's columns in chunks of at most `chunk` columns, left to right.
std::vector<Tile> frame_tiles(const Layout& l, int chunk);

// Pixel height of each row on axis `a` (core/brush.h AxisMapping, parcoords_scene.h Layout) in
// float, in the order given (NaN for a missing cell).
std::vector<float> pixel_heights(const ParcoordsScene& s, std::size_t a, const std::vector<std::size_t>& rows, int threads);

}  // namespace fcv::parcoords
