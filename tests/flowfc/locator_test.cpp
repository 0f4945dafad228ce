// The reference resampling of flowfc (reference/flowfc/resample.h): the grid's geometry and its
// bad sizes, the binned locator against brute force over every cell on random points, the tie
// rule on shared faces and vertices, the lookup of attributes and DOI, and the same grid at 1 and
// 2 threads.
#include "core/error.h"
#include "datasets/procedural.h"
#include "datasets/procedural_meshes.h"
#include "reference/flowfc/flow_cells.h"
#include "reference/flowfc/resample.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace fcv::test::locator_test {

using V = Eigen::Vector3d;

Mesh flow_mesh(const std::string& params) {
  ProceduralParams p;
  std::size_t pos = 0;
  while (pos < params.size()) {
    const std::size_t comma = std::min(params.find(',', pos), params.size());
    const std::string item = params.substr(pos, comma - pos);
    p[item.substr(0, item.find('='))] = item.substr(item.find('=') + 1);
    pos = comma + 1;
  }
  return make_procedural_flow(p, "test", nullptr);
}

std::int32_t brute_force(const Mesh& m, const V& p, int* containing) {
  std::int32_t found = kOutsideCell;
  *containing = 0;
  for (std::size_t c = 0; c < m.cell_count(); ++c)
    if (flowfc::cell_contains(m, c, p).inside) {
      if (found == kOutsideCell) found = std::int32_t(c);
      ++*containing;
    }
  return found;
}

TEST(FlowLocator, GridOverTheMeshBounds) {
  const Mesh m = flow_mesh("cells=100,jitter=0");  // the box [0, 2] x [0, 1] x [0, 1]
  const VoxelGrid g = flowfc::grid_over(m, 4, "s.json");
  EXPECT_EQ(g.dims, (std::array<int, 3>{4, 2, 2}));
  EXPECT_DOUBLE_EQ(g.spacing[0], 0.5);
  EXPECT_DOUBLE_EQ(g.origin[0], 0.25);
  EXPECT_DOUBLE_EQ(g.origin[2], 0.25);
  const VoxelGrid fine = flowfc::grid_over(m, 10, "s.json");
  EXPECT_EQ(fine.dims, (std::array<int, 3>{10, 5, 5}));
  EXPECT_NEAR(fine.origin[1], 0.1, 1e-15);
}

TEST(FlowLocator, BadGridSizesNameTheFieldAndTheMemory) {
  const Mesh m = flow_mesh("cells=100");
  for (int side : {0, -3}) {
    try {
      flowfc::grid_over(m, side, "s.json");
      FAIL() << side;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("s.json: grid"), std::string::npos) << e.what();
    }
  }
  try {
    flowfc::grid_over(m, 60000, "s.json");  // 60000 x 30000 x 30000 voxels
    FAIL() << "a grid beyond memory passed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("GiB"), std::string::npos) << e.what();
  }
}

TEST(FlowLocator, MatchesBruteForceOnRandomPoints) {
  for (const std::string params : {"cells=400,jitter=0.45,seed=2", "cells=60,cell=hex,jitter=0.4,seed=4,field=abc"}) {
    const Mesh m = flow_mesh(params);
    const flowfc::ReferenceLocator loc(m, "test");
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-0.1, 1.1);
    int inside = 0;
    for (int i = 0; i < 400; ++i) {
      const V p(2 * u(rng), u(rng), u(rng));
      int containing = 0;
      const std::int32_t expected = brute_force(m, p, &containing);
      bool tie = false;
      EXPECT_EQ(loc.locate(p, &tie), expected) << params << ": " << p.transpose();
      if (containing >= 2) {
        EXPECT_TRUE(tie);
      }
      inside += expected != kOutsideCell;
    }
    EXPECT_GT(inside, 200) << params;  // most random points are inside: the test tests something
  }
}

