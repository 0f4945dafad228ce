// The Graphviz peers' overlap removal (accelerated/processvis/graphviz_layout.h: neato -n with
// overlap=prism / vpsc, in-process): on small feasible cases every box comes back (ids in item
// order, sizes unchanged) with zero overlap and at least min_gap between boxes; boxes that do not
// overlap are left where they are; a negative control: the anchors themselves overlap.
#include "accelerated/processvis/graphviz_layout.h"
#include "tests/processvis/layout_test_util.h"

#include <gtest/gtest.h>

namespace fcv::test {
using namespace fcv::processvis;

namespace {
// The smallest distance between two boxes' edges over all pairs (negative: they overlap).
double smallest_clearance(const std::vector<Box>& boxes) {
  double smallest = 1e300;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    for (std::size_t j = i + 1; j < boxes.size(); ++j) {
      const double gx = std::max(boxes[j].x0 - boxes[i].x1, boxes[i].x0 - boxes[j].x1);
      const double gy = std::max(boxes[j].y0 - boxes[i].y1, boxes[i].y0 - boxes[j].y1);
      smallest = std::min(smallest, std::max(gx, gy));
    }
  }
  return smallest;
}
}  // namespace

class GraphvizPeerTest : public ::testing::TestWithParam<const char*> {};

TEST_P(GraphvizPeerTest, RemovesOverlapAndReturnsEveryBox) {
  LayoutProblem p = random_problem(3, 20, 1200, 800, 40, 90);
  ASSERT_GT(total_overlap_area(anchor_boxes(p)), 0);  // negative control: the anchors collide
  GraphvizOverlapRemoval removal(GetParam());
  const LayoutResult r = removal.layout(p);
  ASSERT_EQ(r.boxes.size(), p.items.size());
  for (std::size_t i = 0; i < r.boxes.size(); ++i) {
    EXPECT_EQ(r.boxes[i].id, p.items[i].id);
    EXPECT_NEAR(r.boxes[i].width(), p.items[i].width, 1e-9);
    EXPECT_NEAR(r.boxes[i].height(), p.items[i].height, 1e-9);
  }
  EXPECT_EQ(r.overlap_area, 0);
  EXPECT_GT(smallest_clearance(r.boxes), 0.5 * p.params.min_gap);  // sep = +min_gap/2 on every side
  EXPECT_GT(r.mean_displacement, 0);
}

TEST_P(GraphvizPeerTest, LeavesSeparateBoxesAlmostAlone) {
  // A 4 x 3 grid of 50 x 40 boxes 150 px apart: nothing overlaps, so nothing may move (up to
  // Graphviz's single-precision coordinates; prism would shrink the grid to min_gap spacing
  // without overlap_shrink=false).
  std::vector<ItemSpec> items;
  for (int i = 0; i < 12; ++i) items.push_back({"g" + std::to_string(i), 100.0 + 150 * (i % 4), 100.0 + 150 * (i / 4), 50, 40});
  LayoutProblem p = make_problem(1000, 600, items);
  GraphvizOverlapRemoval removal(GetParam());
  const LayoutResult r = removal.layout(p);
  ASSERT_EQ(r.boxes.size(), items.size());
  EXPECT_EQ(r.overlap_area, 0);
  EXPECT_LT(r.max_displacement, 1e-3);
}

TEST_P(GraphvizPeerTest, RepeatedCallsGiveTheSameBoxes) {
  LayoutProblem p = random_problem(4, 12, 800, 600, 40, 90);
  GraphvizOverlapRemoval removal(GetParam());
  const LayoutResult a = removal.layout(p), b = removal.layout(p);
  ASSERT_EQ(a.boxes.size(), b.boxes.size());
  for (std::size_t i = 0; i < a.boxes.size(); ++i) {
    EXPECT_EQ(a.boxes[i].x0, b.boxes[i].x0);
    EXPECT_EQ(a.boxes[i].y0, b.boxes[i].y0);
  }
}

INSTANTIATE_TEST_SUITE_P(Overlap, GraphvizPeerTest, ::testing::Values("prism", "vpsc"));

}  // namespace fcv::test
