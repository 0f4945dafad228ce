// The RBF encoder on small synthetic fields.
#include "core/error.h"
#include "reference/rbf/encoder.h"
#include "reference/rbf/width_fit.h"
#include "tests/rbf/synthetic.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

namespace fcv::rbf {
namespace {

using ::testing::HasSubstr;

ScalarPoints three_gaussian_points() {
  const Model truth = test::three_gaussians();
  return test::grid_points(20, 20, 20, 1.0, [&](const Eigen::Vector3d& x) { return truth.evaluate(x); });
}

ScalarPoints smooth_points() { return test::grid_points(18, 16, 14, 1.0, test::smooth_field); }

TEST(RbfEncoder, RecoversAFieldThatIsASumOfKnownGaussians) {
  EncoderOptions opt;
  opt.tolerance = 2e-3;
  opt.max_rbfs = 12;
  const EncodeResult r = encode(three_gaussian_points(), opt);
  ASSERT_TRUE(r.tolerance_met) << r.stop_reason;
  EXPECT_LT(r.model.error.rms_rel, 2e-3);
  EXPECT_LT(r.model.error.max_rel, 3e-2);
  EXPECT_EQ(r.model.size(), 3u);
  // Every true Gaussian is found: a model centre within half a voxel carrying most of its weight.
  const Model truth = test::three_gaussians();
  for (std::size_t t = 0; t < truth.size(); ++t) {
    std::size_t nearest = 0;
    for (std::size_t i = 1; i < r.model.size(); ++i)
      if ((r.model.centers[i] - truth.centers[t]).norm() < (r.model.centers[nearest] - truth.centers[t]).norm()) nearest = i;
    EXPECT_LT((r.model.centers[nearest] - truth.centers[t]).norm(), 0.5) << "Gaussian " << t;
    EXPECT_NEAR(r.model.widths[nearest], truth.widths[t], 0.05 * truth.widths[t]) << "Gaussian " << t;
    EXPECT_NEAR(r.model.weights[nearest], truth.weights[t], 0.1 * std::abs(truth.weights[t])) << "Gaussian " << t;
  }
}

TEST(RbfEncoder, ErrorDecreasesMonotonicallyOnSmoothData) {
  EncoderOptions opt;
  opt.tolerance = 0.005;
  const EncodeResult r = encode(smooth_points(), opt);
  ASSERT_TRUE(r.tolerance_met) << r.stop_reason;
  ASSERT_GE(r.trajectory.size(), 5u);
  for (std::size_t k = 1; k < r.trajectory.size(); ++k) {
    EXPECT_GT(r.trajectory[k].rbfs, r.trajectory[k - 1].rbfs);
    EXPECT_LE(r.trajectory[k].error.rms_rel, r.trajectory[k - 1].error.rms_rel * (1 + 1e-9)) << "round " << k;
  }
}

TEST(RbfEncoder, WidthsStayPositiveAndFiniteAndWithinTheData) {
  for (CentrePlacement c : {CentrePlacement::MaxError, CentrePlacement::WeightedMean}) {
    EncoderOptions opt;
    opt.tolerance = 0.01;
    opt.centres = c;
    const auto pts = smooth_points();
    const EncodeResult r = encode(pts, opt);
    const double diagonal = (pts.bounds[1] - pts.bounds[0]).norm();
    for (std::size_t i = 0; i < r.model.size(); ++i) {
      EXPECT_TRUE(std::isfinite(r.model.widths[i]));
      EXPECT_GE(r.model.widths[i], 0.46);  // half the typical point spacing, (17·15·13 / 4032)^(1/3) / 2
      EXPECT_LE(r.model.widths[i], diagonal);
      EXPECT_TRUE(std::isfinite(r.model.weights[i]));
    }
    EXPECT_NO_THROW(r.model.validate("encoded"));
  }
}

TEST(RbfWidthFit, FindsTheWidthOfAGaussianBump) {
  std::vector<Eigen::Vector3d> offsets;
  std::vector<double> residual;
  for (int i = -6; i <= 6; ++i)
    for (int j = -6; j <= 6; ++j)
      for (int k = -6; k <= 6; ++k) {
        offsets.emplace_back(i, j, k);
        residual.push_back(0.3 + 4.0 * std::exp(-(i * i + j * j + k * k) / (2 * 2.2 * 2.2)));
      }
  const WidthFit fit = fit_width(Basis::Gaussian, offsets, residual, 1.0, 0.5, 30);
  ASSERT_TRUE(fit.accepted) << fit.failure;
  EXPECT_NEAR(fit.width, 2.2, 1e-6);
  EXPECT_NEAR(fit.weight, 4.0, 1e-6);
  EXPECT_LT(fit.sse_final, 1e-12);
}

TEST(RbfWidthFit, FailureIsReportedNotKept) {
  // Too few points for three parameters.
  const WidthFit few = fit_width(Basis::Gaussian, {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0)}, {1.0, 0.5}, 1.0, 0.5, 10);
  EXPECT_FALSE(few.accepted);
  EXPECT_THAT(few.failure, HasSubstr("fewer than 3 points"));
  EXPECT_GT(few.width, 0);
  // The data want a width far beyond the allowed range (a constant): LM's width is rejected.
  std::vector<Eigen::Vector3d> offsets;
  std::vector<double> residual;
  for (int i = -5; i <= 5; ++i) {
    offsets.emplace_back(i, 0, 0);
    residual.push_back(1.0 - 0.001 * i * i);
  }
  // w e^(−i²/2σ²) + c ≈ (w + c) − (w / 2σ²) i² + (w / 8σ⁴) i⁴: the quartic term vanishes only as
  // σ → ∞ (σ ≈ 22 already fits to 1e-6), so LM leaves [0.5, 3] and is rejected; the kept width is
  // the scan's best, which for data that want a wider RBF is the cap itself.
  const WidthFit wide = fit_width(Basis::Gaussian, offsets, residual, 1.0, 0.5, 3.0);
  EXPECT_FALSE(wide.accepted);
  EXPECT_THAT(wide.failure, HasSubstr("outside [0.5"));
  EXPECT_EQ(wide.width, 3.0);
  EXPECT_LE(wide.sse_final, wide.sse_initial);
  // Negative control: the same data with room for the width LM wants is accepted, wider than the cap.
  const WidthFit roomy = fit_width(Basis::Gaussian, offsets, residual, 1.0, 0.5, 1000.0);
  EXPECT_TRUE(roomy.accepted) << roomy.failure;
  EXPECT_GT(roomy.width, 3.0);
}

TEST(RbfEncoder, ToleranceHoldsWhenRecomputedFromTheSavedModel) {
  const auto pts = smooth_points();
  EncoderOptions opt;
  opt.tolerance = 0.01;
  opt.max_error = 0.05;
  const EncodeResult r = encode(pts, opt);
  ASSERT_TRUE(r.tolerance_met);
  const auto dir = std::filesystem::path(FCV_TEST_TMP) / "rbf_encoder";
  std::filesystem::create_directories(dir);
  write_model(dir / "smooth.json", r.model);
  const Model saved = read_model(dir / "smooth.json");
  // Independent recomputation: plain loop over the input, full sums from the file's numbers.
  double sum2 = 0, max_abs = 0;
  for (std::size_t p = 0; p < pts.size(); ++p) {
    double f = saved.bias;
    for (std::size_t i = 0; i < saved.size(); ++i)
      f += saved.weights[i] * std::exp(-(pts.positions[p] - saved.centers[i]).squaredNorm() / (2 * saved.widths[i] * saved.widths[i]));
    sum2 += (f - pts.values[p]) * (f - pts.values[p]);
    max_abs = std::max(max_abs, std::abs(f - pts.values[p]));
  }
  const double span = pts.range[1] - pts.range[0];
  const double rms_rel = std::sqrt(sum2 / double(pts.size())) / span;
  EXPECT_LE(rms_rel, opt.tolerance);
  EXPECT_LE(max_abs / span, *opt.max_error);
  EXPECT_NEAR(rms_rel, saved.error.rms_rel, 1e-9);
  EXPECT_NEAR(max_abs / span, saved.error.max_rel, 1e-9);
  EXPECT_EQ(saved.input.points, pts.size());
  EXPECT_EQ(saved.input.range[0], pts.range[0]);
  EXPECT_TRUE(saved.extra.contains("trajectory"));
  EXPECT_EQ(saved.extra["trajectory"].back()["rbfs"], saved.size());
}

TEST(RbfEncoder, MeanCriterionBoundsTheMeanErrorAndNeedsNoMoreRbfsThanRms) {
  // A field with a sharp edge: most points are flat and well fitted, the error sits at the edge,
  // so the mean |error| is well below the RMS and the paper's criterion is met sooner.
  const auto pts = test::grid_points(16, 16, 16, 1.0, [](const Eigen::Vector3d& x) {
    return (x - Eigen::Vector3d(7.5, 7.5, 7.5)).norm() < 5 ? 1.0 : 0.0;
  });
  EncoderOptions rms, mean;
  rms.tolerance = mean.tolerance = 0.04;
  mean.criterion = ErrorMeasure::Mean;
  const EncodeResult by_rms = encode(pts, rms), by_mean = encode(pts, mean);
  ASSERT_TRUE(by_rms.tolerance_met && by_mean.tolerance_met) << by_rms.stop_reason << " / " << by_mean.stop_reason;
  // Independent mean |error| of the mean-criterion model.
  double sum_abs = 0;
  for (std::size_t p = 0; p < pts.size(); ++p) sum_abs += std::abs(by_mean.model.evaluate(pts.positions[p]) - pts.values[p]);
  const double mean_rel = sum_abs / double(pts.size()) / (pts.range[1] - pts.range[0]);
  EXPECT_LE(mean_rel, mean.tolerance);
  EXPECT_NEAR(mean_rel, by_mean.model.error.mean_rel, 1e-9);
  EXPECT_GT(by_mean.model.error.rms_rel, mean.tolerance);  // the RMS criterion would not have stopped there
  EXPECT_LT(by_mean.model.size(), by_rms.model.size());
  EXPECT_LE(by_rms.model.error.rms_rel, rms.tolerance);
}

TEST(RbfEncoder, OptionsFromSceneFieldsAreValidated) {
  const nlohmann::json good = {{"tolerance", 0.01}, {"criterion", "mean"}, {"max_rbfs", 40},
                               {"centres", "mean"}, {"basis", "imq"}, {"seed", 7}};
  const EncoderOptions o = encoder_options_from(JsonFields(good, "s.json"));
  EXPECT_EQ(o.tolerance, 0.01);
  EXPECT_EQ(o.criterion, ErrorMeasure::Mean);
  EXPECT_EQ(o.max_rbfs, 40u);
  EXPECT_EQ(o.centres, CentrePlacement::WeightedMean);
  EXPECT_EQ(o.basis, Basis::InverseMultiquadric);
  EXPECT_LE(o.max_fit_points, 16384u);  // set_basis: the IMQ fits on a sample
  EXPECT_EQ(o.seed, 7u);
  auto error_of = [](const nlohmann::json& j) {
    try {
      encoder_options_from(JsonFields(j, "s.json"));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error_of({{"criterion", "mean"}}), HasSubstr("tolerance"));
  EXPECT_THAT(error_of({{"tolerance", 0.01}, {"criterion", "median"}}), HasSubstr("s.json: criterion"));
  EXPECT_THAT(error_of({{"tolerance", -1}}), HasSubstr("s.json: tolerance"));
  EXPECT_THAT(error_of({{"tolerance", 0.01}, {"max_rbfs", 0}}), HasSubstr("s.json: max_rbfs"));
  EXPECT_THAT(error_of({{"tolerance", 0.01}, {"max_width", 1.5}}), HasSubstr("s.json: max_width"));
}

TEST(RbfEncoder, MaxWidthCapsEveryWidth) {
  const auto pts = smooth_points();
  EncoderOptions opt;
  opt.tolerance = 0.01;
  opt.max_width = 0.1;
  const EncodeResult r = encode(pts, opt);
  ASSERT_TRUE(r.tolerance_met) << r.stop_reason;
  const double cap = 0.1 * (pts.bounds[1] - pts.bounds[0]).norm();
  for (double w : r.model.widths) EXPECT_LE(w, cap * (1 + 1e-12));
  EncoderOptions bad = opt;
  bad.max_width = 0;
  EXPECT_THROW(encode(pts, bad), InputError);
}

TEST(RbfEncoder, LargerToleranceGivesFewerRbfs) {
  const auto pts = smooth_points();
  std::size_t previous = 0;
  for (double t : {0.003, 0.01, 0.04}) {
    EncoderOptions opt;
    opt.tolerance = t;
    const EncodeResult r = encode(pts, opt);
    ASSERT_TRUE(r.tolerance_met) << t;
    if (previous) {
      EXPECT_LT(r.model.size(), previous) << t;
    }
    previous = r.model.size();
  }
}

void expect_same_model(const Model& a, const Model& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.bias, b.bias);
  EXPECT_EQ(a.centers, b.centers);
  EXPECT_EQ(a.widths, b.widths);
  EXPECT_EQ(a.weights, b.weights);
  EXPECT_EQ(a.error.rms_rel, b.error.rms_rel);
}

TEST(RbfEncoder, ReorderedPointListGivesTheSameModel) {
  // Scattered (unstructured) points: a jittered grid, then shuffled.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  ScalarPoints pts = test::grid_points(14, 13, 12, 1.0, [](const Eigen::Vector3d&) { return 0.0; });
  for (std::size_t p = 0; p < pts.size(); ++p) {
    pts.positions[p] += Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng));
    pts.values[p] = test::smooth_field(pts.positions[p]);
  }
  pts.update_extent();
  ScalarPoints shuffled = pts;
  std::vector<std::size_t> order(pts.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::shuffle(order.begin(), order.end(), rng);
  for (std::size_t p = 0; p < pts.size(); ++p) {
    shuffled.positions[p] = pts.positions[order[p]];
    shuffled.values[p] = pts.values[order[p]];
  }
  EncoderOptions opt;
  opt.tolerance = 0.01;
  opt.max_fit_points = 1000;  // the seeded sample must not depend on the order either
  expect_same_model(encode(pts, opt).model, encode(shuffled, opt).model);
}

