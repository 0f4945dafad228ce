#include "core/sampling.h"

#include <algorithm>
#include <cmath>

namespace fcv {

double sample_trilinear(const Volume& v, const Eigen::Vector3d& p) {
  const auto& d = v.grid.dims;
  double c[3];
  int i0[3], i1[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    c[a] = std::clamp(p[a], 0.0, double(d[a] - 1));
    i0[a] = std::min(int(std::floor(c[a])), d[a] - 1);
    i1[a] = std::min(i0[a] + 1, d[a] - 1);
    f[a] = c[a] - i0[a];
  }
  auto at = [&](int x, int y, int z) { return double(v.at(x, y, z)); };
  const double c00 = at(i0[0], i0[1], i0[2]) * (1 - f[0]) + at(i1[0], i0[1], i0[2]) * f[0];
  const double c10 = at(i0[0], i1[1], i0[2]) * (1 - f[0]) + at(i1[0], i1[1], i0[2]) * f[0];
  const double c01 = at(i0[0], i0[1], i1[2]) * (1 - f[0]) + at(i1[0], i0[1], i1[2]) * f[0];
  const double c11 = at(i0[0], i1[1], i1[2]) * (1 - f[0]) + at(i1[0], i1[1], i1[2]) * f[0];
  const double c0 = c00 * (1 - f[1]) + c10 * f[1];
  const double c1 = c01 * (1 - f[1]) + c11 * f[1];
  return c0 * (1 - f[2]) + c1 * f[2];
}

std::uint16_t sample_nearest_label(const LabelVolume& labels, const Eigen::Vector3d& p) {
  const int i = int(std::lround(p.x())), j = int(std::lround(p.y())), k = int(std::lround(p.z()));
  if (!labels.grid.contains(i, j, k)) return 0;
  return labels.at(i, j, k);
}

bool inside_grid(const Grid& g, const Eigen::Vector3d& p) {
  for (int a = 0; a < 3; ++a)
    if (p[a] < 0 || p[a] > g.dims[a] - 1) return false;
  return true;
}

bool intersect_box(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, const Eigen::Vector3d& lo,
                   const Eigen::Vector3d& hi, double& t_enter, double& t_exit) {
  t_enter = -INFINITY;
  t_exit = INFINITY;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(dir[a]) < 1e-300) {
      if (origin[a] < lo[a] || origin[a] > hi[a]) return false;
      continue;
    }
    double t0 = (lo[a] - origin[a]) / dir[a], t1 = (hi[a] - origin[a]) / dir[a];
    if (t0 > t1) std::swap(t0, t1);
    t_enter = std::max(t_enter, t0);
    t_exit = std::min(t_exit, t1);
  }
  return t_exit >= t_enter;
}

}  // namespace fcv
