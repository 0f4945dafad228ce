// The reference layout solver (reference/processvis/layout.cpp; thesis §7.3.2, TECHNIQUES.md §6)
// against hand-computed answers: a lone box stays on its anchor, two overlapping boxes separate
// symmetrically to exactly min_gap apart, every force is below the tolerance at the end, zero
// overlap on fresh random feasible cases, infeasibility detected with the best overlap reported
// and the iteration cap respected, anchors on one point, a box larger than the screen, the
// oscillation without annealing (measured amplitude) and its absence with it, the overlap
// metric against hand-computed areas, the parameters' parsing errors, determinism 1 vs 2 threads.
#include "core/error.h"
#include "reference/processvis/layout.h"
#include "tests/processvis/layout_test_util.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fcv::test {
using namespace fcv::processvis;

TEST(ProcessvisLayout, LoneBoxStaysOnItsAnchor) {
  LayoutProblem p = make_problem(800, 600, {{"a", 300, 200, 80, 40}});
  const LayoutResult r = layout_reference(p);
  ASSERT_EQ(r.boxes.size(), 1u);
  EXPECT_EQ(r.boxes[0].id, "a");
  EXPECT_TRUE(r.converged);
  EXPECT_DOUBLE_EQ(r.boxes[0].x0, 260);
  EXPECT_DOUBLE_EQ(r.boxes[0].y1, 220);
  EXPECT_EQ(r.mean_displacement, 0);
}

TEST(ProcessvisLayout, BoxNearTheEdgeIsKeptOnTheScreen) {
  LayoutProblem p = make_problem(800, 600, {{"a", 10, 590, 80, 40}});
  const LayoutResult r = layout_reference(p);
  EXPECT_DOUBLE_EQ(r.boxes[0].x0, 0);
  EXPECT_DOUBLE_EQ(r.boxes[0].y1, 600);
  EXPECT_NEAR(r.max_displacement, std::hypot(30.0, 10.0), 1e-9);
}

TEST(ProcessvisLayout, TwoOverlappingBoxesSeparateSymmetricallyToTheGap) {
  // 100x100 boxes, anchors 40 apart on x: penetration 64 on x, 104 on y, so they separate along x
  // and must end min_gap apart, centred on the anchors' middle.
  LayoutProblem p = make_problem(1000, 600, {{"l", 480, 300, 100, 100}, {"r", 520, 300, 100, 100}});
  p.params.min_gap = 4;
  const LayoutResult r = layout_reference(p);
  ASSERT_TRUE(r.converged);
  EXPECT_LT(r.final_step, p.params.force_tolerance);
  const double gap = r.boxes[1].x0 - r.boxes[0].x1;
  // What remains of the penetration into the gap when the step falls below the tolerance
  // (layout.h): each box's step is then about ln 2 / half_life of its share of it.
  const double residual = 2 * p.params.force_tolerance * p.params.anneal_half_life / std::log(2.0);
  EXPECT_LE(gap, 4.0 + 1e-9);
  EXPECT_GE(gap, 4.0 - 1.05 * residual);
  EXPECT_NEAR(r.boxes[0].centre()[0] + r.boxes[1].centre()[0], 1000.0, 1e-9);  // symmetric about x = 500
  EXPECT_DOUBLE_EQ(r.boxes[0].centre()[1], 300);
  EXPECT_DOUBLE_EQ(r.boxes[1].centre()[1], 300);
  EXPECT_EQ(r.overlap_area, 0);
  EXPECT_NEAR(r.mean_displacement, 32.0 - 0.5 * residual, 0.05 * residual);  // each moved (104 - 40) / 2
}

