// Transfer functions (core/transfer_function.h): piecewise-linear interpolation, the window
// ramp, JSON parsing errors, and opacity correction for the sampling step.
#include "core/error.h"
#include "core/json_fields.h"
#include "core/transfer_function.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

using namespace fcv;
using ::testing::HasSubstr;

TEST(TransferFunction, PiecewiseLinearAndConstantBeyondEnds) {
  // Given out of order: sorted on construction.
  const TransferFunction tf({{10, {0, 0, 1}, 0.8f}, {0, {1, 0, 0}, 0.0f}, {4, {0, 1, 0}, 0.4f}});
  ASSERT_EQ(tf.points().size(), 3u);
  EXPECT_EQ(tf.points().front().value, 0);
  auto near4 = [](const Eigen::Vector4f& a, const Eigen::Vector4f& b) { return (a - b).norm() < 1e-6f; };
  EXPECT_TRUE(near4(tf(-5), {1, 0, 0, 0}));
  EXPECT_TRUE(near4(tf(0), {1, 0, 0, 0}));
  EXPECT_TRUE(near4(tf(1), {0.75f, 0.25f, 0, 0.1f}));
  EXPECT_TRUE(near4(tf(4), {0, 1, 0, 0.4f}));
  EXPECT_TRUE(near4(tf(7), {0, 0.5f, 0.5f, 0.6f}));
  EXPECT_TRUE(near4(tf(10), {0, 0, 1, 0.8f}));
  EXPECT_TRUE(near4(tf(1e9), {0, 0, 1, 0.8f}));
  EXPECT_FLOAT_EQ(tf.opacity(2), 0.2f);
  EXPECT_TRUE(TransferFunction().empty());
  EXPECT_EQ(TransferFunction()(3), Eigen::Vector4f::Zero());
}

TEST(TransferFunction, WindowRamp) {
  const TransferFunction tf = TransferFunction::window(100, 40, {0.2f, 0.4f, 0.6f}, 0.5f);
  EXPECT_FLOAT_EQ(tf.opacity(0), 0);
  EXPECT_FLOAT_EQ(tf.opacity(80), 0);
  EXPECT_FLOAT_EQ(tf.opacity(90), 0.125f);
  EXPECT_FLOAT_EQ(tf.opacity(100), 0.25f);
  EXPECT_FLOAT_EQ(tf.opacity(120), 0.5f);
  EXPECT_FLOAT_EQ(tf.opacity(500), 0.5f);
  EXPECT_FLOAT_EQ(tf(95)[1], 0.4f);  // colour constant over the ramp
}

TEST(TransferFunction, FromJson) {
  const nlohmann::json j = {{"points", {{0, 1, 0, 0, 0}, {1, 0, 1, 0, 1}}}};
  const TransferFunction tf = TransferFunction::from_json(JsonFields(j, "s.json", "tf"), {1, 1, 1});
  EXPECT_FLOAT_EQ(tf.opacity(0.5), 0.5f);
  const nlohmann::json w = {{"window", {10, 4}}, {"opacity", 0.5}};
  EXPECT_FLOAT_EQ(TransferFunction::from_json(JsonFields(w, "s.json", "tf"), {1, 1, 1}).opacity(12), 0.5f);
  auto msg = [](const nlohmann::json& bad) {
    try {
      TransferFunction::from_json(JsonFields(bad, "s.json", "tf"), {1, 1, 1});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(msg({{"points", {{0, 1, 0, 0}}}}), HasSubstr("s.json: tf.points[0]"));
  EXPECT_THAT(msg({{"points", {{0, 1, 0, 0, 1.5}}}}), HasSubstr("tf.points[0]: opacity"));
  EXPECT_THAT(msg({{"points", nlohmann::json::array()}}), HasSubstr("tf.points"));
  EXPECT_THAT(msg({{"window", {10, 0}}}), HasSubstr("tf.window"));
  EXPECT_THAT(msg({{"window", {10, 2}}, {"opacity", 2}}), HasSubstr("tf.opacity"));
  EXPECT_THAT(msg(nlohmann::json::object()), HasSubstr("\"points\" or \"window\""));
}

TEST(TransferFunction, OpacityCorrectionComposesToTheUnitStepOpacity) {
  // Front-to-back compositing of n samples of opacity alpha' = correct(alpha, 1/n) over one
  // unit of length accumulates exactly alpha: 1 - (1 - alpha')^n = alpha.
  for (float alpha : {0.0f, 0.05f, 0.3f, 0.5f, 0.9f, 0.999f}) {
    for (int n : {1, 2, 3, 7, 16, 100}) {
      const double a = correct_opacity(alpha, 1.0 / n);
      double acc = 0;
      for (int s = 0; s < n; ++s) acc += (1 - acc) * a;
      EXPECT_NEAR(acc, alpha, 2e-6) << "alpha " << alpha << ", n " << n;
    }
    EXPECT_NEAR(correct_opacity(alpha, 1.0), alpha, 1e-7);
    // Doubling the step composes two unit steps.
    EXPECT_NEAR(correct_opacity(alpha, 2.0), 1 - (1 - alpha) * (1 - alpha), 1e-6);
  }
  EXPECT_EQ(correct_opacity(1.0f, 0.01), 1.0f);
  EXPECT_EQ(correct_opacity(0.0f, 5), 0.0f);
  EXPECT_GT(correct_opacity(0.5f, 0.5), 0.0f);
  EXPECT_LT(correct_opacity(0.5f, 0.5), 0.5f);
}
