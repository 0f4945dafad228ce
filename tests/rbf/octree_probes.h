// Probe points for octree tests: where the octree's sum is most likely to differ from the full sum.
#pragma once
#include "accelerated/rbf/octree.h"

#include <random>
#include <vector>

namespace fcv::rbf::test {

// `count` seeded random points in [0, 20]^3 (the random_model domain), then every leaf's corners
// and face centres (where the cell lists change).
inline std::vector<Eigen::Vector3d> probe_points(const Octree& octree, unsigned seed, int count) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(0, 20);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < count; ++i) pts.push_back({pos(rng), pos(rng), pos(rng)});
  for (const OctreeCell& c : octree.cells()) {
    if (!c.leaf()) continue;
    const Eigen::Vector3d mid = 0.5 * (c.lo + c.hi);
    for (int k = 0; k < 8; ++k)
      pts.push_back({(k & 1) ? c.hi.x() : c.lo.x(), (k & 2) ? c.hi.y() : c.lo.y(), (k & 4) ? c.hi.z() : c.lo.z()});
    for (int a = 0; a < 3; ++a)
      for (double side : {c.lo[a], c.hi[a]}) {
        Eigen::Vector3d p = mid;
        p[a] = side;
        pts.push_back(p);
      }
  }
  return pts;
}

}  // namespace fcv::rbf::test
