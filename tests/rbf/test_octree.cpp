// The octree of accelerated/rbf (seed paper §5) against the full sum of rbf_model.h.
#include "accelerated/rbf/octree.h"
#include "accelerated/rbf/gaussian_batch.h"
#include "tests/rbf/float_bound.h"
#include "tests/rbf/octree_probes.h"
#include "tests/rbf/synthetic.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

namespace fcv::rbf {
namespace {

using test::probe_points;
using test::random_model;

// The bound of the octree's double sum (octree.h): the RBFs a leaf leaves out add at most the sum of
// their sup |w φ| over the cell (computed once per leaf), plus the (N + 2) double roundings of each
// of the two sums.
class OctreeBound {
 public:
  explicit OctreeBound(const Octree& octree) : octree_(octree), omitted_(octree.cells().size(), 0) {
    for (std::size_t c = 0; c < octree.cells().size(); ++c)
      if (const OctreeCell& leaf = octree.cells()[c]; leaf.leaf())
        omitted_[c] = test::omitted_bound(octree.model(), leaf, test::evaluated_in_leaf(octree, leaf)).sum;
  }
  double at(const Eigen::Vector3d& x) const {
    const Model& m = octree_.model();
    double sum_abs = std::abs(m.bias);
    for (std::size_t i = 0; i < m.size(); ++i)
      sum_abs += std::abs(m.weights[i]) * radial_basis(m.basis, (x - m.centers[i]).squaredNorm() / (m.widths[i] * m.widths[i])).value;
    return omitted_[std::size_t(octree_.leaf_of(x))] + 2 * test::gamma(double(m.size()) + 2, test::kDoubleU) * sum_abs;
  }
  // The largest leaf's sum (the total rule keeps it below ε).
  double largest_leaf_sum() const { return *std::max_element(omitted_.begin(), omitted_.end()); }

