#include "bench/runner/previews.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace fcv {
namespace {

// Panels of a grid preview are separated by this many black columns.
constexpr int kPanelGap = 4;
// A value ramp from dark blue through green to yellow (display values, as PNG stores them).
constexpr std::array<std::array<float, 3>, 5> kRamp{{{0.07f, 0.04f, 0.33f}, {0.17f, 0.35f, 0.56f}, {0.13f, 0.57f, 0.55f},
                                                       {0.37f, 0.79f, 0.38f}, {0.99f, 0.91f, 0.14f}}};

std::array<float, 3> ramp(double t) {
  t = std::clamp(t, 0.0, 1.0) * double(kRamp.size() - 1);
  const std::size_t i = std::min(std::size_t(t), kRamp.size() - 2);
  const float f = float(t - double(i));
  std::array<float, 3> c{};
  for (int k = 0; k < 3; ++k) c[std::size_t(k)] = kRamp[i][std::size_t(k)] * (1 - f) + kRamp[i + 1][std::size_t(k)] * f;
  return c;
}

// A well-spread colour per cell ID (splitmix-style hash to three channels in [0.25, 1]).
std::array<float, 3> cell_colour(std::int32_t cell) {
  std::uint64_t z = std::uint64_t(std::uint32_t(cell)) + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return {0.25f + 0.75f * float(z & 0xFF) / 255.0f, 0.25f + 0.75f * float((z >> 8) & 0xFF) / 255.0f,
          0.25f + 0.75f * float((z >> 16) & 0xFF) / 255.0f};
}

void put(Image& im, int x, int y, const std::array<float, 3>& c) {
  float* p = im.at(x, y);
  p[0] = c[0], p[1] = c[1], p[2] = c[2], p[3] = 1;
}

Image grid_preview(const VoxelGrid& g) {
  const int nx = g.dims[0], ny = g.dims[1], k = g.dims[2] / 2;
  const int panels = 1 + int(g.arrays.size());
  Image im(panels * nx + (panels - 1) * kPanelGap, ny);
  auto slice_voxel = [&](int i, int j) { return g.index(i, j, k); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      if (const std::int32_t c = g.cell[slice_voxel(i, j)]; c != kOutsideCell) put(im, i, ny - 1 - j, cell_colour(c));
  // Arrays in their order, the DOI moved last.
  std::vector<const GridArray*> arrays;
  for (const auto& a : g.arrays)
    if (a.name != "doi") arrays.push_back(&a);
  if (const GridArray* doi = g.find("doi")) arrays.push_back(doi);
  for (std::size_t p = 0; p < arrays.size(); ++p) {
    const GridArray& a = *arrays[p];
    const std::size_t comps = std::size_t(std::max(a.components, 1));
    auto value = [&](std::size_t voxel) {
      if (comps == 1) return double(a.values[voxel]);
      double s = 0;
      for (std::size_t c = 0; c < comps; ++c) s += double(a.values[voxel * comps + c]) * double(a.values[voxel * comps + c]);
      return std::sqrt(s);
    };
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        if (const double v = value(slice_voxel(i, j)); std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    const int x0 = int(p + 1) * (nx + kPanelGap);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t v = slice_voxel(i, j);
        const double x = value(v);
        if (g.cell[v] == kOutsideCell || !std::isfinite(x)) continue;
        put(im, x0 + i, ny - 1 - j, ramp(hi > lo ? (x - lo) / (hi - lo) : 0.5));
      }
  }
  return im;
}

// Boxes outlined in white, one pixel wide, on a canvas spanning them (and the origin).
Image boxes_preview(const std::vector<Box>& boxes) {
  double w = 1, h = 1;
  for (const auto& b : boxes) w = std::max(w, b.x1), h = std::max(h, b.y1);
  constexpr int kMaxSide = 2048;
  const int W = std::min(kMaxSide, int(std::ceil(w)) + 1), H = std::min(kMaxSide, int(std::ceil(h)) + 1);
  Image im(W, H);
  const std::array<float, 3> white{1, 1, 1};
  auto px = [&](double x, double y) {
    const int xi = int(std::floor(x)), yi = int(std::floor(y));
    if (xi >= 0 && yi >= 0 && xi < W && yi < H) put(im, xi, yi, white);
  };
  for (const auto& b : boxes) {
    for (double x = b.x0; x <= b.x1; x += 1) px(x, b.y0), px(x, b.y1);
    for (double y = b.y0; y <= b.y1; y += 1) px(b.x0, y), px(b.x1, y);
  }
  return im;
}

}  // namespace

Image preview_picture(const RenderOutput& out) {
  if (!out.image.pixels.empty()) return out.image;
  if (!out.grid.cell.empty() && out.grid.cell.size() == out.grid.voxels()) return grid_preview(out.grid);
  if (!out.boxes.empty()) return boxes_preview(out.boxes);
  return {};
}

}  // namespace fcv
