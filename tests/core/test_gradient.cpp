// Gradient estimators (core/gradient.h): exact on linear fields everywhere (central and
// one-sided differences; the Neumann et al. 2000 regression plane), and the regression
// estimator's smoothing beats central differences on noisy data (TECHNIQUES.md §2).
#include "core/error.h"
#include "core/gradient.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

using namespace fcv;

namespace {

// f = a x + b y + c z + d in world coordinates origin + ijk * spacing. Dyadic coefficients and
// spacings keep every voxel value exact in float.
Volume linear_volume(std::array<int, 3> dims, Eigen::Vector3d spacing, Eigen::Vector3d abc, double d) {
  Volume v;
  v.grid.dims = dims;
  v.grid.spacing = spacing;
  v.values.resize(v.grid.voxel_count());
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i) {
        const Eigen::Vector3d x = Eigen::Vector3d(i, j, k).cwiseProduct(spacing);
        v.values[v.grid.index(i, j, k)] = float(abc.dot(x) + d);
      }
  v.update_range();
  return v;
}

void expect_relative(const Eigen::Vector3d& got, const Eigen::Vector3d& want, double tol, const std::string& where) {
  EXPECT_LE((got - want).norm(), tol * want.norm()) << where << ": got " << got.transpose() << ", want " << want.transpose();
}

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = a.normalized().dot(b.normalized());
  return std::acos(std::clamp(c, -1.0, 1.0));
}

}  // namespace

TEST(Gradient, BothEstimatorsExactOnLinearRampWithAnisotropicSpacing) {
  const Eigen::Vector3d abc(0.5, -2, 0.25);
  const Volume v = linear_volume({7, 6, 5}, {0.5, 1.25, 2}, abc, 3);
  for (auto e : {GradientEstimator::CentralDifference, GradientEstimator::LinearRegression}) {
    for (int k = 0; k < 5; ++k)
      for (int j = 0; j < 6; ++j)
        for (int i = 0; i < 7; ++i)  // interior, faces, edges and corners alike
          expect_relative(gradient_at_voxel(v, i, j, k, e), abc, 1e-9,
                          std::string(to_string(e)) + " at " + std::to_string(i) + "," + std::to_string(j) + "," +
                              std::to_string(k));
  }
}

TEST(Gradient, ComputeGradientsMatchesPerVoxelAndIgnoresThreads) {
  const Eigen::Vector3d abc(1, 0.5, -0.75);
  const Volume v = linear_volume({9, 8, 7}, {1, 1, 0.5}, abc, 0);
  for (auto e : {GradientEstimator::CentralDifference, GradientEstimator::LinearRegression}) {
    const GradientField one = compute_gradients(v, e, 1), two = compute_gradients(v, e, 2);
    ASSERT_EQ(one.g.size(), v.grid.voxel_count());
    for (std::size_t n = 0; n < one.g.size(); ++n) ASSERT_EQ(one.g[n], two.g[n]);
    EXPECT_NEAR(one.max_magnitude, abc.norm(), 1e-6);
    expect_relative(one.at(4, 3, 2).cast<double>(), gradient_at_voxel(v, 4, 3, 2, e), 1e-7, "field");
    // Trilinear interpolation of a constant field is that constant, also outside the grid (clamped).
    expect_relative(sample_gradient(one, {2.3, 4.7, 1.1}), abc, 1e-6, "sample");
    expect_relative(sample_gradient(one, {-3, 20, 6.5}), abc, 1e-6, "sample outside");
  }
}

TEST(Gradient, SampleGradientInterpolatesTrilinearly) {
  // g_x = i (a field linear in the index) is reproduced exactly between voxels.
  GradientField f;
  f.grid.dims = {4, 3, 2};
  f.g.resize(f.grid.voxel_count());
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 4; ++i) f.g[f.grid.index(i, j, k)] = Eigen::Vector3f(float(i), float(2 * j), float(k));
  const Eigen::Vector3d s = sample_gradient(f, {1.25, 0.5, 0.75});
  EXPECT_NEAR(s.x(), 1.25, 1e-12);
  EXPECT_NEAR(s.y(), 1.0, 1e-12);
  EXPECT_NEAR(s.z(), 0.75, 1e-12);
}

