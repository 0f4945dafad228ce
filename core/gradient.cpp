#include "core/gradient.h"

#include "core/error.h"
#include "core/parallel.h"

#include <algorithm>
#include <cmath>

namespace fcv {

GradientEstimator parse_gradient_estimator(const std::string& s, const std::string& where) {
  if (s == "central") return GradientEstimator::CentralDifference;
  if (s == "regression") return GradientEstimator::LinearRegression;
  fail_input(where, "unknown gradient estimator '" + s + "', expected \"central\" or \"regression\"");
}

const char* to_string(GradientEstimator e) {
  return e == GradientEstimator::CentralDifference ? "central" : "regression";
}

// Central (or, at the border, one-sided) difference along one axis.
static double difference(const Volume& v, int i, int j, int k, int axis) {
  const auto& d = v.grid.dims;
  int p[3] = {i, j, k};
  if (d[axis] < 2) return 0.0;
  int lo[3] = {i, j, k}, hi[3] = {i, j, k};
  lo[axis] = std::max(p[axis] - 1, 0);
  hi[axis] = std::min(p[axis] + 1, d[axis] - 1);
  const double h = (hi[axis] - lo[axis]) * v.grid.spacing[axis];
  return (double(v.at(hi[0], hi[1], hi[2])) - double(v.at(lo[0], lo[1], lo[2]))) / h;
}

// Neumann et al. 2000: weighted least-squares plane f ~ A x + B y + C z + D over the 3x3x3
// neighbourhood with weights 1/|offset| (offsets in world units). For a neighbourhood that is
// symmetric on every axis the normal equations decouple: A = sum w f x / sum w x^2. At the
// border an axis without neighbours on both sides is restricted to offset 0 (which keeps the
// set symmetric) and its component falls back to a one-sided difference.
static Eigen::Vector3d regression(const Volume& v, int i, int j, int k) {
  const auto& d = v.grid.dims;
  const auto& s = v.grid.spacing;
  const int c[3] = {i, j, k};
  bool full[3];
  for (int a = 0; a < 3; ++a) full[a] = c[a] > 0 && c[a] < d[a] - 1;
  double num[3] = {0, 0, 0}, den[3] = {0, 0, 0};
  for (int dz = -1; dz <= 1; ++dz) {
    if (dz && !full[2]) continue;
    for (int dy = -1; dy <= 1; ++dy) {
      if (dy && !full[1]) continue;
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx && !full[0]) continue;
        if (!dx && !dy && !dz) continue;
        const double o[3] = {dx * s.x(), dy * s.y(), dz * s.z()};
        const double w = 1.0 / std::sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
        const double f = v.at(i + dx, j + dy, k + dz);
        for (int a = 0; a < 3; ++a) {
          num[a] += w * f * o[a];
          den[a] += w * o[a] * o[a];
        }
      }
    }
  }
  Eigen::Vector3d g;
  for (int a = 0; a < 3; ++a) g[a] = full[a] ? num[a] / den[a] : difference(v, i, j, k, a);
  return g;
}

Eigen::Vector3d gradient_at_voxel(const Volume& v, int i, int j, int k, GradientEstimator e) {
  if (e == GradientEstimator::LinearRegression) return regression(v, i, j, k);
  return {difference(v, i, j, k, 0), difference(v, i, j, k, 1), difference(v, i, j, k, 2)};
}

GradientField compute_gradients(const Volume& v, GradientEstimator e, int threads) {
  GradientField f;
  f.grid = v.grid;
  f.g.resize(v.grid.voxel_count());
  const auto& d = v.grid.dims;
  parallel_for(0, std::size_t(d[2]), threads, [&](std::size_t k) {
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i) f.g[v.grid.index(i, j, int(k))] = gradient_at_voxel(v, i, j, int(k), e).cast<float>();
  });
  float m = 0;
  for (const auto& g : f.g) m = std::max(m, g.norm());
  f.max_magnitude = m;
  return f;
}

Eigen::Vector3d sample_gradient(const GradientField& f, const Eigen::Vector3d& p) {
  const auto& d = f.grid.dims;
  int i0[3], i1[3];
  double w[3];
  for (int a = 0; a < 3; ++a) {
    const double c = std::clamp(p[a], 0.0, double(d[a] - 1));
    i0[a] = std::min(int(std::floor(c)), d[a] - 1);
    i1[a] = std::min(i0[a] + 1, d[a] - 1);
    w[a] = c - i0[a];
  }
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (int corner = 0; corner < 8; ++corner) {
    const int x = corner & 1 ? i1[0] : i0[0], y = corner & 2 ? i1[1] : i0[1], z = corner & 4 ? i1[2] : i0[2];
    const double wt = (corner & 1 ? w[0] : 1 - w[0]) * (corner & 2 ? w[1] : 1 - w[1]) * (corner & 4 ? w[2] : 1 - w[2]);
    r += wt * f.at(x, y, z).cast<double>();
  }
  return r;
}

}  // namespace fcv
