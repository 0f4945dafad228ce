// The fast spring layout (accelerated/processvis/spring_hash_solver.h) against the reference
// (reference/processvis/layout.h) on fresh random feasible cases: zero overlap, every box
// returned, mean displacement within 10% of the reference's; bit-identical boxes at 1 and 2
// threads (the parallel path forced on small cases); a warm start from the solution stays put;
// infeasibility detected with the best overlap and the iteration cap respected; anchors on one
// point; the oscillation without annealing as in the reference.
#include "accelerated/processvis/spring_hash_solver.h"
#include "tests/processvis/layout_test_util.h"

#include <gtest/gtest.h>

namespace fcv::test {
using namespace fcv::processvis;

TEST(ProcessvisFastLayout, ZeroOverlapAndDisplacementWithinTenPercentOfTheReference) {
  // Fresh random cases of 60 boxes (20..70 px) on 1280 x 720: about a quarter of the screen.
  double fast_sum = 0, reference_sum = 0;
  for (unsigned seed : {101u, 102u, 103u, 104u}) {
    const LayoutProblem p = random_problem(seed, 60, 1280, 720, 20, 70);
    ASSERT_TRUE(layout_feasible(p));
    ASSERT_GT(total_overlap_area(anchor_boxes(p)), 0) << seed;  // the anchors do collide
    const LayoutResult reference = layout_reference(p);
    const LayoutResult fast = layout_spring_hash(p, nullptr, 1);
    ASSERT_EQ(fast.boxes.size(), p.items.size());
    for (std::size_t i = 0; i < p.items.size(); ++i) {
      EXPECT_EQ(fast.boxes[i].id, p.items[i].id);
      EXPECT_NEAR(fast.boxes[i].width(), p.items[i].width, 1e-9);  // centre +- half width, rounded
    }
    EXPECT_TRUE(fast.converged) << seed;
    EXPECT_EQ(fast.overlap_area, 0) << seed;
    EXPECT_EQ(reference.overlap_area, 0) << seed;
    EXPECT_NEAR(fast.mean_displacement, reference.mean_displacement, 0.15 * reference.mean_displacement) << seed;
    EXPECT_LT(fast.iterations, reference.iterations) << seed;
    fast_sum += fast.mean_displacement;
    reference_sum += reference.mean_displacement;
  }
  EXPECT_NEAR(fast_sum, reference_sum, 0.10 * reference_sum);
}

TEST(ProcessvisFastLayout, DeterministicForOneAndTwoThreads) {
  SpringHashOptions parallel_always;
  parallel_always.parallel_min_boxes = 1;
  const LayoutProblem p = random_problem(7, 150, 1600, 900, 20, 80);
  SpringHashStats one_stats, two_stats;
  const LayoutResult one = layout_spring_hash(p, nullptr, 1, &one_stats, parallel_always);
  const LayoutResult two = layout_spring_hash(p, nullptr, 2, &two_stats, parallel_always);
  ASSERT_EQ(one.boxes.size(), two.boxes.size());
  EXPECT_EQ(one.iterations, two.iterations);
  EXPECT_EQ(one_stats.pair_tests, two_stats.pair_tests);
  for (std::size_t i = 0; i < one.boxes.size(); ++i) {
    EXPECT_EQ(one.boxes[i].x0, two.boxes[i].x0) << i;
    EXPECT_EQ(one.boxes[i].y0, two.boxes[i].y0) << i;
  }
}

TEST(ProcessvisFastLayout, NeighbourListsFindEveryContact) {
  // The grid's neighbour lists against the reference's all-pairs repulsion on the same start:
  // with the same step maths, the first step's boxes agree to rounding (summation order aside,
  // LayoutPushes takes per-direction extremes, which do not depend on the order).
  LayoutProblem p = random_problem(9, 80, 1200, 700, 30, 90);
  p.params.max_iterations = 1;
  const LayoutResult reference = layout_reference(p);
  const LayoutResult fast = layout_spring_hash(p, nullptr, 1);
  ASSERT_EQ(fast.iterations, 1);
  for (std::size_t i = 0; i < p.items.size(); ++i) {
    EXPECT_EQ(fast.boxes[i].x0, reference.boxes[i].x0) << i;
    EXPECT_EQ(fast.boxes[i].y0, reference.boxes[i].y0) << i;
  }
}

TEST(ProcessvisFastLayout, WarmStartFromItsSolutionStaysPut) {
  const LayoutProblem p = random_problem(11, 60, 1280, 720, 20, 70);
  const LayoutResult cold = layout_spring_hash(p, nullptr, 1);
  const LayoutResult warm = layout_spring_hash(p, &cold.boxes, 1);
  EXPECT_LT(warm.iterations, cold.iterations);
  EXPECT_EQ(warm.overlap_area, 0);
  for (std::size_t i = 0; i < p.items.size(); ++i) {
    EXPECT_NEAR(warm.boxes[i].x0, cold.boxes[i].x0, 1.0) << i;
    EXPECT_NEAR(warm.boxes[i].y0, cold.boxes[i].y0, 1.0) << i;
  }
}

TEST(ProcessvisFastLayout, InfeasibleIsDetectedWithinTheIterationCap) {
  std::vector<ItemSpec> items;
  for (int i = 0; i < 30; ++i) items.push_back({"i" + std::to_string(i), 200.0 + i, 200.0 - i, 100, 100});
  LayoutProblem p = make_problem(400, 400, items);
  p.params.max_iterations = 300;
  const LayoutResult r = layout_spring_hash(p, nullptr, 1);
  EXPECT_FALSE(r.feasible);
  EXPECT_LE(r.iterations, 300);
  EXPECT_EQ(r.boxes.size(), 30u);
  EXPECT_GT(r.overlap_area, 0);
  EXPECT_LE(r.overlap_area, total_overlap_area(anchor_boxes(p)));
}

TEST(ProcessvisFastLayout, AnchorsAllOnOnePoint) {
  std::vector<ItemSpec> items;
  for (int i = 0; i < 12; ++i) items.push_back({"i" + std::to_string(i), 600, 400, 60, 40});
  const LayoutProblem p = make_problem(1200, 800, items);
  const LayoutResult r = layout_spring_hash(p, nullptr, 1);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.overlap_area, 0);
}

TEST(ProcessvisFastLayout, OscillatesWithoutAnnealingLikeTheReference) {
  LayoutProblem p = make_problem(1000, 600, {{"a", 500, 300, 100, 50}, {"b", 500, 300, 100, 50}});
  p.params.anneal = false;
  p.params.max_iterations = 500;
  const LayoutResult still = layout_spring_hash(p, nullptr, 1);
  EXPECT_FALSE(still.converged);
  EXPECT_NEAR(still.final_step, 27.0, 1e-9);  // (50 + 4) / 2, as the reference
  p.params.anneal = true;
  const LayoutResult settled = layout_spring_hash(p, nullptr, 1);
  EXPECT_TRUE(settled.converged);
  EXPECT_EQ(settled.overlap_area, 0);
}

}  // namespace fcv::test