TEST(FlowLocator, TiesOnSharedFacesAndVerticesTakeTheSmallestCell) {
  const Mesh m = flow_mesh("cells=96,jitter=0");  // cubes of side 1/2, six tetrahedra each
  const flowfc::ReferenceLocator loc(m, "test");
  // The first cube's main diagonal is shared by its six tetrahedra: cell 0 wins, a tie.
  bool tie = false;
  EXPECT_EQ(loc.locate(V(0.25, 0.25, 0.25), &tie), 0);
  EXPECT_TRUE(tie);
  // A grid vertex inside the box is shared by the tetrahedra of eight cubes.
  int containing = 0;
  const std::int32_t expected = brute_force(m, V(0.5, 0.5, 0.5), &containing);
  EXPECT_GE(containing, 8);
  EXPECT_EQ(loc.locate(V(0.5, 0.5, 0.5), &tie), expected);
  EXPECT_TRUE(tie);
  // Inside one tetrahedron, off every face: no tie. Outside the box: -1.
  EXPECT_NE(loc.locate(V(0.3, 0.2, 0.1), &tie), kOutsideCell);
  EXPECT_FALSE(tie);
  EXPECT_EQ(loc.locate(V(2.5, 0.5, 0.5), &tie), kOutsideCell);
  EXPECT_EQ(loc.locate(V(1.0, 0.5, -1e-3), &tie), kOutsideCell);
}

TEST(FlowLocator, AHoleIsOutside) {
  const Mesh m = flow_mesh("cells=3000,hole=0.3");
  const flowfc::ReferenceLocator loc(m, "test");
  EXPECT_EQ(loc.locate(V(1, 0.5, 0.5)), kOutsideCell);
  EXPECT_NE(loc.locate(V(1, 0.5, 0.05)), kOutsideCell);
}

TEST(FlowLocator, SameGridAtOneAndTwoThreads) {
  const Mesh m = flow_mesh("cells=3000,jitter=0.3,seed=9");
  VoxelGrid a = flowfc::grid_over(m, 20, "test"), b = a;
  const auto sa = flowfc::locate_voxels_reference(m, a, 1, "test");
  const auto sb = flowfc::locate_voxels_reference(m, b, 2, "test");
  EXPECT_EQ(a.cell, b.cell);
  EXPECT_EQ(a.tie, b.tie);
  EXPECT_EQ(sa.candidate_tests, sb.candidate_tests);
  EXPECT_EQ(sa.voxels_inside, a.voxels());  // the grid lies inside the box
  const std::vector<double> doi(m.cell_count(), 0.25);
  flowfc::lookup_arrays(m, {"velocity", "pressure"}, doi, a, 1, "test");
  flowfc::lookup_arrays(m, {"velocity", "pressure"}, doi, b, 2, "test");
  ASSERT_EQ(a.arrays.size(), 3u);
  for (std::size_t i = 0; i < a.arrays.size(); ++i) EXPECT_EQ(a.arrays[i].values, b.arrays[i].values);
}

TEST(FlowLocator, LookupTakesTheCellsValueAndNanOutside) {
  const Mesh m = flow_mesh("cells=100,jitter=0.2");
  VoxelGrid g = flowfc::grid_over(m, 8, "test");
  flowfc::locate_voxels_reference(m, g, 1, "test");
  g.cell[3] = kOutsideCell;  // as if outside
  std::vector<double> doi(m.cell_count());
  for (std::size_t c = 0; c < doi.size(); ++c) doi[c] = double(c) / double(doi.size());
  flowfc::lookup_arrays(m, {"temperature", "velocity"}, doi, g, 1, "test");
  const auto per_cell = flowfc::attribute_per_cell(m, *m.find_point_attribute("temperature"), true);
  // A cell's value is the mean of its points'.
  const auto ids = flowfc::cell_point_ids(m, 5);
  double mean = 0;
  for (auto id : ids) mean += m.find_point_attribute("temperature")->values[std::size_t(id)] / double(ids.size());
  EXPECT_NEAR(per_cell[5], mean, 1e-12);
  const GridArray* t = g.find("temperature");
  const GridArray* v = g.find("velocity");
  const GridArray* d = g.find("doi");
  ASSERT_TRUE(t && v && d);
  EXPECT_EQ(v->components, 3);
  EXPECT_TRUE(std::isnan(t->values[3]) && std::isnan(v->values[9]) && std::isnan(d->values[3]));
  EXPECT_EQ(t->values[0], float(per_cell[std::size_t(g.cell[0])]));
  EXPECT_EQ(d->values[0], float(doi[std::size_t(g.cell[0])]));
  EXPECT_THROW(flowfc::lookup_arrays(m, {"nope"}, {}, g, 1, "test"), InputError);
}

}  // namespace fcv::test::locator_test