TEST(Gradient, RegressionBeatsCentralDifferencesOnNoisySphere) {
  // Distance field of a sphere (|x - c|) plus seeded uniform noise; the analytic normal is
  // radial. Neumann et al.'s regression averages 26 neighbours, central differences two, so
  // the regression's mean angular error must be lower.
  const int n = 40;
  Volume v;
  v.grid.dims = {n, n, n};
  v.values.resize(v.grid.voxel_count());
  const Eigen::Vector3d c(19.3, 20.1, 19.7);
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> noise(-0.25, 0.25);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) v.values[v.grid.index(i, j, k)] = float((Eigen::Vector3d(i, j, k) - c).norm() + noise(rng));
  double err_central = 0, err_regression = 0;
  int count = 0;
  for (int k = 1; k < n - 1; ++k)
    for (int j = 1; j < n - 1; ++j)
      for (int i = 1; i < n - 1; ++i) {
        const Eigen::Vector3d r = Eigen::Vector3d(i, j, k) - c;
        if (r.norm() < 5 || r.norm() > 17) continue;  // away from the kink at the centre
        err_central += angle_between(gradient_at_voxel(v, i, j, k, GradientEstimator::CentralDifference), r);
        err_regression += angle_between(gradient_at_voxel(v, i, j, k, GradientEstimator::LinearRegression), r);
        ++count;
      }
  ASSERT_GT(count, 1000);
  err_central /= count;
  err_regression /= count;
  EXPECT_LT(err_regression, 0.5 * err_central) << "central " << err_central << " rad, regression " << err_regression << " rad";
  // Staircase data (distances rounded to integers, no noise) favours the regression too.
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) v.values[v.grid.index(i, j, k)] = float(std::round((Eigen::Vector3d(i, j, k) - c).norm()));
  double stair_central = 0, stair_regression = 0;
  count = 0;
  for (int k = 1; k < n - 1; ++k)
    for (int j = 1; j < n - 1; ++j)
      for (int i = 1; i < n - 1; ++i) {
        const Eigen::Vector3d r = Eigen::Vector3d(i, j, k) - c;
        if (r.norm() < 5 || r.norm() > 17) continue;
        stair_central += angle_between(gradient_at_voxel(v, i, j, k, GradientEstimator::CentralDifference), r);
        stair_regression += angle_between(gradient_at_voxel(v, i, j, k, GradientEstimator::LinearRegression), r);
        ++count;
      }
  // Quantized (staircase) data: the artefact TECHNIQUES.md §2 says contour rendering amplifies.
  EXPECT_LT(stair_regression, 0.5 * stair_central);
}

TEST(Gradient, ParseEstimator) {
  EXPECT_EQ(parse_gradient_estimator("central", "x"), GradientEstimator::CentralDifference);
  EXPECT_EQ(parse_gradient_estimator("regression", "x"), GradientEstimator::LinearRegression);
  EXPECT_THROW(parse_gradient_estimator("sobel", "scene.json: gradient"), InputError);
  EXPECT_STREQ(to_string(GradientEstimator::LinearRegression), "regression");
}

TEST(Gradient, ThinAxisGivesZeroComponent) {
  // A single slice has no extent along z: that component is 0, the others stay exact.
  const Volume v = linear_volume({5, 5, 1}, {1, 1, 1}, {2, -1, 0}, 0);
  for (auto e : {GradientEstimator::CentralDifference, GradientEstimator::LinearRegression}) {
    const Eigen::Vector3d g = gradient_at_voxel(v, 2, 2, 0, e);
    EXPECT_NEAR(g.x(), 2, 1e-12);
    EXPECT_NEAR(g.y(), -1, 1e-12);
    EXPECT_EQ(g.z(), 0);
  }
}
