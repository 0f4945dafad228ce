// The gradient direction codes of the shear-warp variants (accelerated/twolevel/gradient_code.h,
// thesis §2.4 and §3.3: gradients quantized to 12-16 bits in polar coordinates) for every
// supported bit count, and the scene option that chooses the bit count.
#include "accelerated/twolevel/gradient_code.h"
#include "accelerated/twolevel/shearwarp_variant.h"
#include "tests/common/input_error.h"
#include "tests/twolevel/test_shearwarp_util.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <set>

namespace fcv {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

// The angle between two directions of the same line (two-sided shading: n and -n are one).
double line_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(std::abs(a.normalized().dot(b.normalized())), 0.0, 1.0));
}

TEST(GradientCode, EveryBitCountQuantizesWithinHalfAStep) {
  std::mt19937 rng(5);
  std::normal_distribution<float> gauss;
  for (int bits : {8, 10, 12, 14, 16}) {
    const shearwarp::DirectionCode code(bits);
    // The code space: polar x azimuth cells plus the zero code, all within `bits` bits.
    EXPECT_EQ(code.azimuth_steps(), 4 * code.polar_steps() + (bits == 16 ? 4 : 0)) << bits;
    EXPECT_LE(std::size_t(code.zero()), std::size_t(1) << bits) << bits;  // the direction codes fit in `bits`
    EXPECT_EQ(std::size_t(code.zero()), std::size_t(code.polar_steps()) * std::size_t(code.azimuth_steps()));
    EXPECT_EQ(code.encode(Eigen::Vector3f::Zero()), code.zero());
    EXPECT_TRUE(code.decode(code.zero()).isZero());
    // Within the cell: half a step along the polar angle and along the azimuth (sin(polar) x
    // half an azimuth step), so at most step / sqrt(2) in all; and the bound is nearly reached.
    const double bound = code.step_radians() / std::sqrt(2.0) + 1e-9;
    double worst = 0;
    std::set<std::uint16_t> used;
    int one_sided = 0;  // -g in another cell than 3g
    const int samples = 200000;
    for (int n = 0; n < samples; ++n) {
      const Eigen::Vector3f g(gauss(rng), gauss(rng), gauss(rng));
      const std::uint16_t c = code.encode(g * 3.0f);
      ASSERT_LT(c, code.zero());
      one_sided += code.encode(-g) != c;
      const double e = line_angle(g.cast<double>(), code.decode(c));
      ASSERT_LE(e, bound) << bits << " bits, code " << c;
      worst = std::max(worst, e);
      used.insert(c);
    }
    // Two-sided: g and -g share a cell, except where float rounding puts a direction that lies on
    // a cell boundary on the other side (it depends on the compiler's FMA contraction: seen at
    // -O1, not at -O3 -march=native). A one-sided code would differ for about every sample.
    EXPECT_LT(one_sided, samples / 1000) << bits << " bits: " << one_sided << " of " << samples << " directions not two-sided";
    EXPECT_GT(worst, 0.6 * bound) << bits;
    if (bits <= 10) {
      EXPECT_EQ(used.size(), std::size_t(code.zero())) << bits;  // every cell is reached
    }
  }
  EXPECT_THROW(shearwarp::DirectionCode(9), std::invalid_argument);
  EXPECT_THROW(shearwarp::DirectionCode(18), std::invalid_argument);
}

TEST(GradientCode, SceneOptionNamesTheFieldOnBadValues) {
  EXPECT_EQ(shearwarp::scene_gradient_bits(test::inline_scene({})), 12);
  EXPECT_EQ(shearwarp::scene_gradient_bits(test::inline_scene({{"shearwarp", {{"gradient_bits", 16}}}})), 16);
  EXPECT_THAT(input_error([] { shearwarp::scene_gradient_bits(test::inline_scene({{"shearwarp", {{"gradient_bits", 9}}}})); }),
              HasSubstr("test-scene.json: shearwarp.gradient_bits: expected an even number of bits in [8, 16], got 9"));
  EXPECT_THAT(input_error([] { shearwarp::scene_gradient_bits(test::inline_scene({{"shearwarp", {{"gradient_bits", 6}}}})); }),
              HasSubstr("shearwarp.gradient_bits"));
  EXPECT_THAT(input_error([] { shearwarp::scene_gradient_bits(test::inline_scene({{"shearwarp", {{"gradient_bits", "12"}}}})); }),
              HasSubstr("shearwarp.gradient_bits"));
}

// The failure regime of TECHNIQUES.md §2: a large contour exponent with coarse gradients. At
// n = 8 the quantization error alone (against the same projection with 16-bit codes) halves
// with every two bits (one more bit each of polar angle and azimuth: half the step), about
// +6 dB on average; against the reference the nearest-voxel projection dominates from 10 bits on, so
// there only 8 bits stand out.
TEST(GradientCode, ContourErrorFallsWithTheBitCount) {
  std::mt19937 rng(11);
  auto volume = test::make_volume({40, 40, 40}, [](const Eigen::Vector3d& p) {
    return 1 / (1 + std::exp((p.norm() - 13) / 1.5));  // a soft ball: every direction occurs
  });
  const LabelVolume labels = test::uniform_labels(volume->grid);
  const json fields = {{"contour", {{"exponent", 8}}}};
  const Camera camera(test::random_view(rng), volume->grid.bounding_radius(), 80, 80);
  const test::ShearWarpPair fine(fields, volume, labels, LocalMode::Contour, 0, 16);
  const Image reference = fine.reference->render(camera, 0), finest = fine.shear_warp(camera);
  std::map<int, double> to_reference, to_finest;
  for (int bits : {8, 10, 12, 14}) {
    const test::ShearWarpPair p(fields, volume, labels, LocalMode::Contour, 0, bits);
    const Image image = p.shear_warp(camera);
    to_reference[bits] = test::psnr(reference, image);
    to_finest[bits] = test::psnr(finest, image);
    std::cout << bits << " bits: " << to_reference[bits] << " dB against the reference, " << to_finest[bits]
              << " dB against 16 bits\n";
  }
  // Measured +4.5, +2.5, +7.7 dB (the cells of b and b + 2 bits are not nested: steps do not
  // halve the error everywhere), +14.7 dB from 8 to 14 bits.
  for (int bits : {10, 12, 14}) EXPECT_GT(to_finest[bits], to_finest[bits - 2] + 1.5) << bits << " bits";
  EXPECT_GT(to_finest[14], to_finest[8] + 10);
  EXPECT_GT(to_reference[12], to_reference[8] + 2);
  EXPECT_GT(test::psnr(reference, finest), to_reference[8] + 2);
}

}  // namespace
}  // namespace fcv