TEST(ProcessvisLayout, ForcesBelowToleranceAtTheEnd) {
  LayoutProblem p = random_problem(7, 40, 1200, 800, 40, 90);
  const LayoutResult r = layout_reference(p);
  ASSERT_TRUE(r.converged);
  EXPECT_LT(r.final_step, p.params.force_tolerance);
  // One more step from the result, computed here: the annealing still shifts the equilibrium by
  // about ln 2 / anneal_half_life of the remaining penetration per step, so the next step is
  // within a small factor of the last one.
  EXPECT_LT(max_step_from(p, r.boxes, r.iterations), 1.5 * p.params.force_tolerance);
}

TEST(ProcessvisLayout, ZeroOverlapOnRandomFeasibleCases) {
  for (unsigned seed : {11u, 12u, 13u}) {
    LayoutProblem p = random_problem(seed, 50, 1920, 1080, 30, 110);
    ASSERT_TRUE(layout_feasible(p));
    const LayoutResult r = layout_reference(p);
    EXPECT_TRUE(r.converged) << seed;
    EXPECT_EQ(r.overlap_area, 0) << seed;
    EXPECT_GT(r.mean_displacement, 0) << seed;  // the random anchors did collide
  }
}

TEST(ProcessvisLayout, OverlapAreaAgainstHandComputed) {
  std::vector<Box> boxes = {{"a", 0, 0, 10, 10}, {"b", 5, 5, 15, 15}, {"c", 8, -2, 9, 1}, {"d", 20, 0, 30, 10}};
  // a∩b = 5x5, a∩c = 1x1, b∩c: y 5..1 none; d touches nothing.
  EXPECT_DOUBLE_EQ(total_overlap_area(boxes), 26.0);
  boxes.push_back({"e", 10, 0, 20, 10});  // shares edges with a and d: no area; overlaps b by 5x5
  EXPECT_DOUBLE_EQ(total_overlap_area(boxes), 51.0);
}

TEST(ProcessvisLayout, InfeasibleIsDetectedAndReportsItsBestOverlap) {
  // 30 boxes of 100x100 on 400x400: 9x the screen.
  std::vector<ItemSpec> items;
  for (int i = 0; i < 30; ++i) items.push_back({"i" + std::to_string(i), 200.0 + i, 200.0 - i, 100, 100});
  LayoutProblem p = make_problem(400, 400, items);
  p.params.max_iterations = 300;
  const LayoutResult r = layout_reference(p);
  EXPECT_FALSE(r.feasible);
  EXPECT_LE(r.iterations, 300);
  EXPECT_GT(r.overlap_area, 0);
  EXPECT_EQ(r.boxes.size(), 30u);
  // The best state is no worse than the anchors' pile-up.
  LayoutProblem start = p;
  start.params.max_iterations = 1;
  EXPECT_LE(r.overlap_area, total_overlap_area(anchor_boxes(p)));
}

TEST(ProcessvisLayout, AnchorsAllOnOnePoint) {
  std::vector<ItemSpec> items;
  for (int i = 0; i < 12; ++i) items.push_back({"i" + std::to_string(i), 600, 400, 60, 40});
  LayoutProblem p = make_problem(1200, 800, items);
  const LayoutResult r = layout_reference(p);
  EXPECT_TRUE(r.feasible);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.overlap_area, 0);
  for (const Box& b : r.boxes) {
    EXPECT_TRUE(std::isfinite(b.x0) && std::isfinite(b.y0));
    EXPECT_GE(b.x0, 0);
    EXPECT_LE(b.x1, 1200);
  }
}

TEST(ProcessvisLayout, BoxLargerThanTheScreenIsCentredAndInfeasible) {
  LayoutProblem p = make_problem(400, 300, {{"big", 100, 100, 500, 400}, {"small", 50, 50, 20, 20}});
  p.params.max_iterations = 500;
  const LayoutResult r = layout_reference(p);
  EXPECT_FALSE(r.feasible);
  EXPECT_LE(r.iterations, 500);
  EXPECT_DOUBLE_EQ(r.boxes[0].centre()[0], 200);
  EXPECT_DOUBLE_EQ(r.boxes[0].centre()[1], 150);
  EXPECT_GT(r.overlap_area, 0);  // the small box cannot leave the big one
}

