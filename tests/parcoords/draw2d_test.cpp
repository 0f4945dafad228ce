// The shared 2D rasterizer (core/draw2d.h): exact box-filtered coverage against integrals
// (a line's total coverage is length x width away from the border; an axis-aligned line's
// pixels are known by hand), and the float scanline against the exact coverage on random lines.
#include "core/draw2d.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace fcv::test {
namespace {

using draw2d::Point;

std::vector<double> exact_grid(Point a, Point b, double w, int W, int H, double x_lo = -1e9, double x_hi = 1e9) {
  std::vector<double> g(std::size_t(W) * std::size_t(H), 0.0);
  draw2d::exact_line_coverage(a, b, w, x_lo, x_hi, W, H, [&](int x, int y, double c) {
    EXPECT_GT(c, 0.0);
    EXPECT_LE(c, 1.0 + 1e-12);
    g[std::size_t(y) * std::size_t(W) + std::size_t(x)] += c;
  });
  return g;
}

std::vector<double> scanline_grid(Point a, Point b, double w, int W, int H, int x0 = 0, int x1 = 1 << 20) {
  std::vector<double> g(std::size_t(W) * std::size_t(H), 0.0);
  draw2d::scanline_line_coverage(float(a.x), float(a.y), float(b.x), float(b.y), float(w), x0, x1, W, H, [&](int x, int y, float c) {
    g[std::size_t(y) * std::size_t(W) + std::size_t(x)] += c;
  });
  return g;
}

double sum(const std::vector<double>& g) {
  double s = 0;
  for (double v : g) s += v;
  return s;
}

TEST(Draw2d, PolygonClipAndArea) {
  const auto sq = draw2d::box(0, 0, 2, 3);
  EXPECT_DOUBLE_EQ(sq.area(), 6);
  EXPECT_DOUBLE_EQ(draw2d::clip(sq, true, 0.5, true).area(), 1.5);
  EXPECT_DOUBLE_EQ(draw2d::clip(sq, false, 1, false).area(), 4);
  EXPECT_EQ(draw2d::clip(sq, true, -1, true).n, 0);
  const auto r = draw2d::line_rectangle({0, 0}, {3, 4}, 2);
  EXPECT_NEAR(r.area(), 10, 1e-12);  // length 5 x width 2
  EXPECT_EQ(draw2d::line_rectangle({1, 1}, {1, 1}, 2).n, 0);
  EXPECT_EQ(draw2d::line_rectangle({0, 0}, {1, 1}, 0).n, 0);
}

TEST(Draw2d, ExactCoverageIntegratesToLengthTimesWidth) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> pos(8, 56), width(0.05, 4);
  for (int i = 0; i < 200; ++i) {
    const Point a{pos(rng), pos(rng)}, b{pos(rng), pos(rng)};
    const double w = width(rng), len = std::hypot(b.x - a.x, b.y - a.y);
    EXPECT_NEAR(sum(exact_grid(a, b, w, 64, 64)), len * w, 1e-9 * (1 + len * w)) << "line " << i;
  }
  // clipped by the border: the part outside is lost (negative control for the integral)
  EXPECT_LT(sum(exact_grid({-10, 5}, {10, 5}, 2, 64, 64)), 0.6 * 20 * 2);
  EXPECT_NEAR(sum(exact_grid({-10, 5}, {10, 5}, 2, 64, 64)), 10 * 2, 1e-12);
}

TEST(Draw2d, ExactCoverageOfAnAxisAlignedLineByHand) {
  // y = 4.25, width 1.5: covers y in [3.5, 5.0]: row 3 half, row 4 full; x from 2.5 to 6
  const auto g = exact_grid({2.5, 4.25}, {6, 4.25}, 1.5, 10, 10);
  auto at = [&](int x, int y) { return g[std::size_t(y) * 10 + std::size_t(x)]; };
  EXPECT_NEAR(at(2, 3), 0.25, 1e-12);
  EXPECT_NEAR(at(2, 4), 0.5, 1e-12);
  EXPECT_NEAR(at(4, 3), 0.5, 1e-12);
  EXPECT_NEAR(at(4, 4), 1.0, 1e-12);
  EXPECT_NEAR(at(5, 4), 1.0, 1e-12);
  EXPECT_EQ(at(6, 4), 0.0);
  EXPECT_EQ(at(4, 5), 0.0);
  EXPECT_EQ(at(4, 2), 0.0);
  // a slab keeps only its columns: [3, 5)
  const auto s = exact_grid({2.5, 4.25}, {6, 4.25}, 1.5, 10, 10, 3, 5);
  EXPECT_NEAR(sum(s), 2 * 1.5, 1e-12);
  EXPECT_EQ(s[4 * 10 + 2], 0.0);
  EXPECT_EQ(s[4 * 10 + 5], 0.0);
}

