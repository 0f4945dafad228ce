#include "accelerated/parcoords/frame_tiles.h"

#include "core/draw2d.h"
#include "core/parallel.h"

#include <cmath>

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

TileWork scanline_tile(const ParcoordsScene& s, const Tile& tile, const std::vector<std::vector<float>>& ys,
                       const std::vector<std::array<float, 4>>& rgba, std::vector<float>& acc) {
  const Layout& l = s.layout;
  const bool over = s.style.blend == Blend::Over;
  const float w = float(s.style.line_width);
  const std::vector<float>& yl = ys[std::size_t(tile.gap)];
  const std::vector<float>& yr = ys[std::size_t(tile.gap) + 1];
  const float x0 = float(l.axis_x[std::size_t(tile.gap)]), x1 = float(l.axis_x[std::size_t(tile.gap) + 1]);
  TileWork work;
  std::size_t n_touched = 0;
  for (std::size_t k = 0; k < rgba.size(); ++k) {
    if (std::isnan(yl[k]) || std::isnan(yr[k])) {
      ++work.skipped;
      continue;
    }
    const auto& c = rgba[k];
    ++work.drawn;
    draw2d::scanline_line_coverage(x0, yl[k], x1, yr[k], w, tile.x0, tile.x1, l.width, l.height, [&](int px, int py, float cov) {
      float* p = &acc[(std::size_t(py) * std::size_t(l.width) + std::size_t(px)) * 4];
      const float keep = over ? 1.0f - cov * c[3] : 1.0f;
      for (int i = 0; i < 4; ++i) p[i] = cov * c[std::size_t(i)] + keep * p[i];
      ++n_touched;
    });
  }
  work.touched = double(n_touched);
  return work;
}

std::vector<std::array<float, 4>> ordered_rgba(const Style& st, const std::vector<double>& doi, const std::vector<std::size_t>& order) {
  std::vector<std::array<float, 4>> rgba(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto c = line_rgba(st, doi[order[k]]);
    rgba[k] = {float(c[0]), float(c[1]), float(c[2]), float(c[3])};
  }
  return rgba;
}

Image scanline_image(const ParcoordsScene& s, const std::vector<float>& acc) {
  const Layout& l = s.layout;
  Image image(l.width, l.height);
  const bool over = s.style.blend == Blend::Over;
  for (std::size_t i = 0; i < acc.size(); i += 4) {
    if (over) {
      for (int k = 0; k < 4; ++k) image.pixels[i + std::size_t(k)] = acc[i + std::size_t(k)];
    } else {
      const auto v = density_tone_map(s.style, acc[i], acc[i + 1], acc[i + 2], acc[i + 3]);
      for (int k = 0; k < 4; ++k) image.pixels[i + std::size_t(k)] = float(v[std::size_t(k)]);
    }
  }
  finish_frame(s, image);
  return image;
}

}  // namespace fcv::parcoords
