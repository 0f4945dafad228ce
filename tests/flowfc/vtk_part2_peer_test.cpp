// The VTK peers of flowfc's part-2 modes (accelerated/flowfc/vtk_stream_peer.cpp, vtk_contour_peer.cpp)
// on small procedural flows with analytic answers (datasets/flow_fields.h):
//   vtk-stream-tracer-rk4 / -rk45 (mode trace): on the rigid rotation every line lies on the
//     circle through its seed (within kCircleBound), from the same seeds as fcv's reference, one
//     line per seed, the same at 1 and 2 threads (VTK 9.1's tracer is serial: bit-identical).
//   vtk-flying-edges (mode isosurface): on the linear temperature (looked up per cell) its iso
//     voxels, opacities included, are the reference's voxel for voxel (each VTK vertex's edge
//     gives the high-side voxel: mappings.h's rule), also around a hole in the mesh (VTK's
//     surface along the hole's wall left out), every fcv iso voxel within one spacing of VTK's
//     surface, the same at 1 and 2 threads.
#include "core/registry.h"
#include "core/scene.h"
#include "datasets/flow_fields.h"
#include "reference/flowfc/flowfc_scene.h"
#include "reference/flowfc/streamlines.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace fcv::test::flowfc_vtk_part2_peer_test {
namespace {

using nlohmann::json;

const std::string kRotation = "flow:cells=3000,field=rotation,jitter=0.3,seed=3";
const std::vector<std::string> kTracers = {"vtk-stream-tracer-rk4", "vtk-stream-tracer-rk45"};
// The largest distance of a VTK line point to the analytic circle through its seed, on the
// rotation (a linear field, interpolated exactly by the tetrahedra) at grid 24, max_length 4:
// measured 5.9e-7 (RK4, step half a voxel) and 1.0e-7 (RK45 at 1e-5 x the diagonal per step),
// VTK's single-precision points alone ~6e-8.
constexpr double kCircleBound = 2e-6;

Scene trace_scene(const json& streamlines, const std::string& dataset = kRotation) {
  const json j = {{"technique", "flowfc"}, {"mode", "trace"}, {"dataset", dataset}, {"grid", 24}, {"streamlines", streamlines}};
  return Scene::parse(j, "vtk_part2.json");
}

RenderOutput run_variant(const std::string& name, const Scene& scene, int threads) {
  auto v = VariantRegistry::find("flowfc", name).create();
  v->prepare(scene, RenderSettings{threads});
  return v->render();
}

const json kSeeds = {{"seeds", {{1.3, 0.5, 0.5}, {0.8, 0.7, 0.2}, {1.0, 0.2, 0.9}, {1.45, 0.55, 0.35}}}, {"max_length", 4}};

TEST(FlowfcVtkPart2Peer, StreamTracerLinesLieOnTheRotationsCircles) {
  const Scene scene = trace_scene(kSeeds);
  for (const std::string& tracer : kTracers) {
    SCOPED_TRACE(tracer);
    const RenderOutput out = run_variant(tracer, scene, 1);
    ASSERT_EQ(out.polylines.size(), 4u);
    EXPECT_EQ(out.counters.at("lines"), 4);
    EXPECT_GT(out.counters.at("vtk_steps"), 100);
    RecordProperty(tracer + "_analytic_max_distance", std::to_string(out.counters.at("analytic_max_distance")));
    EXPECT_LE(out.counters.at("analytic_max_distance"), kCircleBound);
    EXPECT_GT(out.counters.at("analytic_mean_distance"), 0);  // single-precision points: never exactly on the circle
    // each line is a closed circle's worth or a full max_length: it went both ways from its seed
    for (const Polyline& l : out.polylines) {
      ASSERT_GE(l.points.size(), 3u);
      ASSERT_EQ(l.attributes.at("speed").size(), l.points.size());
      double arc = 0;
      for (std::size_t i = 1; i < l.points.size(); ++i)
        arc += std::hypot(l.points[i][0] - l.points[i - 1][0], l.points[i][1] - l.points[i - 1][1], l.points[i][2] - l.points[i - 1][2]);
      EXPECT_GT(arc, 1.0);
      EXPECT_LE(arc, 4.0 + 1e-6);
      // the speed on the rotation is the distance to the axis
      const auto& p = l.points[l.points.size() / 2];
      EXPECT_NEAR(l.attributes.at("speed")[l.points.size() / 2], std::hypot(p[0] - 1.0, p[1] - 0.5), 1e-5);
    }
  }
}

TEST(FlowfcVtkPart2Peer, StreamTracerStartsFromTheReferencesSeeds) {
  const Scene scene = trace_scene({{"lattice", 4}, {"max_length", 2}});
  const RenderOutput ref = run_variant("reference", scene, 1);
  ASSERT_GT(ref.polylines.size(), 4u);
  const flowfc::FlowScene fs = flowfc::load_flow_scene(scene);
  const flowfc::StreamlineSettings s = flowfc::parse_streamline_settings(scene, fs);
  VoxelGrid grid = flowfc::grid_over(*fs.mesh, fs.longest_side, fs.file);
  flowfc::locate_voxels_reference(*fs.mesh, grid, 1, fs.file);
  flowfc::lookup_arrays({}, fs.mesh->cell_count(), flowfc::doi_per_cell_reference(fs), grid, 1, fs.file);
  const auto seeds = flowfc::compute_streamlines(fs, grid, s, flowfc::VelocityLookup::Exact, false, 1).seeds;
  ASSERT_EQ(seeds.size(), ref.polylines.size());
  for (const std::string& tracer : kTracers) {
    SCOPED_TRACE(tracer);
    const RenderOutput out = run_variant(tracer, scene, 1);
    ASSERT_EQ(out.polylines.size(), seeds.size());
    for (std::size_t l = 0; l < seeds.size(); ++l) {
      double nearest = 1e9;  // the seed is a point of the line (VTK stores it in single precision)
      for (const auto& p : out.polylines[l].points)
        nearest = std::min(nearest, std::hypot(p[0] - seeds[l][0], p[1] - seeds[l][1], p[2] - seeds[l][2]));
      EXPECT_LE(nearest, 1e-6) << "line " << l;
    }
  }
}

TEST(FlowfcVtkPart2Peer, StreamTracerIsTheSameAtOneAndTwoThreads) {
  const Scene scene = trace_scene(kSeeds);
  for (const std::string& tracer : kTracers) {
    SCOPED_TRACE(tracer);
    const RenderOutput one = run_variant(tracer, scene, 1), two = run_variant(tracer, scene, 2);
    EXPECT_EQ(one.counters.at("smp_threads"), 1);
    EXPECT_EQ(two.counters.at("smp_threads"), 2);
    ASSERT_EQ(one.polylines.size(), two.polylines.size());
    for (std::size_t l = 0; l < one.polylines.size(); ++l) {
      EXPECT_EQ(one.polylines[l].points, two.polylines[l].points) << "line " << l;
      EXPECT_EQ(one.polylines[l].attributes, two.polylines[l].attributes) << "line " << l;
    }
  }
}

TEST(FlowfcVtkPart2Peer, CircleDistanceIsNotBlindNegativeControl) {
  // the same lines measured against the circles of other seeds (each line's seed moved by 0.01
  // in z) sit about 0.01 away: far above kCircleBound
  const Scene scene = trace_scene(kSeeds);
  const RenderOutput out = run_variant("vtk-stream-tracer-rk45", scene, 1);
  flowfc::StreamlineResult shifted;
  shifted.lines = out.polylines;
  for (const auto& p : kSeeds.at("seeds")) shifted.seeds.push_back({p[0].get<double>(), p[1].get<double>(), p[2].get<double>() + 0.01});
  std::map<std::string, double> c;
  flowfc::add_analytic_distances(shifted, "rotation", out.counters.at("h_max"), c);
  EXPECT_GT(c.at("analytic_max_distance"), 100 * kCircleBound);
}

Scene iso_scene(double second_value = 306.1, const std::string& dataset = kRotation) {
  const json j = {{"technique", "flowfc"},
                  {"mode", "isosurface"},
                  {"dataset", dataset},
                  {"grid", 24},
                  {"lookup", {"temperature"}},
                  {"mappings", json::array({{{"type", "iso"}, {"attribute", "temperature"}, {"value", 313.3}, {"alpha", 0.6}},
                                            {{"type", "iso"},
                                             {"attribute", "temperature"},
                                             {"value", second_value},
                                             {"gradient", {{"g_min", 0}, {"g_max", 20}, {"alpha_min", 0.1}, {"alpha_max", 0.9}}}}})}};
  return Scene::parse(j, "vtk_part2_iso.json");
}

std::size_t differing(const GridArray& a, const GridArray& b) {
  EXPECT_EQ(a.values.size(), b.values.size());
  std::size_t n = 0;
  for (std::size_t v = 0; v < std::min(a.values.size(), b.values.size()); ++v) n += a.values[v] != b.values[v];
  return n;
}

TEST(FlowfcVtkPart2Peer, FlyingEdgesIsoVoxelsAreTheReferencesOnALinearField) {
  const Scene scene = iso_scene();
  const RenderOutput ref = run_variant("reference", scene, 1);
  const RenderOutput out = run_variant("vtk-flying-edges", scene, 1);
  ASSERT_NE(out.grid.find("iso_surface"), nullptr);
  ASSERT_NE(out.grid.find("iso_alpha"), nullptr);
  EXPECT_GT(out.counters.at("iso_voxels"), 100);
  EXPECT_EQ(out.counters.at("iso_voxels"), ref.counters.at("iso_voxels"));
  EXPECT_EQ(differing(*ref.grid.find("iso_surface"), *out.grid.find("iso_surface")), 0u);
  EXPECT_EQ(differing(*ref.grid.find("iso_alpha"), *out.grid.find("iso_alpha")), 0u);
  EXPECT_GT(out.counters.at("vtk_triangles"), 100);
  const double h = *std::max_element(out.grid.spacing.begin(), out.grid.spacing.end());
  RecordProperty("fcv_iso_voxel_distance_mean_in_voxels", std::to_string(out.counters.at("fcv_iso_voxel_distance_mean") / h));
  RecordProperty("fcv_iso_voxel_distance_max_in_voxels", std::to_string(out.counters.at("fcv_iso_voxel_distance_max") / h));
  EXPECT_GT(out.counters.at("fcv_iso_voxel_distance_mean"), 0);
  EXPECT_LE(out.counters.at("fcv_iso_voxel_distance_max"), h * (1 + 1e-5));
}

TEST(FlowfcVtkPart2Peer, FlyingEdgesLeavesNoSurfaceAlongAHoleInTheMesh) {
  // a hole of radius 0.3 about the box's centre: its voxels are outside (NaN, 0 in VTK's image),
  // so VTK also contours the hole's wall ("skin"), which fcv's rule and the peer's mapping leave out
  const Scene scene = iso_scene(306.1, "flow:cells=3000,field=rotation,jitter=0.3,seed=3,hole=0.3");
  const RenderOutput ref = run_variant("reference", scene, 1);
  const RenderOutput out = run_variant("vtk-flying-edges", scene, 1);
  EXPECT_GT(out.counters.at("vtk_skin_triangles"), 0);
  EXPECT_EQ(differing(*ref.grid.find("iso_surface"), *out.grid.find("iso_surface")), 0u);
  EXPECT_EQ(differing(*ref.grid.find("iso_alpha"), *out.grid.find("iso_alpha")), 0u);
  const double h = *std::max_element(out.grid.spacing.begin(), out.grid.spacing.end());
  EXPECT_LE(out.counters.at("fcv_iso_voxel_distance_max"), h * (1 + 1e-5));
}

TEST(FlowfcVtkPart2Peer, FlyingEdgesIsTheSameAtOneAndTwoThreads) {
  const Scene scene = iso_scene();
  const RenderOutput one = run_variant("vtk-flying-edges", scene, 1), two = run_variant("vtk-flying-edges", scene, 2);
  EXPECT_EQ(two.counters.at("smp_threads"), 2);
  EXPECT_EQ(one.counters.at("vtk_triangles"), two.counters.at("vtk_triangles"));
  EXPECT_EQ(one.counters.at("fcv_iso_voxel_distance_max"), two.counters.at("fcv_iso_voxel_distance_max"));
  ASSERT_EQ(one.grid.arrays.size(), two.grid.arrays.size());
  for (std::size_t a = 0; a < one.grid.arrays.size(); ++a) EXPECT_EQ(differing(one.grid.arrays[a], two.grid.arrays[a]), 0u) << one.grid.arrays[a].name;
}

TEST(FlowfcVtkPart2Peer, IsoVoxelComparisonIsNotBlindNegativeControl) {
  // the second surface half a voxel's worth of temperature away (|grad| ~ 11.4 per unit, a voxel
  // 1/12): many of its voxels move
  const RenderOutput ref = run_variant("reference", iso_scene(), 1);
  const RenderOutput moved = run_variant("vtk-flying-edges", iso_scene(306.1 + 0.5), 1);
  EXPECT_GT(differing(*ref.grid.find("iso_surface"), *moved.grid.find("iso_surface")), 20u);
}

}  // namespace
}  // namespace fcv::test::flowfc_vtk_part2_peer_test
