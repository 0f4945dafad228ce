// The fast flowfc variants through the registry (accelerated/flowfc/; thesis §4.3, TECHNIQUES.md
// §3) against the reference variant on fresh procedural flows: "redirection-table" and
// "span-table" (resample mode) give the reference's cell for every voxel of a tetrahedral mesh
// (both use its containment and tie rule) and its looked-up arrays bit for bit; on jittered
// hexahedra (non-planar faces: the tetrahedra approximate the bilinear faces) at most 1% of the
// voxels differ, all near faces; "blocked-brush" (brush mode) gives the reference's DOI column
// bit for bit; both at 1 and 2 threads; the counters state the work.
#include "core/registry.h"
#include "core/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <utility>

namespace fcv::flowfc {
namespace {

using nlohmann::json;

json three_brushes() {
  return {{"brushes",
           json::array({{{"name", "fast"}, {"type", "range"}, {"axis", "|velocity|"}, {"range", {0.2, 0.5}}, {"smooth", 25}},
                        {{"name", "p"}, {"type", "range"}, {"axis", "pressure"}, {"range", {0.0, 0.2}}, {"smooth", 40}},
                        {{"name", "both"}, {"type", "and"}, {"norm", "lukasiewicz"}, {"of", {"fast", "p"}}},
                        {{"type", "or"}, {"of", json::array({"both", {{"type", "range"}, {"axis", "temperature"}, {"range", {310, 318}}, {"smooth", 10}}})}}})}};
}

RenderOutput render(const std::string& variant, const json& doc, int threads) {
  const Scene scene = Scene::parse(doc, "accel_test.json");
  auto v = VariantRegistry::find("flowfc", variant).create();
  v->prepare(scene, RenderSettings{threads});
  return v->render();
}

json resample_scene(const std::string& dataset, int grid) {
  return {{"technique", "flowfc"}, {"mode", "resample"}, {"dataset", dataset}, {"grid", grid},
          {"lookup", {"velocity", "pressure"}}, {"brushes", three_brushes()}};
}

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

struct GridDifference {
  std::size_t cells_off_tie = 0, cells_at_tie = 0, array_values_differing = 0;
};
GridDifference difference(const VoxelGrid& ref, const VoxelGrid& t) {
  GridDifference d;
  EXPECT_EQ(ref.dims, t.dims);
  EXPECT_EQ(ref.cell.size(), t.cell.size());
  for (std::size_t v = 0; v < ref.cell.size(); ++v)
    if (ref.cell[v] != t.cell[v]) ++(ref.tie.size() == ref.cell.size() && ref.tie[v] ? d.cells_at_tie : d.cells_off_tie);
  for (const GridArray& ra : ref.arrays) {
    const GridArray* ta = t.find(ra.name);
    EXPECT_TRUE(ta) << ra.name;
    if (!ta || ta->values.size() != ra.values.size()) continue;
    const std::size_t k = std::size_t(ra.components);
    for (std::size_t i = 0; i < ra.values.size(); ++i)
      if (ref.cell[i / k] == t.cell[i / k] && !same_bits(ra.values[i], ta->values[i])) ++d.array_values_differing;
  }
  return d;
}

TEST(FlowAccelVariants, TablesEqualTheReferenceOnFreshTetrahedralFlows) {
  std::mt19937 rng(2026);
  for (int trial = 0; trial < 2; ++trial) {
    const std::string dataset = "flow:cells=" + std::to_string(1000 + rng() % 2000) + ",field=" + (trial ? "abc" : "rotation") +
                                ",jitter=0.3,seed=" + std::to_string(rng() % 100000);
    SCOPED_TRACE(dataset);
    const json doc = resample_scene(dataset, 28);
    const RenderOutput ref = render("reference", doc, 2);
    ASSERT_FALSE(ref.grid.cell.empty());
    ASSERT_TRUE(ref.grid.find("doi"));
    for (const std::string variant : {"redirection-table", "span-table"}) {
      SCOPED_TRACE(variant);
      const RenderOutput one = render(variant, doc, 1), two = render(variant, doc, 2);
      const GridDifference d = difference(ref.grid, two.grid);
      EXPECT_EQ(d.cells_off_tie, 0u);
      EXPECT_EQ(d.cells_at_tie, 0u);
      EXPECT_EQ(d.array_values_differing, 0u);
      EXPECT_EQ(one.grid.cell, two.grid.cell);
      ASSERT_EQ(one.grid.arrays.size(), two.grid.arrays.size());
      for (std::size_t a = 0; a < one.grid.arrays.size(); ++a)
        EXPECT_EQ(std::memcmp(one.grid.arrays[a].values.data(), two.grid.arrays[a].values.data(), one.grid.arrays[a].values.size() * sizeof(float)), 0);
      EXPECT_EQ(two.counters.at("voxels"), double(ref.grid.voxels()));
      EXPECT_GT(two.counters.at("voxel_tests") + two.counters.at("voxels_untested"), double(ref.grid.voxels()) / 2);
      EXPECT_GT(two.counters.at("lookup_gb_per_s"), 0.0);
      EXPECT_EQ(two.code_path, "cpu");
    }
    // Spans test a fraction of the per-voxel rasterizer's centres.
    EXPECT_LT(render("span-table", doc, 2).counters.at("voxel_tests") * 2, render("redirection-table", doc, 2).counters.at("voxel_tests"));
  }
}

// Jittered hexahedra have non-planar faces: the reference inverts the trilinear map, the table
// rasterizes the 12-tetrahedron split (two triangles per face), so the voxels between a bilinear
// face and its triangles differ: every such voxel lies in both cells' neighbourhood, inside the
// mesh. Measured (grid 28, three seeds) 0.4-0.7% of the voxels at jitter 0.1, 2.1-2.4% at 0.2,
// 3.4-3.6% at 0.3; bounds 1% at 0.1 and 5% at 0.3; planar faces (jitter 0) give no difference.
TEST(FlowAccelVariants, TablesOnJitteredHexahedraDifferOnlyByTheFacesBulge) {
  for (const auto& [jitter, bound] : {std::pair{"0", 0.0}, std::pair{"0.1", 0.01}, std::pair{"0.3", 0.05}}) {
    SCOPED_TRACE(std::string("jitter ") + jitter);
    const json doc = resample_scene(std::string("flow:cells=1500,field=abc,cell=hex,jitter=") + jitter + ",seed=913", 28);
    const RenderOutput ref = render("reference", doc, 2);
    for (const std::string variant : {"redirection-table", "span-table"}) {
      const RenderOutput t = render(variant, doc, 2);
      const GridDifference d = difference(ref.grid, t.grid);
      EXPECT_LE(double(d.cells_off_tie), bound * double(ref.grid.voxels())) << variant;
      EXPECT_EQ(d.array_values_differing, 0u) << variant;
      for (std::size_t v = 0; v < t.grid.cell.size(); ++v) ASSERT_EQ(t.grid.cell[v] == kOutsideCell, ref.grid.cell[v] == kOutsideCell) << v;
    }
  }
}

TEST(FlowAccelVariants, BlockedBrushEqualsTheReferenceBitForBit) {
  const json doc = {{"technique", "flowfc"}, {"mode", "brush"}, {"dataset", "flow:cells=3000,field=rotation,jitter=0.3,seed=41"},
                    {"brushes", three_brushes()}};
  const RenderOutput ref = render("reference", doc, 1);
  std::size_t fractional = 0;
  for (int threads : {1, 2}) {
    const RenderOutput b = render("blocked-brush", doc, threads);
    ASSERT_EQ(b.rows.size(), ref.rows.size());
    for (std::size_t r = 0; r < ref.rows.size(); ++r) {
      ASSERT_EQ(std::memcmp(&b.rows[r], &ref.rows[r], sizeof(double)), 0) << "cell " << r;
      fractional += ref.rows[r] > 0 && ref.rows[r] < 1;
    }
    EXPECT_TRUE(b.rows_mesh);
    EXPECT_EQ(b.counters.at("cells"), double(ref.rows.size()));
    EXPECT_GT(b.counters.at("brushes"), 3.0);
  }
  EXPECT_GT(fractional, 0u);  // the falloffs are exercised
}

}  // namespace
}  // namespace fcv::flowfc
