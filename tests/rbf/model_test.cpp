// The RBF model: exact evaluation and gradient, and strict model files.
#include "core/error.h"
#include "core/files.h"
#include "reference/rbf/rbf_model.h"
#include "tests/rbf/synthetic.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace fcv::rbf {
namespace {

using ::testing::HasSubstr;

TEST(RbfModel, EvaluateEqualsTheSumWrittenOutByHand) {
  const Model m = test::three_gaussians();
  const Eigen::Vector3d x(6.0, 7.5, 4.0);
  const double by_hand = 1.0 +
                         10.0 * std::exp(-(1.0 + 6.25 + 1.0) / (2 * 4.0)) +
                         -6.0 * std::exp(-(64.0 + 20.25 + 4.0) / (2 * 6.25)) +
                         8.0 * std::exp(-(4.0 + 42.25 + 100.0) / (2 * 3.24));
  EXPECT_NEAR(m.evaluate(x), by_hand, 1e-13);

  Model imq = m;
  imq.basis = Basis::InverseMultiquadric;
  const double imq_by_hand = 1.0 + 10.0 / std::sqrt(1 + 8.25 / 4.0) + -6.0 / std::sqrt(1 + 88.25 / 6.25) +
                             8.0 / std::sqrt(1 + 146.25 / 3.24);
  EXPECT_NEAR(imq.evaluate(x), imq_by_hand, 1e-13);
}

TEST(RbfModel, GradientMatchesCentralDifferences) {
  for (Basis b : {Basis::Gaussian, Basis::InverseMultiquadric}) {
    Model m = test::three_gaussians();
    m.basis = b;
    for (const Eigen::Vector3d& x : {Eigen::Vector3d(6, 7.5, 4), Eigen::Vector3d(13, 11, 7.2), Eigen::Vector3d(9, 13, 15)}) {
      const double h = 1e-5;
      Eigen::Vector3d numeric;
      for (int a = 0; a < 3; ++a) {
        Eigen::Vector3d d = Eigen::Vector3d::Zero();
        d[a] = h;
        numeric[a] = (m.evaluate(x + d) - m.evaluate(x - d)) / (2 * h);
      }
      EXPECT_LT((m.gradient(x) - numeric).norm(), 1e-7 * (1 + numeric.norm())) << to_string(b);
    }
  }
}

TEST(RbfModel, ThreadedEvaluationEqualsPointwiseForAnyThreadCount) {
  const Model m = test::three_gaussians();
  const auto pts = test::grid_points(13, 11, 9, 1.5, [](const Eigen::Vector3d&) { return 0.0; });
  const auto one = m.evaluate(pts.positions, 1);
  const auto two = m.evaluate(pts.positions, 2);
  ASSERT_EQ(one.size(), pts.size());
  for (std::size_t p = 0; p < one.size(); ++p) {
    EXPECT_EQ(one[p], two[p]);
    EXPECT_EQ(one[p], m.evaluate(pts.positions[p]));
  }
}

TEST(RbfModel, InfluenceRadiusBoundsWhatIsOmitted) {
  const double r = influence_radius(Basis::Gaussian, 5.0, 2.0, 1e-6);
  EXPECT_NEAR(5.0 * radial_basis(Basis::Gaussian, r * r / 4.0).value, 1e-6, 1e-12);
  const double q = influence_radius(Basis::InverseMultiquadric, 5.0, 2.0, 1e-3);
  EXPECT_NEAR(5.0 * radial_basis(Basis::InverseMultiquadric, q * q / 4.0).value, 1e-3, 1e-12);
  EXPECT_EQ(influence_radius(Basis::Gaussian, 1e-9, 2.0, 1e-6), 0.0);
}

class RbfModelFile : public ::testing::Test {
 protected:
  std::filesystem::path dir = std::filesystem::path(FCV_TEST_TMP) / "rbf_model_file";
  void SetUp() override { std::filesystem::create_directories(dir); }
  std::filesystem::path write(const std::string& name, const std::string& text) {
    const auto path = dir / name;
    write_text_atomically(path, text);
    return path;
  }
  std::string error_of(const std::string& text) {
    const auto path = write("bad.json", text);
    try {
      read_model(path);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(no error)";
  }
};

TEST_F(RbfModelFile, RoundTripsEveryNumberExactly) {
  Model m = test::three_gaussians();
  m.basis = Basis::InverseMultiquadric;
  m.bias = 0.1 + 1e-17;
  m.widths[1] = 1.0 / 3.0;
  m.input = {"blob", 8000, {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(19, 19, 19)}, {-5, 11}};
  m.error = {0.0123, 0.0456};
  m.extra["trajectory"] = nlohmann::json::array({{{"rbfs", 3}, {"rms_rel", 0.5}}});
  const auto path = dir / "m.json";
  write_model(path, m);
  const Model r = read_model(path);
  EXPECT_EQ(r.basis, m.basis);
  EXPECT_EQ(r.bias, m.bias);
  EXPECT_EQ(r.centers, m.centers);
  EXPECT_EQ(r.widths, m.widths);
  EXPECT_EQ(r.weights, m.weights);
  EXPECT_EQ(r.input.name, "blob");
  EXPECT_EQ(r.input.points, 8000u);
  EXPECT_EQ(r.input.bounds[1], Eigen::Vector3d(19, 19, 19));
  EXPECT_EQ(r.input.range[0], -5);
  EXPECT_EQ(r.error.max_rel, 0.0456);
  EXPECT_EQ(r.extra["trajectory"][0]["rbfs"], 3);
}

TEST_F(RbfModelFile, ContractExampleIsAccepted) {
  const auto path = write("contract.json", R"({ "basis": "gaussian", "bias": 0.5,
    "centers": [[0, 0, 0], [1, 2, 3]], "widths": [1.5, 2], "weights": [1, -1],
    "input": {"name": "x", "points": 10, "bounds": [[0, 0, 0], [1, 2, 3]], "range": [0, 1]},
    "error": {"rms_rel": 0.01, "max_rel": 0.1} })");
  const Model m = read_model(path);
  EXPECT_EQ(m.size(), 2u);
  EXPECT_NEAR(m.evaluate({1, 2, 3}), 0.5 + std::exp(-14.0 / 4.5) - 1.0, 1e-15);
}

TEST_F(RbfModelFile, MalformedModelsNameTheFileAndTheField) {
  const std::string ok_tail = R"(, "bias": 0, "centers": [[0, 0, 0], [1, 1, 1]])";
  EXPECT_THAT(error_of(R"({"basis": "gaussian")" + ok_tail + R"(, "widths": [1], "weights": [1, 2]})"),
              HasSubstr("bad.json: widths: expected 2 numbers, got 1"));
  EXPECT_THAT(error_of(R"({"basis": "gaussian")" + ok_tail + R"(, "widths": [1, 0], "weights": [1, 2]})"),
              HasSubstr("bad.json: widths[1]: expected a width > 0"));
  EXPECT_THAT(error_of(R"({"basis": "gaussian")" + ok_tail + R"(, "widths": [1, -2], "weights": [1, 2]})"),
              HasSubstr("widths[1]: expected a width > 0"));
  // NaN cannot be written in JSON; serializers write null for it.
  EXPECT_THAT(error_of(R"({"basis": "gaussian")" + ok_tail + R"(, "widths": [1, 1], "weights": [null, 2]})"),
              HasSubstr("bad.json: weights[0]: expected a number, got null"));
  EXPECT_THAT(error_of(R"({"basis": "gaussian", "bias": 0, "centers": [[0, 0]], "widths": [1], "weights": [1]})"),
              HasSubstr("bad.json: centers[0]: expected [x, y, z]"));
  EXPECT_THAT(error_of(R"({"basis": "cubic")" + ok_tail + R"(, "widths": [1, 1], "weights": [1, 2]})"),
              HasSubstr("bad.json: basis: unknown value \"cubic\""));
  EXPECT_THAT(error_of(R"({"basis": "gaussian", "centers": [], "widths": [], "weights": []})"),
              HasSubstr("bad.json: bias: missing required field"));
  EXPECT_THAT(error_of(R"({"basis": "gaussian")" + ok_tail + R"(, "widths": [1, 1], "weights": [1, 2], "input": {"range": [2, 1]}})"),
              HasSubstr("bad.json: input.range: expected [lo, hi] with lo <= hi"));
  EXPECT_THAT(error_of("[1, 2]"), HasSubstr("bad.json: expected a JSON object"));
  EXPECT_THAT(error_of("{\"basis\": "), HasSubstr("bad.json"));
}

TEST_F(RbfModelFile, WritingAnInvalidModelFailsAndLeavesNoFile) {
  Model m = test::three_gaussians();
  m.widths[2] = std::nan("");
  const auto path = dir / "never.json";
  std::filesystem::remove(path);
  try {
    write_model(path, m);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("widths[2]: expected a finite number > 0"));
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace fcv::rbf
