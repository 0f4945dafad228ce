// Reconstruction and ray-box intersection (core/sampling.h): trilinear interpolation is exact
// on trilinear functions, clamps at the border; nearest labels; slab intersection.
#include "core/sampling.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

using namespace fcv;

namespace {

// A trilinear polynomial (each variable at most linear) with small integer coefficients, so
// voxel values are exact in float and trilinear interpolation must reproduce it exactly.
double trilinear_poly(double x, double y, double z) {
  return 3 + 2 * x - y + 0.5 * z + 0.25 * x * y - 0.5 * y * z + 0.125 * x * z + 0.0625 * x * y * z;
}

Volume poly_volume(std::array<int, 3> dims) {
  Volume v;
  v.grid.dims = dims;
  v.grid.spacing = {0.5, 2, 1.5};  // spacing must not matter: sampling is in index coordinates
  v.values.resize(v.grid.voxel_count());
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i) v.values[v.grid.index(i, j, k)] = float(trilinear_poly(i, j, k));
  return v;
}

}  // namespace

TEST(Sampling, TrilinearExactOnTrilinearFunctions) {
  const Volume v = poly_volume({6, 5, 4});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(0, 5), uy(0, 4), uz(0, 3);
  for (int n = 0; n < 500; ++n) {
    const Eigen::Vector3d p(ux(rng), uy(rng), uz(rng));
    EXPECT_NEAR(sample_trilinear(v, p), trilinear_poly(p.x(), p.y(), p.z()), 1e-12) << p.transpose();
  }
  // At voxel centres and on the far faces (index dims - 1) it returns the voxel values.
  EXPECT_EQ(sample_trilinear(v, {5, 4, 3}), double(v.at(5, 4, 3)));
  EXPECT_EQ(sample_trilinear(v, {0, 0, 0}), double(v.at(0, 0, 0)));
  EXPECT_NEAR(sample_trilinear(v, {5, 2.5, 3}), trilinear_poly(5, 2.5, 3), 1e-12);
}

TEST(Sampling, TrilinearClampsToTheBorder) {
  const Volume v = poly_volume({6, 5, 4});
  const Eigen::Vector3d outside[] = {{-1, 2, 1}, {7.5, 2.2, 1.1}, {2.5, -3, 9}, {-10, -10, -10}, {100, 100, 100}};
  for (const auto& p : outside) {
    const Eigen::Vector3d c(std::clamp(p.x(), 0.0, 5.0), std::clamp(p.y(), 0.0, 4.0), std::clamp(p.z(), 0.0, 3.0));
    EXPECT_NEAR(sample_trilinear(v, p), trilinear_poly(c.x(), c.y(), c.z()), 1e-12) << p.transpose();
  }
}

TEST(Sampling, DegenerateAxes) {
  // One voxel along z (a slice): sampling is bilinear in x, y.
  const Volume v = poly_volume({4, 3, 1});
  EXPECT_NEAR(sample_trilinear(v, {1.5, 0.5, 0}), trilinear_poly(1.5, 0.5, 0), 1e-12);
  EXPECT_NEAR(sample_trilinear(v, {1.5, 0.5, 0.7}), trilinear_poly(1.5, 0.5, 0), 1e-12);
}

TEST(Sampling, NearestLabelAndInsideGrid) {
  LabelVolume l;
  l.grid.dims = {3, 3, 3};
  l.labels.resize(27);
  for (std::size_t i = 0; i < 27; ++i) l.labels[i] = std::uint16_t(i);
  EXPECT_EQ(sample_nearest_label(l, {1.4, 0.6, 2.2}), l.at(1, 1, 2));
  EXPECT_EQ(sample_nearest_label(l, {2.49, 2.49, 2.49}), l.at(2, 2, 2));
  EXPECT_EQ(sample_nearest_label(l, {2.6, 1, 1}), 0);  // rounds to index 3: outside
  EXPECT_EQ(sample_nearest_label(l, {-0.6, 1, 1}), 0);
  EXPECT_TRUE(inside_grid(l.grid, {0, 0, 0}));
  EXPECT_TRUE(inside_grid(l.grid, {2, 2, 2}));
  EXPECT_FALSE(inside_grid(l.grid, {2.0001, 1, 1}));
  EXPECT_FALSE(inside_grid(l.grid, {1, -0.0001, 1}));
}

TEST(Sampling, IntersectBox) {
  const Eigen::Vector3d lo(-1, -2, -3), hi(1, 2, 3);
  double t0, t1;
  // Along x through the centre from x = -5.
  ASSERT_TRUE(intersect_box({-5, 0, 0}, {1, 0, 0}, lo, hi, t0, t1));
  EXPECT_DOUBLE_EQ(t0, 4);
  EXPECT_DOUBLE_EQ(t1, 6);
  // Diagonal ray from (-4,-4,-4): slabs entered at t = 3, 2, 1 (times sqrt 3), left at 5, 6, 7.
  const Eigen::Vector3d d = Eigen::Vector3d(1, 1, 1).normalized();
  ASSERT_TRUE(intersect_box({-4, -4, -4}, d, lo, hi, t0, t1));
  EXPECT_NEAR(t0, 3 * std::sqrt(3.0), 1e-12);  // enters through x = -1
  EXPECT_NEAR(t1, 5 * std::sqrt(3.0), 1e-12);  // leaves through x = 1
  // Starting inside: t0 < 0 < t1.
  ASSERT_TRUE(intersect_box({0, 0, 0}, {0, 0, -1}, lo, hi, t0, t1));
  EXPECT_DOUBLE_EQ(t0, -3);
  EXPECT_DOUBLE_EQ(t1, 3);
  // Misses: beside the box, and parallel to a slab outside it.
  EXPECT_FALSE(intersect_box({-5, 3, 0}, {1, 0, 0}, lo, hi, t0, t1));
  EXPECT_FALSE(intersect_box({0, 0, 4}, {1, 0, 0}, lo, hi, t0, t1));
  EXPECT_FALSE(intersect_box({-5, 0, 0}, Eigen::Vector3d(1, 1, 0).normalized(), lo, hi, t0, t1));
  // Parallel inside the slab: hits.
  EXPECT_TRUE(intersect_box({0, 1.5, -10}, {0, 0, 1}, lo, hi, t0, t1));
  EXPECT_DOUBLE_EQ(t0, 7);
  EXPECT_DOUBLE_EQ(t1, 13);
  // The box behind the origin still reports the (negative) interval: callers clip to t >= 0.
  ASSERT_TRUE(intersect_box({5, 0, 0}, {1, 0, 0}, lo, hi, t0, t1));
  EXPECT_DOUBLE_EQ(t0, -6);
  EXPECT_DOUBLE_EQ(t1, -4);
}
