// Variant "quarter" of technique "sdof": the 2001 quarter method (thesis §6.6, TECHNIQUES.md §5)
// — for b > kQuarterMinBlur the canvas is averaged down over 2 x 2 blocks (x1/4 of the pixels),
// blurred there with b / 2 by the running sums, and upscaled bilinearly; for smaller b the
// running sums at full resolution (fast_blur.h box_blur_quarter). The downscale is itself a box
// of size 2 and the bilinear upscale a tent of width 2 (in full-resolution pixels), so the
// result is the exact box smoothed further and shifted by the block grid: its error against the
// reference changes with b, which is what the sdof suite charts.
//
// Downscale: low (i, j) = the mean of full pixels 2i, 2i + 1 (x) by 2j, 2j + 1 (y), a missing
// pixel past an odd edge counting as zero (the canvas is zero outside). Upscale: full pixel x
// reads the low image at (x + 1/2) / 2 - 1/2 (low sample i is centred on full 2i + 1), clamped
// to the low image's edge samples. Threads over rows in each step.
#include "accelerated/sdof/fast_blur.h"
#include "accelerated/sdof/sdof_variant.h"
#include "core/parallel.h"

#include <algorithm>
#include <cmath>
#include <memory>

namespace fcv::sdof {

namespace quarter_detail {

constexpr int kQuarterChannels = 4;
constexpr int kQuarterFactor = 2;  // per side

Image downscale_half(const Image& full, int threads) {
  Image low((full.width + 1) / kQuarterFactor, (full.height + 1) / kQuarterFactor);
  parallel_for(0, std::size_t(low.height), threads, [&](std::size_t j) {
    for (int i = 0; i < low.width; ++i) {
      float sum[kQuarterChannels] = {0, 0, 0, 0};
      for (int dy = 0; dy < kQuarterFactor; ++dy)
        for (int dx = 0; dx < kQuarterFactor; ++dx) {
          const int x = kQuarterFactor * i + dx, y = kQuarterFactor * int(j) + dy;
          if (x >= full.width || y >= full.height) continue;
          const float* p = full.at(x, y);
          for (int c = 0; c < kQuarterChannels; ++c) sum[c] += p[c];
        }
      float* o = low.at(i, int(j));
      for (int c = 0; c < kQuarterChannels; ++c) o[c] = sum[c] / float(kQuarterFactor * kQuarterFactor);
    }
  });
  return low;
}

// Bilinear sample position of full-resolution index x in a low-resolution axis of n samples.
struct UpSample {
  int i0 = 0, i1 = 0;
  float f = 0;
};
UpSample up_sample(int x, int n) {
  const double s = (x + 0.5) / kQuarterFactor - 0.5;
  const int i0 = int(std::floor(s));
  UpSample u;
  u.f = float(s - i0);
  u.i0 = std::clamp(i0, 0, n - 1);
  u.i1 = std::clamp(i0 + 1, 0, n - 1);
  return u;
}

void upscale_into(const Image& low, Image& full, int threads) {
  std::vector<UpSample> xs(std::size_t(full.width));
  for (int x = 0; x < full.width; ++x) xs[std::size_t(x)] = up_sample(x, low.width);
  parallel_for(0, std::size_t(full.height), threads, [&](std::size_t y) {
    const UpSample v = up_sample(int(y), low.height);
    float* o = full.at(0, int(y));
    for (int x = 0; x < full.width; ++x) {
      const UpSample& u = xs[std::size_t(x)];
      const float *a = low.at(u.i0, v.i0), *b = low.at(u.i1, v.i0), *c = low.at(u.i0, v.i1), *d = low.at(u.i1, v.i1);
      for (int k = 0; k < kQuarterChannels; ++k) {
        const float top = a[k] + u.f * (b[k] - a[k]), bottom = c[k] + u.f * (d[k] - c[k]);
        o[std::size_t(x) * kQuarterChannels + std::size_t(k)] = top + v.f * (bottom - top);
      }
    }
  });
}

}  // namespace quarter_detail

void box_blur_quarter(Image& canvas, double b, int threads) {
  using namespace quarter_detail;
  if (b <= kQuarterMinBlur || canvas.width == 0 || canvas.height == 0) {
    box_blur_running_sums(canvas, b, threads);
    return;
  }
  Image low = downscale_half(canvas, threads);
  box_blur_running_sums(low, b / kQuarterFactor, threads);
  upscale_into(low, canvas, threads);
}

namespace quarter_detail {

class SdofQuarter : public SdofBlurVariant {
 protected:
  BoxBlur box_blur() override {
    return [this](Image& canvas, double b) { box_blur_quarter(canvas, b, threads_); };
  }
};

}  // namespace quarter_detail

FCV_REGISTER_VARIANT_FOR_MODES(sdof_quarter, "sdof", "quarter",
                               "the 2001 quarter method: for b > 20 downscale x1/4, running sums of b/2, bilinear upscale",
                               false, std::vector<std::string>{"render"},
                               [] { return std::make_unique<quarter_detail::SdofQuarter>(); });

}  // namespace fcv::sdof
