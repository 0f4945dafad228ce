// The octree of accelerated/rbf (seed paper §5) against the full sum of rbf_model.h.
#include "accelerated/rbf/octree.h"
#include "accelerated/rbf/gaussian_batch.h"
#include "tests/rbf/octree_probes.h"
#include "tests/rbf/synthetic.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace fcv::rbf {
namespace {

using test::probe_points;
using test::random_model;

TEST(RbfOctree, EqualsFullSumWithinEpsilonBound) {
  const Model model = random_model(7);
  OctreeSettings s;
  s.epsilon = 1e-3;
  s.max_rbfs_per_cell = 24;
  const Octree octree(model, s);
  EXPECT_GT(octree.leaf_count(), 8);
  EXPECT_LT(octree.max_rbfs_per_cell(), model.size());
  EXPECT_DOUBLE_EQ(octree.epsilon(), 4e-3);  // relative to the range [-2, 2]
  for (const Eigen::Vector3d& x : probe_points(octree, 11, 2000)) {
    const OctreeCell& leaf = octree.cells()[std::size_t(octree.leaf_of(x))];
    // Each RBF not in the cell's list contributes |w φ| ≤ ε there (its radius does not reach the cell).
    const double bound = double(model.size() - leaf.listed) * octree.epsilon();
    ASSERT_LE(std::abs(octree.evaluate(x) - model.evaluate(x)), bound + 1e-12) << x.transpose();
  }
}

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
  double worst_per_rbf = 0, worst_total = 0;
  for (const Eigen::Vector3d& x : probe_points(total, 3, 2000)) {
    worst_total = std::max(worst_total, std::abs(total.evaluate(x) - model.evaluate(x)));
    worst_per_rbf = std::max(worst_per_rbf, std::abs(per_rbf.evaluate(x) - model.evaluate(x)));
  }
  EXPECT_LT(worst_total, total.epsilon());
  EXPECT_GT(worst_per_rbf, per_rbf.epsilon());  // the per-RBF rule's bound is (RBFs left out) · ε, and it shows
  EXPECT_GE(total.rbfs().size(), per_rbf.rbfs().size());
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

TEST(RbfOctree, FloatExp2IsAccurate) {
  for (float x = -30.0f; x <= 0.0f; x += 0.01f)
    ASSERT_NEAR(exp2_nonpositive(x) / std::exp2(double(x)), 1.0, 3e-7) << x;
}

}  // namespace
}  // namespace fcv::rbf
