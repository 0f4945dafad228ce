// The reference generalized box filter (box_filter.h; TECHNIQUES.md §5, thesis §6.6 and
// Fig. 6.6 right): weights |[k - 1/2, k + 1/2] ∩ [-b/2, b/2]| / b, applied separably (rows,
// then columns) as direct weighted sums in double, the image zero outside the canvas. The row
// pass keeps its result in double; only the column pass rounds to float.
#include "reference/sdof/box_filter.h"

#include "core/parallel.h"
#include "reference/sdof/sdof_frame.h"

#include <algorithm>
#include <cmath>

namespace fcv::sdof {

namespace {
constexpr int kBoxFilterChannels = 4;
}  // namespace

std::vector<double> box_weights(double b) {
  const int reach = blur_reach(b);
  if (reach == 0) return {1.0};
  const double half = b / 2.0;
  std::vector<double> weights(std::size_t(2 * reach + 1));
  for (int k = -reach; k <= reach; ++k) {
    const double covered = std::min(double(k) + 0.5, half) - std::max(double(k) - 0.5, -half);
    weights[std::size_t(k + reach)] = std::max(0.0, covered) / b;
  }
  return weights;
}

void box_blur_reference(Image& canvas, double b) { box_blur_reference_parallel(canvas, b, 1); }

void box_blur_reference_parallel(Image& canvas, double b, int threads) {
  const int reach = blur_reach(b);
  const int w = canvas.width, h = canvas.height;
  if (reach == 0 || w == 0 || h == 0) return;  // b <= 1: the identity
  const std::vector<double> weights = box_weights(b);
  // Rows: each row of `rows` is written by one index.
  std::vector<double> rows(canvas.pixels.size(), 0.0);
  parallel_for(0, std::size_t(h), threads, [&](std::size_t yi) {
    const int y = int(yi);
    for (int x = 0; x < w; ++x) {
      double sum[kBoxFilterChannels] = {0, 0, 0, 0};
      for (int k = std::max(-reach, -x); k <= std::min(reach, w - 1 - x); ++k) {
        const float* p = canvas.at(x + k, y);
        const double wk = weights[std::size_t(k + reach)];
        for (int c = 0; c < kBoxFilterChannels; ++c) sum[c] += wk * double(p[c]);
      }
      double* out = &rows[(std::size_t(y) * std::size_t(w) + std::size_t(x)) * kBoxFilterChannels];
      std::copy(sum, sum + kBoxFilterChannels, out);
    }
  });
  // Columns: each column of the canvas is written by one index.
  parallel_for(0, std::size_t(w), threads, [&](std::size_t xi) {
    const int x = int(xi);
    for (int y = 0; y < h; ++y) {
      double sum[kBoxFilterChannels] = {0, 0, 0, 0};
      for (int k = std::max(-reach, -y); k <= std::min(reach, h - 1 - y); ++k) {
        const double* p = &rows[(std::size_t(y + k) * std::size_t(w) + std::size_t(x)) * kBoxFilterChannels];
        const double wk = weights[std::size_t(k + reach)];
        for (int c = 0; c < kBoxFilterChannels; ++c) sum[c] += wk * p[c];
      }
      float* out = canvas.at(x, y);
      for (int c = 0; c < kBoxFilterChannels; ++c) out[c] = float(sum[c]);
    }
  });
}

}  // namespace fcv::sdof