 private:
  const Octree& octree_;
  std::vector<double> omitted_;
};

// The worst |f(x) − full sum| / bound(x) over the points, for f the octree's sum or an altered one.
template <class F>
double worst_ratio(const Octree& octree, const OctreeBound& bound, const std::vector<Eigen::Vector3d>& pts, F f) {
  double worst = 0;
  for (const Eigen::Vector3d& x : pts) worst = std::max(worst, std::abs(f(x) - octree.model().evaluate(x)) / bound.at(x));
  return worst;
}

// The rule of each leaf's list: per-RBF, no RBF left out exceeds ε anywhere in the leaf; total, those
// left out add up to less than ε. Returns the largest value of the rule's quantity over the leaves
// (≤ ε when the rule holds); `drop`: evaluate it as if that model RBF were left out of every leaf.
double worst_leaf_rule(const Octree& octree, bool total, int drop = -1) {
  double worst = 0;
  for (const OctreeCell& leaf : octree.cells()) {
    if (!leaf.leaf()) continue;
    std::vector<char> in = test::evaluated_in_leaf(octree, leaf);
    if (drop >= 0) in[std::size_t(drop)] = 0;
    const test::OmittedBound b = test::omitted_bound(octree.model(), leaf, in);
    worst = std::max(worst, total ? b.sum : b.largest);
  }
  return worst;
}

// The per-RBF rule (§5): every RBF left out of a leaf stays below ε there, and the octree's sum
// differs from the full sum by at most the left-out RBFs' sum of sup |w φ| over the leaf (before:
// (RBFs not listed) · ε, about 1.1 on this range of 4). Negative controls: an RBF dropped from a
// leaf, or a weight perturbed by 10%, must break the same bound.
TEST(RbfOctree, EqualsFullSumWithinTheLeftOutRbfsBound) {
  const Model model = random_model(7);
  OctreeSettings s;
  s.epsilon = 1e-3;
  s.max_rbfs_per_cell = 24;
  const Octree octree(model, s);
  EXPECT_GT(octree.leaf_count(), 8);
  EXPECT_LT(octree.max_rbfs_per_cell(), model.size());
  EXPECT_DOUBLE_EQ(octree.epsilon(), 4e-3);  // relative to the range [-2, 2]
  EXPECT_LE(worst_leaf_rule(octree, false), octree.epsilon());
  std::vector<Eigen::Vector3d> pts = probe_points(octree, 11, 2000);
  for (const Eigen::Vector3d& mu : model.centers) pts.push_back(mu);  // where one RBF weighs most
  const OctreeBound bound(octree);
  double max_bound = 0, max_error = 0;
  for (const Eigen::Vector3d& x : pts) {
    max_bound = std::max(max_bound, bound.at(x));
    max_error = std::max(max_error, std::abs(octree.evaluate(x) - model.evaluate(x)));
  }
  const double worst = worst_ratio(octree, bound, pts, [&](const Eigen::Vector3d& x) { return octree.evaluate(x); });
  EXPECT_LE(worst, 1.0);
  EXPECT_LT(max_bound, 0.05);
  std::cout << "[ measured ] per-RBF octree: max |error| " << max_error << ", max bound " << max_bound << " (old bound up to "
            << double(model.size()) * octree.epsilon() << "), worst error/bound " << worst << "\n";

  // The heaviest RBF, dropped from its leaf (as if the octree's list lost it), or its weight off by 10%
  // (≥ 0.1 at its centre, twice the largest bound).
  std::size_t k = 0;
  for (std::size_t i = 1; i < model.size(); ++i)
    if (std::abs(model.weights[i]) > std::abs(model.weights[k])) k = i;
  ASSERT_GT(std::abs(model.weights[k]), 0.99);
  auto term = [&](const Eigen::Vector3d& x) {
    return model.weights[k] * radial_basis(model.basis, (x - model.centers[k]).squaredNorm() / (model.widths[k] * model.widths[k])).value;
  };
  const Eigen::Vector3d& mu = model.centers[k];
  EXPECT_GT(worst_ratio(octree, bound, {mu}, [&](const Eigen::Vector3d& x) { return octree.evaluate(x) - term(x); }), 1.0)
      << "an RBF dropped from its leaf must break the bound";
  EXPECT_GT(worst_leaf_rule(octree, false, int(k)), octree.epsilon()) << "a list without that RBF breaks the per-RBF rule";
  EXPECT_GT(worst_ratio(octree, bound, {mu}, [&](const Eigen::Vector3d& x) { return octree.evaluate(x) + 0.1 * term(x); }), 1.0)
      << "a weight off by 10% must break the bound";
}

// The total rule: the RBFs left out of a leaf add up to less than ε there, so the octree's error is
// below ε everywhere. Negative controls: the per-RBF octree of the same dense model, held to the
// total rule, breaks it (several RBFs each just below ε add up beyond it); a weight off by 2ε
// breaks the bound.
TEST(RbfOctree, TotalBoundKeepsTheErrorBelowEpsilon) {
  // Dense Gaussians: several RBFs each just below ε at a point add up beyond it under the per-RBF rule.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> pos(0, 20), width(0.8, 1.5), weight(0.2, 1.0);
  Model model;
  for (int i = 0; i < 1500; ++i) model.add({pos(rng), pos(rng), pos(rng)}, width(rng), weight(rng));
  model.input.bounds = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(20)};
  model.input.range = {0, 1};
  OctreeSettings s;
  s.epsilon = 1e-3;
  s.max_rbfs_per_cell = 24;
  const Octree per_rbf(model, s);
  s.total_bound = true;
  const Octree total(model, s);
  const OctreeBound bound(total);
  EXPECT_LT(bound.largest_leaf_sum(), total.epsilon());
  EXPECT_GT(worst_leaf_rule(per_rbf, true), per_rbf.epsilon()) << "the per-RBF rule where the total one is required";
  double worst_per_rbf = 0, worst_total = 0, worst = 0;
  for (const Eigen::Vector3d& x : probe_points(total, 3, 2000)) {
    const double full = model.evaluate(x), error = std::abs(total.evaluate(x) - full);
    worst_total = std::max(worst_total, error);
    worst = std::max(worst, error / bound.at(x));
    worst_per_rbf = std::max(worst_per_rbf, std::abs(per_rbf.evaluate(x) - full));
  }
  EXPECT_LE(worst, 1.0);
  // Negative control: RBF 0's weight off by 2ε: at its centre the error exceeds ε, above the bound.
  auto term0 = [&](const Eigen::Vector3d& x) {
    return radial_basis(model.basis, (x - model.centers[0]).squaredNorm() / (model.widths[0] * model.widths[0])).value;
  };
  EXPECT_GT(worst_ratio(total, bound, {model.centers[0]},
                        [&](const Eigen::Vector3d& x) { return total.evaluate(x) + 2 * total.epsilon() * term0(x); }),
            1.0)
      << "a weight off by 2 epsilon must break the bound";
  EXPECT_LT(worst_total, total.epsilon());
  EXPECT_GT(worst_per_rbf, per_rbf.epsilon());  // the per-RBF rule's error exceeds ε, and it shows
  EXPECT_GE(total.rbfs().size(), per_rbf.rbfs().size());
  std::cout << "[ measured ] total rule: max |error| " << worst_total << " < epsilon " << total.epsilon()
            << "; per-RBF rule on the same model: " << worst_per_rbf << "\n";
}

TEST(RbfOctree, CornerErrorCorrectionReducesTruncationError) {
  const Model model = random_model(3);
  OctreeSettings s;
  s.epsilon = 1e-4;
  s.max_rbfs_per_cell = 60;
  s.most_significant = 12;
  s.corner_correction = false;
  const Octree plain(model, s);
  s.corner_correction = true;
  const Octree corrected(model, s);
  EXPECT_EQ(corrected.max_rbfs_per_cell(), 12u);
  double err_plain = 0, err_corrected = 0;
  for (const Eigen::Vector3d& x : probe_points(plain, 5, 2000)) {
    const double f = model.evaluate(x);
    err_plain += std::abs(plain.evaluate(x) - f);
    err_corrected += std::abs(corrected.evaluate(x) - f);
  }
  EXPECT_GT(err_plain, 0);
  EXPECT_LT(err_corrected, 0.7 * err_plain);
}

TEST(RbfOctree, PointOutsideEveryRadiusReturnsTheBias) {
  Model model;
  model.bias = 0.5;
  model.add({1, 1, 1}, 0.5, 1.0);
  model.add({2, 1, 1}, 0.5, -1.0);
  model.input.bounds = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(40)};
  model.input.range = {-1, 1};
  OctreeSettings s;
  s.max_rbfs_per_cell = 1;
  s.min_reduction = 0;
  s.max_depth = 3;
  const Octree octree(model, s);
  const Eigen::Vector3d far(35, 35, 35);
  EXPECT_EQ(octree.cells()[std::size_t(octree.leaf_of(far))].count, 0u);
  EXPECT_EQ(octree.evaluate(far), 0.5);
  EXPECT_EQ(octree.gradient(far), Eigen::Vector3d::Zero());
}

