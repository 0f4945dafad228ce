#include "core/metrics.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace fcv {

double psnr_from_rmse(double rmse) {
  if (std::isnan(rmse)) return rmse;  // a NaN error is no error-free image
  return rmse > 0 ? 20.0 * std::log10(1.0 / rmse) : std::numeric_limits<double>::infinity();
}

// Mean SSIM of one channel (Wang, Bovik, Sheikh, Simoncelli 2004): Gaussian window 11x11,
// sigma 1.5, computed with separable filtering; the window is truncated at the border and
// renormalized.
static double ssim_channel(const Image& a, const Image& b, int ch) {
  const int w = a.width, h = a.height;
  const int R = 5;
  double kernel[2 * R + 1], ksum = 0;
  for (int i = -R; i <= R; ++i) ksum += kernel[i + R] = std::exp(-(i * i) / (2 * 1.5 * 1.5));
  for (double& k : kernel) k /= ksum;
  const std::size_t n = std::size_t(w) * h;
  std::vector<double> x(n), y(n);
  for (std::size_t p = 0; p < n; ++p) {
    x[p] = a.pixels[p * 4 + ch];
    y[p] = b.pixels[p * 4 + ch];
  }
  // Five filtered maps: mu_x, mu_y, E[x^2], E[y^2], E[xy]
  auto blur = [&](const std::vector<double>& in) {
    std::vector<double> tmp(n), out(n);
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c) {
        double s = 0, ws = 0;
        for (int i = -R; i <= R; ++i) {
          const int cc = c + i;
          if (cc < 0 || cc >= w) continue;
          s += kernel[i + R] * in[std::size_t(r) * w + cc];
          ws += kernel[i + R];
        }
        tmp[std::size_t(r) * w + c] = s / ws;
      }
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c) {
        double s = 0, ws = 0;
        for (int i = -R; i <= R; ++i) {
          const int rr = r + i;
          if (rr < 0 || rr >= h) continue;
          s += kernel[i + R] * tmp[std::size_t(rr) * w + c];
          ws += kernel[i + R];
        }
        out[std::size_t(r) * w + c] = s / ws;
      }
    return out;
  };
  std::vector<double> xx(n), yy(n), xy(n);
  for (std::size_t p = 0; p < n; ++p) {
    xx[p] = x[p] * x[p];
    yy[p] = y[p] * y[p];
    xy[p] = x[p] * y[p];
  }
  const auto mx = blur(x), my = blur(y), sxx = blur(xx), syy = blur(yy), sxy = blur(xy);
  const double C1 = 0.01 * 0.01, C2 = 0.03 * 0.03;
  double total = 0;
  for (std::size_t p = 0; p < n; ++p) {
    const double vx = sxx[p] - mx[p] * mx[p], vy = syy[p] - my[p] * my[p], cxy = sxy[p] - mx[p] * my[p];
    total += ((2 * mx[p] * my[p] + C1) * (2 * cxy + C2)) / ((mx[p] * mx[p] + my[p] * my[p] + C1) * (vx + vy + C2));
  }
  return total / double(n);
}

ImageError compare_images(const Image& reference, const Image& test) {
  if (reference.width != test.width || reference.height != test.height)
    throw InputError("image comparison: sizes differ (" + std::to_string(reference.width) + "x" +
                     std::to_string(reference.height) + " and " + std::to_string(test.width) + "x" +
                     std::to_string(test.height) + ")");
  ImageError e;
  const std::size_t n = std::size_t(reference.width) * reference.height;
  if (n == 0) return e;
  double sum = 0, mx = 0;
  for (std::size_t p = 0; p < n; ++p)
    for (int c = 0; c < 3; ++c) {
      const double d = double(reference.pixels[p * 4 + c]) - double(test.pixels[p * 4 + c]);
      sum += d * d;
      mx = std::isnan(d) || std::isnan(mx) ? NAN : std::max(mx, std::abs(d));  // std::max drops a NaN
    }
  e.rmse = std::sqrt(sum / double(n * 3));
  e.psnr_db = psnr_from_rmse(e.rmse);
  e.max_abs = mx;
  e.ssim = (ssim_channel(reference, test, 0) + ssim_channel(reference, test, 1) + ssim_channel(reference, test, 2)) / 3.0;
  return e;
}

}  // namespace fcv
