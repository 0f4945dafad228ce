#include "reference/rbf/point_bins.h"

#include <algorithm>
#include <cmath>

namespace fcv::rbf {

PointBins::PointBins(const std::vector<Eigen::Vector3d>& positions, double points_per_bin) : positions_(positions) {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  if (!positions.empty()) {
    lo = hi = positions[0];
    for (const auto& p : positions) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  const Eigen::Vector3d extent = hi - lo;
  const double longest = std::max(extent.maxCoeff(), 1e-300);
  // Cubic bins sized for the requested occupancy; flat axes (extent ~ 0) get one bin.
  const double bins_wanted = std::max(1.0, double(positions.size()) / std::max(points_per_bin, 1.0));
  double volume = 1;
  int live_axes = 0;
  for (int a = 0; a < 3; ++a)
    if (extent[a] > 1e-9 * longest) {
      volume *= extent[a];
      ++live_axes;
    }
  const double side = live_axes ? std::pow(volume / bins_wanted, 1.0 / live_axes) : 1.0;
  for (int a = 0; a < 3; ++a) {
    dims_[a] = extent[a] > 1e-9 * longest ? std::clamp(int(std::ceil(extent[a] / side)), 1, 1024) : 1;
    cell_[a] = extent[a] > 0 ? extent[a] / dims_[a] : 1.0;
  }
  origin_ = lo;

  const std::size_t nbins = std::size_t(dims_[0]) * dims_[1] * dims_[2];
  std::vector<std::uint32_t> bin_of(positions.size());
  start_.assign(nbins + 1, 0);
  for (std::size_t p = 0; p < positions.size(); ++p) {
    std::array<int, 3> c;
    for (int a = 0; a < 3; ++a) c[a] = std::clamp(int((positions[p][a] - origin_[a]) / cell_[a]), 0, dims_[a] - 1);
    bin_of[p] = std::uint32_t(bin_index(c[0], c[1], c[2]));
    ++start_[bin_of[p] + 1];
  }
  for (std::size_t b = 0; b < nbins; ++b) start_[b + 1] += start_[b];
  points_.resize(positions.size());
  std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t p = 0; p < positions.size(); ++p) points_[fill[bin_of[p]]++] = std::uint32_t(p);
}

void PointBins::cell_range(const Eigen::Vector3d& center, double radius, std::array<int, 3>& lo, std::array<int, 3>& hi) const {
  for (int a = 0; a < 3; ++a) {
    const double l = (center[a] - radius - origin_[a]) / cell_[a];
    const double h = (center[a] + radius - origin_[a]) / cell_[a];
    lo[a] = int(std::clamp(std::floor(l), 0.0, double(dims_[a] - 1)));
    hi[a] = int(std::clamp(std::floor(h), 0.0, double(dims_[a] - 1)));
  }
}

PointBins::BallLists PointBins::balls_per_bin(const std::vector<Eigen::Vector3d>& centers,
                                              const std::vector<double>& radii) const {
  BallLists out;
  const std::size_t nbins = bin_count();
  std::vector<std::size_t> count(nbins + 1, 0);
  auto each_bin = [&](std::size_t i, auto&& fn) {
    if (!(radii[i] > 0)) return;
    std::array<int, 3> lo, hi;
    cell_range(centers[i], radii[i], lo, hi);
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int b = lo[0]; b <= hi[0]; ++b) fn(bin_index(b, j, k));
  };
  for (std::size_t i = 0; i < centers.size(); ++i) each_bin(i, [&](std::size_t b) { ++count[b + 1]; });
  for (std::size_t b = 0; b < nbins; ++b) count[b + 1] += count[b];
  out.offsets = count;
  out.list.resize(count[nbins]);
  for (std::size_t i = 0; i < centers.size(); ++i)
    each_bin(i, [&](std::size_t b) { out.list[count[b]++] = std::uint32_t(i); });
  return out;
}

}  // namespace fcv::rbf
