#include "reference/twolevel/distance_field.h"

#include "core/parallel.h"

#include <cmath>
#include <limits>
#include <vector>

namespace fcv {

namespace {

constexpr double kFar = std::numeric_limits<double>::infinity();

// One line of the 1D squared distance transform: d(p) = min_q ((p - q) h)^2 + f(q), by the
// lower envelope of the parabolas rooted at the finite f(q) (Felzenszwalb & Huttenlocher,
// Algorithm 1). `v` and `z` are scratch space of n and n + 1 entries.
void transform_line(std::vector<double>& f, double h, std::vector<int>& v, std::vector<double>& z,
                    std::vector<double>& out) {
  const int n = int(f.size());
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == kFar) continue;
    const double xq = q * h;
    while (k >= 0) {
      const double xv = v[k] * h;
      const double s = ((f[q] + xq * xq) - (f[v[k]] + xv * xv)) / (2 * (xq - xv));
      if (s > z[k]) {
        ++k;
        v[k] = q;
        z[k] = s;
        z[k + 1] = kFar;
        break;
      }
      --k;
    }
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kFar;
      z[1] = kFar;
    }
  }
  out.assign(n, kFar);
  if (k < 0) return;
  int j = 0;
  for (int p = 0; p < n; ++p) {
    const double x = p * h;
    while (z[j + 1] < x) ++j;
    const double d = x - v[j] * h;
    out[p] = d * d + f[v[j]];
  }
}

}  // namespace

Volume distance_to_label(const LabelVolume& labels, std::uint16_t target, int threads) {
  const Grid& g = labels.grid;
  const auto& d = g.dims;
  std::vector<double> sq(g.voxel_count());
  for (std::size_t i = 0; i < sq.size(); ++i) sq[i] = labels.labels[i] == target ? 0.0 : kFar;

  // Axis a: lines indexed by the other two coordinates.
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    const int n = d[a];
    parallel_for(0, std::size_t(d[c]), threads, [&](std::size_t kc) {
      std::vector<double> f(n), out;
      std::vector<int> v(n);
      std::vector<double> z(n + 1);
      int ijk[3];
      for (int kb = 0; kb < d[b]; ++kb) {
        ijk[b] = kb;
        ijk[c] = int(kc);
        for (int p = 0; p < n; ++p) {
          ijk[a] = p;
          f[p] = sq[g.index(ijk[0], ijk[1], ijk[2])];
        }
        transform_line(f, g.spacing[a], v, z, out);
        for (int p = 0; p < n; ++p) {
          ijk[a] = p;
          sq[g.index(ijk[0], ijk[1], ijk[2])] = out[p];
        }
      }
    });
  }

  Volume dist;
  dist.name = labels.name + " distance to label " + std::to_string(target);
  dist.grid = g;
  dist.values.resize(sq.size());
  const double none = g.extent().norm();
  for (std::size_t i = 0; i < sq.size(); ++i) dist.values[i] = float(sq[i] == kFar ? none : std::sqrt(sq[i]));
  dist.update_range();
  return dist;
}

}  // namespace fcv