TEST(RbfOctree, ProgramsPadCellsAndSplitPasses) {
  const Model model = random_model(9);
  OctreeSettings s;
  s.max_rbfs_per_cell = 400;  // one cell: every RBF of the model
  s.epsilon = 1e-9;
  s.programs = {20, 40, 60, 80, 100};
  const Octree octree(model, s);
  ASSERT_EQ(octree.leaf_count(), 1);
  const OctreeCell& root = octree.cells()[0];
  EXPECT_EQ(root.count, 300u);
  EXPECT_EQ(root.passes, 3u);
  EXPECT_EQ(root.padded, 300u);
  EXPECT_EQ(octree.pass_size(), 100u);
}

TEST(RbfOctree, FrontToBackOrderPutsTheNearChildFirst) {
  Model model = random_model(1);
  OctreeSettings s;
  s.max_rbfs_per_cell = 8;
  const Octree octree(model, s);
  const Eigen::Vector3d view(-1, 0, 0);  // looking down −x: larger x is nearer
  const auto order = octree.leaves_front_to_back(view, nullptr);
  ASSERT_EQ(int(order.size()), octree.leaf_count());
  // Along any line parallel to the view, the cells come in order of decreasing x.
  for (double y : {3.0, 10.0, 17.0})
    for (double z : {2.0, 9.0, 15.0}) {
      int last_rank = -1;
      for (double x = 19.99; x > 0; x -= 0.05) {
        const int leaf = octree.leaf_of({x, y, z});
        const int r = int(std::find(order.begin(), order.end(), leaf) - order.begin());
        ASSERT_GE(r, last_rank);
        last_rank = r;
      }
    }
}

// The relative error float_bound.h's derivation assumes for 2^x (kExp2Rel).
TEST(RbfOctree, FloatExp2IsAccurate) {
  for (float x = -30.0f; x <= 0.0f; x += 0.01f)
    ASSERT_NEAR(exp2_nonpositive(x) / std::exp2(double(x)), 1.0, test::kExp2Rel) << x;
}

}  // namespace
}  // namespace fcv::rbf