TEST(RbfEncoder, ResultDoesNotDependOnTheThreadCount) {
  const auto pts = smooth_points();
  EncoderOptions opt;
  opt.tolerance = 0.01;
  opt.max_fit_points = 2000;
  opt.threads = 1;
  const Model one = encode(pts, opt).model;
  opt.threads = 2;
  expect_same_model(one, encode(pts, opt).model);
}

TEST(RbfEncoder, InverseMultiquadricsEncodeToo) {
  EncoderOptions opt;
  opt.tolerance = 0.01;
  opt.basis = Basis::InverseMultiquadric;
  const EncodeResult r = encode(test::grid_points(12, 11, 10, 1.0, test::smooth_field), opt);
  EXPECT_TRUE(r.tolerance_met) << r.stop_reason;
  EXPECT_EQ(r.model.basis, Basis::InverseMultiquadric);
  EXPECT_LE(r.model.error.rms_rel, 0.01);
}

TEST(RbfEncoder, MaxRbfsStopsTheEncoderAndSaysTheToleranceIsNotMet) {
  EncoderOptions opt;
  opt.tolerance = 1e-6;
  opt.max_rbfs = 7;
  const EncodeResult r = encode(smooth_points(), opt);
  EXPECT_FALSE(r.tolerance_met);
  EXPECT_EQ(r.stop_reason, "max-rbfs reached");
  EXPECT_EQ(r.model.size(), 7u);
}