TEST(Draw2d, ScanlineIsExactForAxisAlignedLinesAndConservesArea) {
  // away from its ends, a horizontal line's scanline coverage equals the exact one
  const auto e = exact_grid({0, 10.3}, {40, 10.3}, 1.7, 40, 20), f = scanline_grid({0, 10.3}, {40, 10.3}, 1.7, 40, 20);
  for (std::size_t i = 0; i < e.size(); ++i) EXPECT_NEAR(f[i], e[i], 2e-6) << i;
  // a slanted line's columns sum to w / cos(phi), its vertical thickness, on average over the
  // sub-pixel offsets the columns sample (each column within 10%)
  const double w = 1.2, slope = 0.6, thickness = w * std::sqrt(1 + slope * slope);
  const auto g = scanline_grid({0, 5}, {40, 5 + 40 * slope}, w, 40, 40);
  double mean = 0;
  for (int x = 2; x < 37; ++x) {
    double col = 0;
    for (int y = 0; y < 40; ++y) col += g[std::size_t(y) * 40 + std::size_t(x)];
    EXPECT_NEAR(col, thickness, 0.1 * thickness) << "column " << x;
    mean += col / 35;
  }
  EXPECT_NEAR(mean, thickness, 0.01 * thickness);  // 35 columns: 7 periods of the offset pattern (slope 3/5)
}

// Fast against exact on random lines of random widths (stated bound: per line, the summed
// absolute difference is at most 35% of the line's area plus 1.5 pixels (the end caps), and the
// root-mean-square difference over the pixels of a line at least 16 pixels long below 0.3; measured 0.246).
TEST(Draw2d, ScanlineAgainstExactOnRandomLines) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> pos(4, 60), width(0.5, 3);
  double worst_rms = 0, worst_diff = 0;
  for (int i = 0; i < 300; ++i) {
    const Point a{pos(rng), pos(rng)}, b{pos(rng), pos(rng)};
    const double w = width(rng), area = std::hypot(b.x - a.x, b.y - a.y) * w;
    const auto e = exact_grid(a, b, w, 64, 64), f = scanline_grid(a, b, w, 64, 64);
    double diff = 0, sq = 0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < e.size(); ++k) {
      diff += std::abs(e[k] - f[k]);
      if (e[k] > 0 || f[k] > 0) sq += (e[k] - f[k]) * (e[k] - f[k]), ++n;
    }
    const double rms = n ? std::sqrt(sq / double(n)) : 0;
    if (area / w >= 16) worst_rms = std::max(worst_rms, rms);
    EXPECT_LE(diff, 0.35 * area + 1.5 * (w + 1)) << "line " << i << " w " << w;
    if (area / w >= 16) {  // short lines: the end caps dominate (covered by the sum bound)
      EXPECT_LT(rms, 0.3) << "line " << i;
    }
    worst_diff = std::max(worst_diff, (diff - 1.5 * (w + 1)) / area);
  }
  // negative control: a line moved by one pixel is far outside the bound
  const auto e = exact_grid({5, 5}, {50, 30}, 1.5, 64, 64), f = scanline_grid({5, 6}, {50, 31}, 1.5, 64, 64);
  double diff = 0;
  for (std::size_t k = 0; k < e.size(); ++k) diff += std::abs(e[k] - f[k]);
  EXPECT_GT(diff, 0.35 * std::hypot(45, 25) * 1.5 + 1.5 * 2.5);
  std::printf("scanline vs exact over 300 random lines: worst rms %.4f, worst excess |diff| / area %.4f\n", worst_rms, worst_diff);
}

}  // namespace
}  // namespace fcv::test
