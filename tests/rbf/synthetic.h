// Small synthetic inputs for the RBF tests: fields sampled on a regular grid.
#pragma once
#include "reference/rbf/rbf_model.h"
#include "reference/rbf/scalar_points.h"

#include <functional>
#include <random>

namespace fcv::rbf::test {

// f sampled at (i, j, k) * spacing, x fastest.
inline ScalarPoints grid_points(int nx, int ny, int nz, double spacing, const std::function<double(const Eigen::Vector3d&)>& f) {
  ScalarPoints pts;
  pts.name = "synthetic";
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const Eigen::Vector3d x = spacing * Eigen::Vector3d(i, j, k);
        pts.positions.push_back(x);
        pts.values.push_back(f(x));
      }
  pts.source_bytes = pts.size() * sizeof(float);
  pts.update_extent();
  return pts;
}

// A field that is itself a sum of three well separated Gaussians plus a bias, on [0, 19]^3.
inline Model three_gaussians() {
  Model m;
  m.bias = 1.0;
  m.add({5, 5, 5}, 2.0, 10.0);
  m.add({14, 12, 6}, 2.5, -6.0);
  m.add({8, 14, 14}, 1.8, 8.0);
  return m;
}

// A smooth non-RBF field: products of sines, range about [-1, 1].
inline double smooth_field(const Eigen::Vector3d& x) {
  return std::sin(0.35 * x.x()) * std::cos(0.27 * x.y()) + 0.5 * std::sin(0.22 * (x.z() + x.x()));
}

// 300 Gaussians of mixed sign and width scattered over [0, 20]^3, bias 0.25, range [-2, 2]: the
// octree tests' random models.
inline Model random_model(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(0, 20), width(0.4, 2.0), weight(0.05, 1.0), sign(0, 1);
  Model m;
  m.bias = 0.25;
  for (int i = 0; i < 300; ++i) m.add({pos(rng), pos(rng), pos(rng)}, width(rng), (sign(rng) < 0.5 ? -1 : 1) * weight(rng));
  m.input.bounds = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(20)};
  m.input.range = {-2, 2};
  return m;
}

}  // namespace fcv::rbf::test
