// A uniform grid of bins over a point set: which points lie near a place, and, for a set of
// balls (RBFs with their radius of influence), which balls reach each bin. The encoder uses it
// to evaluate truncated RBF sums (seed paper §4: "truncated Gaussians") over many points and to
// gather the points around a new centre. Bins own disjoint point sets, so work split by bin
// writes disjoint outputs (core/parallel.h's rule).
#pragma once
#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

namespace fcv::rbf {

class PointBins {
 public:
  // About `points_per_bin` points per bin on average.
  PointBins(const std::vector<Eigen::Vector3d>& positions, double points_per_bin);

  std::size_t bin_count() const { return start_.size() - 1; }
  // Points of bin b (indices into the positions given to the constructor), ascending.
  const std::uint32_t* begin(std::size_t b) const { return points_.data() + start_[b]; }
  const std::uint32_t* end(std::size_t b) const { return points_.data() + start_[b + 1]; }

  // Calls visit(point, bin) for every point with ‖x − center‖ ≤ radius, in ascending bin then point order.
  template <class Visit>
  void for_each_in_ball(const Eigen::Vector3d& center, double radius, Visit&& visit) const {
    std::array<int, 3> lo, hi;
    cell_range(center, radius, lo, hi);
    const double r2 = radius * radius;
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i) {
          const std::size_t b = bin_index(i, j, k);
          for (const std::uint32_t* p = begin(b); p != end(b); ++p)
            if ((positions_[*p] - center).squaredNorm() <= r2) visit(*p, b);
        }
  }

  // For balls (centers[i], radii[i]): per bin, the ascending indices of the balls whose bounding
  // box overlaps it. CSR: balls of bin b are list[offsets[b] .. offsets[b+1]).
  struct BallLists {
    std::vector<std::size_t> offsets;
    std::vector<std::uint32_t> list;
  };
  BallLists balls_per_bin(const std::vector<Eigen::Vector3d>& centers, const std::vector<double>& radii) const;

 private:
  void cell_range(const Eigen::Vector3d& center, double radius, std::array<int, 3>& lo, std::array<int, 3>& hi) const;
  std::size_t bin_index(int i, int j, int k) const {
    return (std::size_t(k) * std::size_t(dims_[1]) + std::size_t(j)) * std::size_t(dims_[0]) + std::size_t(i);
  }

  const std::vector<Eigen::Vector3d>& positions_;
  Eigen::Vector3d origin_;
  Eigen::Vector3d cell_;  // bin size per axis (> 0)
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<std::size_t> start_;     // CSR over bins
  std::vector<std::uint32_t> points_;
};

}  // namespace fcv::rbf
