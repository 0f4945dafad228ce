// The reference generalized box filter (reference/sdof/box_filter.h; thesis §6.6, Fig. 6.6):
// its weights for integer and non-integer b written out by hand, a single white pixel and a
// step edge blurred against hand-computed sums, the identity for b <= 1, the mass a pixel at the
// canvas corner loses to the zero outside, and the threaded version bit-identical to the serial.
#include "reference/sdof/box_filter.h"
#include "reference/sdof/sdof_frame.h"

#include <gtest/gtest.h>

#include <random>

namespace fcv::sdof::box_filter_test {

constexpr double kTight = 1e-15;  // double weights
constexpr double kFloat = 1e-6;   // float output

void expect_weights(double b, const std::vector<double>& expected) {
  const std::vector<double> w = box_weights(b);
  ASSERT_EQ(w.size(), expected.size()) << "b = " << b;
  double sum = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    EXPECT_NEAR(w[i], expected[i], kTight) << "b = " << b << ", tap " << i;
    sum += w[i];
  }
  EXPECT_NEAR(sum, 1.0, kTight) << "b = " << b;
}

TEST(SdofBoxFilter, WeightsByHand) {
  expect_weights(0.6, {1.0});
  expect_weights(1.0, {1.0});
  // b = 2: the box [-1, 1] covers the centre pixel and half of each neighbour.
  expect_weights(2.0, {0.5 / 2, 1.0 / 2, 0.5 / 2});
  // b = 2.5: [-1.25, 1.25] covers 0.75 of each neighbour: 0.3, 0.4, 0.3.
  expect_weights(2.5, {0.75 / 2.5, 1.0 / 2.5, 0.75 / 2.5});
  expect_weights(3.0, {1.0 / 3, 1.0 / 3, 1.0 / 3});
  // b = 3.7: [-1.85, 1.85] covers the neighbours fully and 0.35 of the next ones.
  expect_weights(3.7, {0.35 / 3.7, 1.0 / 3.7, 1.0 / 3.7, 1.0 / 3.7, 0.35 / 3.7});
}

TEST(SdofBoxFilter, ReachIsTheFarthestTouchedSample) {
  EXPECT_EQ(blur_reach(0.0), 0);
  EXPECT_EQ(blur_reach(1.0), 0);
  EXPECT_EQ(blur_reach(1.01), 1);
  EXPECT_EQ(blur_reach(2.5), 1);
  EXPECT_EQ(blur_reach(3.0), 1);
  EXPECT_EQ(blur_reach(3.7), 2);
  EXPECT_EQ(blur_reach(64.0), 32);
}

TEST(SdofBoxFilter, SingleWhitePixelSpreadsAsTheOuterProductOfWeights) {
  Image img(9, 9);
  for (int c = 0; c < 4; ++c) img.at(4, 4)[c] = 1.0f;
  box_blur_reference(img, 2.5);
  // weights 0.3, 0.4, 0.3 in each direction
  EXPECT_NEAR(img.at(4, 4)[0], 0.4 * 0.4, kFloat);
  EXPECT_NEAR(img.at(5, 4)[1], 0.3 * 0.4, kFloat);
  EXPECT_NEAR(img.at(4, 3)[2], 0.4 * 0.3, kFloat);
  EXPECT_NEAR(img.at(3, 5)[3], 0.3 * 0.3, kFloat);
  EXPECT_EQ(img.at(6, 4)[0], 0.0f);
  EXPECT_EQ(img.at(4, 2)[0], 0.0f);
  double mass = 0;
  for (std::size_t i = 0; i < img.pixels.size(); i += 4) mass += img.pixels[i];
  EXPECT_NEAR(mass, 1.0, kFloat);
}

TEST(SdofBoxFilter, StepEdgeAgainstHandSums) {
  // Columns x >= 5 are 1, the rest 0, on a 12 x 9 canvas; row 4 is 2 pixels from the top and
  // bottom, so the column pass there keeps the full weight (b = 3.7, reach 2). Weights
  // e = 0.35/3.7 at offsets ±2 and i = 1/3.7 at 0, ±1.
  Image img(12, 9);
  for (int y = 0; y < 9; ++y)
    for (int x = 5; x < 12; ++x) img.at(x, y)[0] = 1.0f;
  box_blur_reference(img, 3.7);
  const double e = 0.35 / 3.7, i = 1.0 / 3.7;
  const double expected[12] = {0, 0, 0, e, i + e, 1 - i - e, 1 - e, 1, 1, 1, 1 - e, 1 - i - e};  // zero beyond x = 11
  for (int x = 0; x < 12; ++x) EXPECT_NEAR(img.at(x, 4)[0], expected[x], kFloat) << "x = " << x;
  // The top row loses the two rows above it: weights e + i of the column pass.
  EXPECT_NEAR(img.at(8, 0)[0], 1 - i - e, kFloat);
}

TEST(SdofBoxFilter, BlurAtMostOneIsTheIdentity) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Image img(7, 5);
  for (float& v : img.pixels) v = u(rng);
  for (double b : {0.0, 0.4, 1.0}) {
    Image copy = img;
    box_blur_reference(copy, b);
    EXPECT_EQ(copy.pixels, img.pixels) << "b = " << b;
  }
}

TEST(SdofBoxFilter, CornerPixelLosesMassToTheZeroOutside) {
  // A white pixel at (0, 0): of its 3 x 3 spread (b = 3) only the 2 x 2 inside the canvas
  // remains, (2/3)^2 = 4/9 of the mass; for b = 2.5, (0.4 + 0.3)^2 = 0.49.
  for (const auto& [b, kept] : {std::pair{3.0, 4.0 / 9.0}, std::pair{2.5, 0.49}}) {
    Image img(6, 6);
    img.at(0, 0)[3] = 1.0f;
    box_blur_reference(img, b);
    double mass = 0;
    for (std::size_t k = 3; k < img.pixels.size(); k += 4) mass += img.pixels[k];
    EXPECT_NEAR(mass, kept, kFloat) << "b = " << b;
  }
}

TEST(SdofBoxFilter, ThreadedIsBitIdenticalToSerial) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Image img(37, 29);
  for (float& v : img.pixels) v = u(rng);
  for (double b : {2.2, 7.5, 40.0}) {
    Image serial = img, two = img, three = img;
    box_blur_reference(serial, b);
    box_blur_reference_parallel(two, b, 2);
    box_blur_reference_parallel(three, b, 3);
    EXPECT_EQ(serial.pixels, two.pixels) << "b = " << b;
    EXPECT_EQ(serial.pixels, three.pixels) << "b = " << b;
  }
}

}  // namespace fcv::sdof::box_filter_test
