// Image error metrics (core/metrics.h) against hand-computed values, SSIM's defining cases,
// and OpenImageIO's own comparison (ImageBufAlgo::compare) on random images.
#include "core/error.h"
#include "core/metrics.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace fcv;

namespace {

Image filled(int w, int h, Eigen::Vector4f c) {
  Image im(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) im.set(x, y, c);
  return im;
}

Image random_image(int w, int h, unsigned seed) {
  Image im(w, h);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0, 1);
  for (float& v : im.pixels) v = u(rng);
  return im;
}

OIIO::ImageBuf to_buf(const Image& im) {
  OIIO::ImageBuf buf(OIIO::ImageSpec(im.width, im.height, 4, OIIO::TypeDesc::FLOAT));
  buf.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, im.pixels.data());
  return buf;
}

}  // namespace

TEST(Metrics, HandComputedTinyImage) {
  // 2x1 image; per-channel differences (R,G,B) = (0.1, 0, -0.2) and (0.3, 0, 0); alpha differs
  // too but fcv compares only RGB of premultiplied RGBA.
  Image a(2, 1), b(2, 1);
  a.set(0, 0, {0.5f, 0.5f, 0.5f, 1});
  b.set(0, 0, {0.4f, 0.5f, 0.7f, 0.2f});
  a.set(1, 0, {0.3f, 0, 0, 1});
  b.set(1, 0, {0, 0, 0, 0});
  const ImageError e = compare_images(a, b);
  // Differences computed in double from the float values, as fcv does.
  const double d[] = {double(0.5f) - double(0.4f), 0.0, double(0.5f) - double(0.7f), double(0.3f), 0, 0};
  double sum = 0;
  for (double x : d) sum += x * x;
  const double rmse = std::sqrt(sum / 6);
  EXPECT_NEAR(rmse, std::sqrt((0.01 + 0.04 + 0.09) / 6), 1e-7);
  EXPECT_NEAR(e.rmse, rmse, 1e-15);
  EXPECT_NEAR(e.psnr_db, 20 * std::log10(1 / rmse), 1e-12);
  EXPECT_NEAR(e.max_abs, double(0.3f), 1e-15);
}

TEST(Metrics, IdenticalImages) {
  const Image a = random_image(23, 17, 1);
  const ImageError e = compare_images(a, a);
  EXPECT_EQ(e.rmse, 0);
  EXPECT_EQ(e.max_abs, 0);
  EXPECT_TRUE(std::isinf(e.psnr_db));
  EXPECT_NEAR(e.ssim, 1, 1e-12);
  // Alpha alone never counts.
  Image b = a;
  for (std::size_t p = 3; p < b.pixels.size(); p += 4) b.pixels[p] = 0;
  EXPECT_EQ(compare_images(a, b).rmse, 0);
  EXPECT_NEAR(compare_images(a, b).ssim, 1, 1e-12);
}

TEST(Metrics, PsnrFromRmse) {
  EXPECT_NEAR(psnr_from_rmse(0.1), 20, 1e-12);
  EXPECT_NEAR(psnr_from_rmse(0.01), 40, 1e-12);
  EXPECT_NEAR(psnr_from_rmse(1), 0, 1e-12);
  EXPECT_TRUE(std::isinf(psnr_from_rmse(0)));
}

TEST(Metrics, SsimOfConstantImagesIsTheLuminanceTerm) {
  // Constant images: every local variance and covariance is 0, so SSIM reduces to
  // (2 mu_x mu_y + C1) / (mu_x^2 + mu_y^2 + C1) per channel (Wang et al. 2004), C1 = 0.01^2.
  const Eigen::Vector4f ca(0.2f, 0.5f, 0.9f, 1), cb(0.3f, 0.5f, 0.1f, 1);
  const ImageError e = compare_images(filled(20, 15, ca), filled(20, 15, cb));
  const double C1 = 1e-4;
  double want = 0;
  for (int c = 0; c < 3; ++c) {
    const double x = ca[c], y = cb[c];
    want += (2 * x * y + C1) / (x * x + y * y + C1) / 3;
  }
  EXPECT_NEAR(e.ssim, want, 1e-9);
  EXPECT_NEAR(e.max_abs, double(0.9f) - double(0.1f), 1e-7);
}

TEST(Metrics, SsimDropsWithNoiseAndIsSymmetric) {
  const Image a = random_image(32, 32, 2);
  Image b = a;
  std::mt19937 rng(5);
  std::normal_distribution<float> n(0, 0.05f);
  for (std::size_t p = 0; p < b.pixels.size(); ++p) b.pixels[p] += n(rng);
  Image c = a;
  for (std::size_t p = 0; p < c.pixels.size(); ++p) c.pixels[p] += 4 * n(rng);
  const double s_ab = compare_images(a, b).ssim, s_ac = compare_images(a, c).ssim;
  EXPECT_LT(s_ab, 1);
  EXPECT_LT(s_ac, s_ab);
  EXPECT_NEAR(compare_images(b, a).ssim, s_ab, 1e-12);
  EXPECT_GT(s_ac, -1);
}

TEST(Metrics, SizeMismatchIsInputError) {
  EXPECT_THROW(compare_images(Image(4, 4), Image(4, 5)), InputError);
  const ImageError e = compare_images(Image(0, 0), Image(0, 0));
  EXPECT_EQ(e.rmse, 0);
}

TEST(Metrics, AgreesWithOpenImageIOCompare) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const Image a = random_image(37, 29, seed), b = random_image(37, 29, seed + 100);
    const ImageError e = compare_images(a, b);
    // OIIO on the RGB channels only (chbegin 0, chend 3), like fcv.
    const OIIO::ROI rgb(0, a.width, 0, a.height, 0, 1, 0, 3);
    const auto r = OIIO::ImageBufAlgo::compare(to_buf(a), to_buf(b), 1.0f, 1.0f, rgb, 1);
    ASSERT_FALSE(r.error);
    EXPECT_NEAR(e.rmse, r.rms_error, 1e-9 * r.rms_error);
    EXPECT_NEAR(e.psnr_db, r.PSNR, 1e-7);
    EXPECT_NEAR(e.max_abs, r.maxerror, 1e-7);
    // And the hand sum agrees with OIIO's pixel statistics of the difference image.
    OIIO::ImageBuf diff = OIIO::ImageBufAlgo::absdiff(to_buf(a), to_buf(b), rgb);
    const auto stats = OIIO::ImageBufAlgo::computePixelStats(diff);
    ASSERT_GE(stats.max.size(), 3u);
    double mx = 0;
    for (int c = 0; c < 3; ++c) mx = std::max(mx, double(stats.max[std::size_t(c)]));
    EXPECT_NEAR(e.max_abs, mx, 1e-7);
  }
}