std::string encode_error(const ScalarPoints& pts, const EncoderOptions& opt) {
  try {
    encode(pts, opt);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RbfEncoder, BadOptionsAndInputsAreClearErrors) {
  const auto pts = smooth_points();
  EncoderOptions opt;
  opt.tolerance = 0;
  EXPECT_THAT(encode_error(pts, opt), HasSubstr("--tolerance: expected a relative RMS error > 0"));
  opt.tolerance = -1;
  EXPECT_THAT(encode_error(pts, opt), HasSubstr("--tolerance"));
  opt = {};
  opt.max_rbfs = 0;
  EXPECT_THAT(encode_error(pts, opt), HasSubstr("--max-rbfs: expected at least 1 RBF"));
  opt = {};
  opt.max_error = 0.0;
  EXPECT_THAT(encode_error(pts, opt), HasSubstr("--max-error"));

  ScalarPoints empty;
  empty.name = "nothing";
  EXPECT_THAT(encode_error(empty, {}), HasSubstr("nothing: no points to encode"));
  ScalarPoints nan = pts;
  nan.values[17] = std::nan("");
  EXPECT_THAT(encode_error(nan, {}), HasSubstr("point 17: value is not finite"));
  ScalarPoints uneven = pts;
  uneven.values.pop_back();
  EXPECT_THAT(encode_error(uneven, {}), HasSubstr("positions but"));
}

TEST(RbfEncoder, ConstantFieldNeedsNoRbfs) {
  const auto pts = test::grid_points(5, 5, 5, 1.0, [](const Eigen::Vector3d&) { return 3.5; });
  const EncodeResult r = encode(pts, {});
  EXPECT_TRUE(r.tolerance_met);
  EXPECT_EQ(r.model.size(), 0u);
  EXPECT_DOUBLE_EQ(r.model.bias, 3.5);
}

}  // namespace
}  // namespace fcv::rbf
