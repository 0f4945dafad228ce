#include "accelerated/parcoords/frame_tiles.h"

#include "core/parallel.h"

#include <algorithm>

namespace fcv::parcoords {

std::vector<Tile> frame_tiles(const Layout& l, int chunk) {
  std::vector<Tile> tiles;
  for (int g = 0; g < l.gaps(); ++g)
    for (int x = l.axis_x[std::size_t(g)]; x < l.axis_x[std::size_t(g) + 1]; x += chunk)
      tiles.push_back({g, x, std::min(x + chunk, l.axis_x[std::size_t(g) + 1])});
  return tiles;
}

std::vector<float> pixel_heights(const ParcoordsScene& s, std::size_t a, const std::vector<std::size_t>& rows, int threads) {
  std::vector<float> out(rows.size());
  constexpr std::size_t kBlock = 1 << 15;
  parallel_for(0, (rows.size() + kBlock - 1) / kBlock, threads, [&](std::size_t b) {
    for (std::size_t k = b * kBlock; k < std::min(rows.size(), (b + 1) * kBlock); ++k) out[k] = float(s.layout.pixel_y(s.y(a, rows[k])));
  });
  return out;
}

}  // namespace fcv::parcoords
