// Shared by the fast-variant and peer tests of tests/sdof (accel_sdof_test.cpp,
// sdof_peer_test.cpp): random premultiplied canvases, the largest absolute difference of two
// images, PSNR against a reference, and the float error bound of a fast box filter.
#pragma once
#include "core/image.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <random>
#include <stdexcept>

namespace fcv::test::sdof_accel {

// A w x h canvas of premultiplied RGBA: alpha uniform in [0, 1], colour alpha * uniform [0, 1],
// with a zero band of random width along one random edge (objects' grown canvases have one).
inline Image random_canvas(std::mt19937& rng, int w, int h) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Image img(w, h);
  const int band = int(rng() % 4), edge = int(rng() % 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool empty = (edge == 0 && x < band) || (edge == 1 && y < band) || (edge == 2 && x >= w - band) || (edge == 3 && y >= h - band);
      if (empty) continue;
      float* p = img.at(x, y);
      p[3] = u(rng);
      for (int c = 0; c < 3; ++c) p[c] = p[3] * u(rng);
    }
  return img;
}

inline double max_abs_difference(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height) throw std::logic_error("max_abs_difference: sizes differ");
  double worst = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) worst = std::max(worst, std::abs(double(a.pixels[i]) - double(b.pixels[i])));
  return worst;
}

inline double max_abs_value(const Image& a) {
  double m = 0;
  for (float v : a.pixels) m = std::max(m, std::abs(double(v)));
  return m;
}

// PSNR in dB over all channels, peak 1 (premultiplied values in [0, 1]); infinity when equal.
inline double psnr_db(const Image& test, const Image& reference) {
  double se = 0;
  for (std::size_t i = 0; i < test.pixels.size(); ++i) {
    const double d = double(test.pixels[i]) - double(reference.pixels[i]);
    se += d * d;
  }
  if (se == 0) return INFINITY;
  return 10.0 * std::log10(double(test.pixels.size()) / se);
}

// A float path's bound: `ulps` units of FLT_EPSILON relative to the largest input value.
inline double float_bound(double ulps, const Image& input) { return ulps * FLT_EPSILON * max_abs_value(input); }

}  // namespace fcv::test::sdof_accel
