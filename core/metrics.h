// Image error metrics, on RGB of premultiplied linear RGBA images (i.e. composited over
// black, CONTRACT.md "Result files"), peak value 1.
#pragma once
#include "core/image.h"

namespace fcv {

struct ImageError {
  double rmse = 0;      // sqrt(mean over pixels and R,G,B of (a - b)^2)
  double psnr_db = 0;   // 20 log10(1 / rmse); +inf for identical images (reported as 999 in JSON); NaN when a value is NaN
  double ssim = 1;      // mean SSIM (Wang et al. 2004; 11x11 Gaussian window, sigma 1.5, K1 0.01, K2 0.03), averaged over R, G, B
  double max_abs = 0;   // largest |a - b| over pixels and R, G, B; NaN when any difference is NaN
};

// Throws InputError if sizes differ.
ImageError compare_images(const Image& reference, const Image& test);
double psnr_from_rmse(double rmse);

}  // namespace fcv
