// Error bounds of the octree variants, derived operation by operation, for the tests that compare
// them with the double sums of rbf_model.h (test_octree.cpp, test_accel_batches.cpp):
//  - the octree's own bound (seed paper §5): what the RBFs left out of a leaf can add there;
//  - the rounding of the float paths (gaussian_batch.h on the CPU, the "reconstruct" kernel of
//    octree_opencl.cpp), with float or half storage of the cell-local coordinates.
#pragma once
#include "accelerated/rbf/gaussian_batch.h"
#include "accelerated/rbf/octree.h"
#include "reference/rbf/render_frame.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

namespace fcv::rbf::test {

// ---- the octree's bound (octree.h) --------------------------------------------------------

// sup over the leaf's box of |w_i φ_i|: at the box point nearest the centre.
inline double sup_in_leaf(const Model& m, std::size_t i, const OctreeCell& leaf) {
  const Eigen::Vector3d& mu = m.centers[i];
  const double t = (mu - mu.cwiseMax(leaf.lo).cwiseMin(leaf.hi)).squaredNorm() / (m.widths[i] * m.widths[i]);
  return std::abs(m.weights[i]) * radial_basis(m.basis, t).value;
}

// The model indices a leaf evaluates (its SoA list without padding).
inline std::vector<char> evaluated_in_leaf(const Octree& octree, const OctreeCell& leaf) {
  std::vector<char> in(octree.model().size(), 0);
  for (std::uint32_t j = leaf.offset; j < leaf.offset + leaf.count; ++j) in[octree.rbfs().index[j]] = 1;
  return in;
}

// What the leaf leaves out, by the octree's rules: `largest`, the largest sup_in_leaf of one RBF
// left out (the per-RBF rule keeps it ≤ ε), and `sum`, their sum: |octree − full sum| ≤ sum
// anywhere in the leaf (the total rule keeps sum < ε). `in` marks the RBFs evaluated there.
struct OmittedBound {
  double largest = 0, sum = 0;
};
inline OmittedBound omitted_bound(const Model& m, const OctreeCell& leaf, const std::vector<char>& in) {
  OmittedBound b;
  for (std::size_t i = 0; i < m.size(); ++i)
    if (!in[i]) {
      const double s = sup_in_leaf(m, i, leaf);
      b.largest = std::max(b.largest, s);
      b.sum += s;
    }
  return b;
}

// ---- float rounding -----------------------------------------------------------------------

constexpr double kFloatU = 0x1p-24;   // unit roundoff of float (round to nearest)
constexpr double kDoubleU = 0x1p-53;  // of double
constexpr double kHalfU = 0x1p-11;    // of IEEE half (10 stored mantissa bits)
// Relative error of exp2_nonpositive (gaussian_batch.h: 2.4e-7 with float rounding), asserted on
// a grid by RbfOctree.FloatExp2IsAccurate.
constexpr double kExp2Rel = 3e-7;

inline double gamma(double n, double u) { return n * u / (1 - n * u); }  // Higham's γ_n: n roundings

// Rounding of a stored cell-local coordinate q: |q̂ − q| ≤ rel |q| + abs.
struct Storage {
  double rel, abs;
};
// double → float.
inline constexpr Storage kFloatStorage{kFloatU, 0x1p-150};
// double → float → half (octree_opencl.cpp's to_half of the float): relative u + 2^-11 (1 + u); below
// half's smallest normal 2^-14 the spacing is 2^-24, so an absolute 2^-25 more.
inline constexpr Storage kHalfStorage{kFloatU + kHalfU * (1 + kFloatU), 0x1p-25};

// Bound on |the float batch sum over the leaf's list at x − the same sum in exact arithmetic|,
// for positions and centres stored as `s` and float arithmetic (gaussian_batch.h, the kernel), per
// term t_j = w_j 2^(−e_j), e_j = a_j ‖d_j‖², d_j = (x − o) − (μ_j − o), o the leaf's origin:
//   d̂_k = fl(p̂_k − ĉ_k):  |d̂_k − d_k| ≤ Δ_k = r (1 + u) + u |d_k|,  r = s.rel (|p_k| + |c_k|) + 2 s.abs
//   ‖d̂‖² in float (3 roundings, with or without FMA):  |ŝ − s| ≤ Σ Δ_k (2|d_k| + Δ_k) + γ_3 (s + that)
//   ê = fl(â ŝ), â = a (1 ± u):  |ê − e| ≤ a ((2u + u²) s + (1 + u)² |ŝ − s|)
//   2^(−ê): relative kExp2Rel, times 2^|ê − e|; ŵ = w (1 ± u), the product rounded once more (or fused):
//   |t̂_j − t_j| ≤ |t_j| ρ_j,  ρ_j = (1 + u)² (1 + kExp2Rel) 2^|ê − e| − 1  (+ |w| 2^-126 for the clamp at −126)
// and the running sum of `count` terms: γ_count Σ |t̂_j| (Higham, recursive summation).
// `sum_abs` receives Σ |t̂_j| (for the roundings that follow).
inline double batch_sum_bound(const Octree& octree, const OctreeCell& leaf, const Eigen::Vector3d& x, Storage s,
                              double* sum_abs = nullptr) {
  const Model& m = octree.model();
  const double u = kFloatU;
  const Eigen::Vector3d p = x - leaf.origin;
  double bound = 0, total = 0;
  for (std::uint32_t j = leaf.offset; j < leaf.offset + leaf.count; ++j) {
    const std::uint32_t i = octree.rbfs().index[j];
    const Eigen::Vector3d c = m.centers[i] - leaf.origin, d = p - c;
    const double a = std::numbers::log2e / (2 * m.widths[i] * m.widths[i]);
    const double sq = d.squaredNorm();
    double dsq = 0;
    for (int k = 0; k < 3; ++k) {
      const double r = s.rel * (std::abs(p[k]) + std::abs(c[k])) + 2 * s.abs;
      const double delta = r * (1 + u) + u * std::abs(d[k]);
      dsq += delta * (2 * std::abs(d[k]) + delta);
    }
    dsq += gamma(3, u) * (sq + dsq);
    const double de = a * ((2 * u + u * u) * sq + (1 + u) * (1 + u) * dsq);
    const double t = std::abs(m.weights[i]) * std::exp2(-a * sq);
    const double rho = (1 + u) * (1 + u) * (1 + kExp2Rel) * std::exp2(de) - 1 + 8 * kDoubleU;
    bound += t * rho + std::abs(m.weights[i]) * 0x1p-126;
    total += t * (1 + rho);
  }
  if (sum_abs) *sum_abs = total;
  return bound + gamma(double(leaf.count), u) * total;
}

// Bound on |a fragment's value from the variants − Octree::evaluate(x)| (octree_fragments.cpp):
// the batch sum (above), then in float the bias and the corner error at the float position
// (CellTraversal::offset: fl(bias) + fl(e(x̂)), the trilinear e moved by |x̂_k − x_k| times its slope
// ≤ (max − min corner) / extent_k), the two added, and the offset added to the sum; the double
// reference sum Octree::evaluate has its own (count + 2) roundings.
inline double fragment_bound(const Octree& octree, const Eigen::Vector3d& x, Storage s) {
  const int leaf_index = octree.leaf_of(x);
  const OctreeCell& leaf = octree.cells()[std::size_t(leaf_index)];
  const double u = kFloatU;
  double sum_abs = 0;
  const double batch = batch_sum_bound(octree, leaf, x, s, &sum_abs);
  const double bias = std::abs(octree.model().bias);
  double corner = 0, slope_term = 0;
  if (leaf.has_corner_error) {
    corner = std::abs(octree.corner_error(leaf_index, x));
    const auto [lo, hi] = std::minmax_element(leaf.corner_error.begin(), leaf.corner_error.end());
    const Eigen::Vector3d p = x - leaf.origin;
    for (int k = 0; k < 3; ++k) slope_term += kFloatU * std::abs(p[k]) * (*hi - *lo) / (leaf.hi[k] - leaf.lo[k]);
  }
  const double offset = bias + corner + slope_term;
  const double offset_rounding = u * bias + slope_term + u * corner + u * offset * (1 + u);
  const double final_add = u * (sum_abs + batch + offset + offset_rounding) * (1 + u);
  const double reference = gamma(double(leaf.count) + 2, kDoubleU) * (sum_abs + offset);
  return batch + offset_rounding + final_add + reference;
}

// ---- a frame's fragments against the bound ----------------------------------------------------

// Every fragment's position, in RenderOutput::field order (render_frame.h).
inline std::vector<Eigen::Vector3d> fragment_positions(const RenderFrame& frame) {
  std::vector<Eigen::Vector3d> where(frame.fragment_count());
  for (int y = 0; y < frame.height(); ++y)
    for (int x = 0; x < frame.width(); ++x)
      for (int k = frame.span(x, y).begin; k < frame.span(x, y).end; ++k)
        where[frame.field_offset(x, y) + std::size_t(k - frame.span(x, y).begin)] = frame.fragment(x, y, k);
  return where;
}

// The worst fragment of `field` against Octree::evaluate by |error| / fragment_bound: ratio ≤ 1
// everywhere is what the derivation promises.
struct FragmentCheck {
  double worst_ratio = 0, error = 0, bound = 0;  // at the worst fragment
  double max_error = 0, max_bound = 0;           // over all fragments
  std::size_t index = 0;
  std::string describe() const {
    return "worst fragment " + std::to_string(index) + ": |error| " + std::to_string(error) + " vs bound " +
           std::to_string(bound) + " (ratio " + std::to_string(worst_ratio) + "); max |error| " + std::to_string(max_error) +
           ", max bound " + std::to_string(max_bound);
  }
};
inline FragmentCheck check_fragments(const std::vector<double>& field, const Octree& octree,
                                     const std::vector<Eigen::Vector3d>& where, Storage s) {
  FragmentCheck c;
  for (std::size_t f = 0; f < field.size(); ++f) {
    const double error = std::abs(field[f] - octree.evaluate(where[f])), bound = fragment_bound(octree, where[f], s);
    c.max_error = std::max(c.max_error, error);
    c.max_bound = std::max(c.max_bound, bound);
    if (!(error <= c.worst_ratio * bound)) c = {error / bound, error, bound, c.max_error, c.max_bound, f};
  }
  return c;
}

}  // namespace fcv::rbf::test