TEST(ProcessvisLayout, OscillationWithoutAnnealingGoneWithIt) {
  // Two boxes on one anchor with spring = repulsion = 1 (100x50: they separate along y): without
  // annealing each step maps the half-distance y to L/2 - y (L = height + gap), so they jump
  // between "collapsed" and "separated" for ever with amplitude L/2.
  LayoutProblem p = make_problem(1000, 600, {{"a", 500, 300, 100, 50}, {"b", 500, 300, 100, 50}});
  p.params.anneal = false;
  p.params.max_iterations = 1000;
  const LayoutResult still = layout_reference(p);
  EXPECT_FALSE(still.converged);
  EXPECT_EQ(still.iterations, 1000);
  EXPECT_NEAR(still.final_step, 27.0, 1e-9);  // (50 + 4) / 2
  p.params.anneal = true;
  p.params.max_iterations = 20000;
  const LayoutResult settled = layout_reference(p);
  EXPECT_TRUE(settled.converged);
  EXPECT_LT(settled.final_step, p.params.force_tolerance);
  EXPECT_EQ(settled.overlap_area, 0);
}

TEST(ProcessvisLayout, DeterministicForOneAndTwoThreads) {
  LayoutProblem p = random_problem(21, 60, 1600, 900, 30, 100);
  const LayoutResult one = layout_reference(p, nullptr, 1);
  const LayoutResult two = layout_reference(p, nullptr, 2);
  ASSERT_EQ(one.boxes.size(), two.boxes.size());
  EXPECT_EQ(one.iterations, two.iterations);
  for (std::size_t i = 0; i < one.boxes.size(); ++i) {
    EXPECT_EQ(one.boxes[i].x0, two.boxes[i].x0);
    EXPECT_EQ(one.boxes[i].y0, two.boxes[i].y0);
  }
}

TEST(ProcessvisLayout, WarmStartFromTheSolutionConvergesAtOnce) {
  LayoutProblem p = random_problem(5, 30, 1200, 800, 40, 90);
  const LayoutResult cold = layout_reference(p);
  p.params.anneal = true;
  p.params.spring = 1e-6;  // a warm start with (nearly) no pull: the solution is already an equilibrium
  const LayoutResult warm = layout_reference(p, &cold.boxes);
  EXPECT_LT(warm.iterations, 20);  // only the last fraction of a pixel of gap penetration to resolve
  EXPECT_EQ(warm.overlap_area, 0);
  for (std::size_t i = 0; i < cold.boxes.size(); ++i) {
    EXPECT_NEAR(warm.boxes[i].x0, cold.boxes[i].x0, 0.5);
    EXPECT_NEAR(warm.boxes[i].y0, cold.boxes[i].y0, 0.5);
  }
}

TEST(ProcessvisLayout, ParamsParsingNamesFileAndField) {
  const nlohmann::json ok = {{"min_gap", 6}, {"anneal", false}, {"max_iterations", 50}};
  const LayoutParams p = parse_layout_params(JsonFields(ok, "s.json", "layout"));
  EXPECT_EQ(p.min_gap, 6);
  EXPECT_FALSE(p.anneal);
  EXPECT_EQ(p.max_iterations, 50);
  const nlohmann::json bad = {{"spring", 1.5}};
  try {
    parse_layout_params(JsonFields(bad, "s.json", "layout"));
    FAIL() << "spring > 1 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s.json"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("layout.spring"), std::string::npos);
  }
  EXPECT_THROW(parse_layout_params(JsonFields(nlohmann::json{{"max_iterations", 0}}, "s.json", "layout")), InputError);
  EXPECT_THROW(parse_layout_params(JsonFields(nlohmann::json{{"force_tolerance", -1}}, "s.json", "layout")), InputError);
}

}  // namespace fcv::test
