// Variant "sat" of technique "sdof" (TECHNIQUES.md §5, thesis §6.6): the generalized box of size
// b from a summed-area table per canvas (fast_blur.h box_blur_sat), for frames with many
// distinct b — the table is built once per canvas whatever b is, and each output costs a fixed
// number of lookups.
//
// Why it is exact: with pixel k covering [k, k + 1), the integral I(u) of the piecewise-constant
// image is the cumulative sum C[k] at integers and linear in between; the box of pixel x is
// [x + 1/2 - b/2, x + 1/2 + b/2], and I(end) - I(start) gives whole interior samples once and
// the border samples by their covered fraction — box_weights' weights times b. In 2D the
// integral of the piecewise-constant image over a rectangle is the table interpolated
// bilinearly at its corners. Outside the canvas the image is zero: coordinates clip to [0, w].
//
// Rows of the table are cumulated by threads over rows, columns by threads over blocks of
// columns, outputs by threads over rows: each value written by one thread.
#include "accelerated/sdof/fast_blur.h"
#include "accelerated/sdof/sdof_variant.h"
#include "core/parallel.h"
#include "reference/sdof/box_filter.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

namespace fcv::sdof {

namespace sat_detail {

typedef double SatPixel __attribute__((vector_size(32)));  // RGBA cumulative sums in double
constexpr int kSatChannels = 4;
constexpr int kSatColumnBlock = 64;

// Where a clipped coordinate u in [0, n] falls between table entries: index i in [0, n - 1] and
// fraction f in [0, 1] with u = i + f.
struct Lerp {
  int index = 0;
  double fraction = 0;
};
Lerp lerp_at(double u, int n) {
  u = std::clamp(u, 0.0, double(n));
  const int i = std::min(int(std::floor(u)), n - 1);
  return {i, u - double(i)};
}

// The box's start and end for each output index 0..n-1: [i + 1/2 - b/2, i + 1/2 + b/2].
void box_ends(int n, double b, std::vector<Lerp>& start, std::vector<Lerp>& end) {
  start.resize(std::size_t(n));
  end.resize(std::size_t(n));
  for (int i = 0; i < n; ++i) {
    start[std::size_t(i)] = lerp_at(i + 0.5 - b / 2, n);
    end[std::size_t(i)] = lerp_at(i + 0.5 + b / 2, n);
  }
}

// out = a + f (b - a); vectors by reference (the same ABI with or without AVX enabled).
inline void mix_into(SatPixel& out, const SatPixel& a, const SatPixel& b, double f) { out = a + f * (b - a); }

}  // namespace sat_detail

void box_blur_sat(Image& canvas, double b, int threads) {
  using namespace sat_detail;
  const int w = canvas.width, h = canvas.height;
  if (w == 0 || h == 0 || box_weights(b).size() == 1) return;  // b <= 1: the identity
  const std::size_t stride = std::size_t(w) + 1;
  // table[y * stride + x] = sum of the pixels left of x and above y; row 0 and column 0 zero.
  // Kept by the calling thread between canvases (no allocation and page faults per blur). The
  // workers reach it through the reference: naming a thread_local inside the parallel bodies
  // would name each worker's own (empty) instance.
  thread_local std::vector<SatPixel> table_storage;
  std::vector<SatPixel>& table = table_storage;
  if (table.size() < stride * (std::size_t(h) + 1)) table.resize(stride * (std::size_t(h) + 1));
  std::fill(table.begin(), table.begin() + std::ptrdiff_t(stride), SatPixel{0, 0, 0, 0});
  parallel_for(0, std::size_t(h), threads, [&](std::size_t y) {
    SatPixel* row = &table[(y + 1) * stride];
    row[0] = SatPixel{0, 0, 0, 0};
    const float* in = canvas.at(0, int(y));
    for (int x = 0; x < w; ++x) {
      const float* p = in + std::size_t(x) * kSatChannels;
      row[x + 1] = row[x] + SatPixel{p[0], p[1], p[2], p[3]};
    }
  });
  const std::size_t blocks = (stride + kSatColumnBlock - 1) / kSatColumnBlock;
  parallel_for(0, blocks, threads, [&](std::size_t blk) {
    const std::size_t x0 = blk * kSatColumnBlock, x1 = std::min(stride, x0 + kSatColumnBlock);
    for (int y = 1; y <= h; ++y)
      for (std::size_t x = x0; x < x1; ++x) table[std::size_t(y) * stride + x] += table[std::size_t(y - 1) * stride + x];
  });
  std::vector<Lerp> x_start, x_end, y_start, y_end;
  box_ends(w, b, x_start, x_end);
  box_ends(h, b, y_start, y_end);
  const double scale = 1.0 / (b * b);
  parallel_for(0, std::size_t(h), threads, [&](std::size_t y) {
    // The integral over the output row's vertical extent, as a function of x at the entries.
    const Lerp top = y_start[y], bottom = y_end[y];
    const SatPixel* t0 = &table[std::size_t(top.index) * stride];
    const SatPixel* b0 = &table[std::size_t(bottom.index) * stride];
    std::vector<SatPixel> band(stride);
    for (std::size_t x = 0; x < stride; ++x) {
      SatPixel lower, upper;
      mix_into(lower, b0[x], b0[x + stride], bottom.fraction);
      mix_into(upper, t0[x], t0[x + stride], top.fraction);
      band[x] = lower - upper;
    }
    float* out = canvas.at(0, int(y));
    for (int x = 0; x < w; ++x) {
      const Lerp l = x_start[std::size_t(x)], r = x_end[std::size_t(x)];
      SatPixel right, left;
      mix_into(right, band[std::size_t(r.index)], band[std::size_t(r.index) + 1], r.fraction);
      mix_into(left, band[std::size_t(l.index)], band[std::size_t(l.index) + 1], l.fraction);
      const SatPixel v = scale * (right - left);
      for (int c = 0; c < kSatChannels; ++c) out[std::size_t(x) * kSatChannels + std::size_t(c)] = float(v[c]);
    }
  });
}

namespace sat_detail {

class SdofSat : public SdofBlurVariant {
 protected:
  BoxBlur box_blur() override {
    return [this](Image& canvas, double b) { box_blur_sat(canvas, b, threads_); };
  }
};

}  // namespace sat_detail

FCV_REGISTER_VARIANT_FOR_MODES(sdof_sat, "sdof", "sat",
                               "summed-area table in double per canvas, four bilinear lookups per pixel (exact for any b)",
                               false, std::vector<std::string>{"render"}, [] { return std::make_unique<sat_detail::SdofSat>(); });

}  // namespace fcv::sdof
