// flowfc scenes (reference/flowfc/flowfc_scene.h) and the reference variant end to end: fields
// parsed and checked (InputError naming the file and field for every bad input of the issue: an
// index out of range, an attribute of the wrong length, a brush on an unknown attribute, a grid
// of 0 or beyond memory, a data set that is no mesh), the DOI by both evaluators, the reference's
// resampled grid against the analytic field, and cells with repeated points counted.
#include "core/error.h"
#include "core/registry.h"
#include "core/scene.h"
#include "reference/flowfc/flowfc_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace fcv::test::flowfc_scene_test {

using nlohmann::json;

json brushes() {
  return {{"brushes", json::array({{{"name", "fast"}, {"type", "range"}, {"axis", "|velocity|"}, {"range", {0.3, 0.6}}, {"smooth", 30}},
                                   {{"name", "warm"}, {"type", "range"}, {"axis", "temperature"}, {"range", {310, 320}}, {"smooth", 10}},
                                   {{"type", "and"}, {"norm", "lukasiewicz"}, {"of", {"fast", "warm"}}}})}};
}

json scene_doc(const std::string& mode) {
  return {{"technique", "flowfc"}, {"mode", mode}, {"dataset", "flow:cells=800,jitter=0.3"}, {"grid", 16}, {"brushes", brushes()}};
}

flowfc::FlowScene load(const json& doc) { return flowfc::load_flow_scene(Scene::parse(doc, "s.json")); }

// The error of loading `doc` (empty when it loads).
std::string load_error(const json& doc) {
  try {
    load(doc);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

RenderOutput render_reference(const json& doc, int threads = 1) {
  auto v = VariantRegistry::find("flowfc", "reference").create();
  v->prepare(Scene::parse(doc, "s.json"), RenderSettings{threads});
  return v->render();
}

TEST(FlowScene, FieldsAndDefaults) {
  const flowfc::FlowScene s = load(scene_doc("brush"));
  EXPECT_EQ(s.mode, "brush");
  EXPECT_EQ(s.analytic_field, "rotation");
  EXPECT_EQ(s.longest_side, 16);
  EXPECT_EQ(s.lookup, (std::vector<std::string>{"velocity", "pressure", "temperature"}));  // every attribute by default
  ASSERT_TRUE(s.brushes.has_value());
  EXPECT_EQ(s.cells->rows(), s.mesh->cell_count());
  json no_mode = scene_doc("brush");
  no_mode.erase("mode");
  EXPECT_EQ(load(no_mode).mode, "resample");
}

TEST(FlowScene, DoiByBothEvaluatorsAgrees) {
  const flowfc::FlowScene s = load(scene_doc("brush"));
  const auto a = flowfc::doi_per_cell_reference(s), b = flowfc::doi_per_cell_blocked(s, 2);
  ASSERT_EQ(a.size(), b.size());
  double worst = 0, selected = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    worst = std::max(worst, std::abs(a[i] - b[i]));
    selected += a[i] > 0;
  }
  EXPECT_LE(worst, 1e-12);
  EXPECT_GT(selected, 0);                   // the brushes select something ...
  EXPECT_LT(selected, double(a.size()));    // ... but not everything
  json none = scene_doc("brush");
  none.erase("brushes");
  const auto ones = flowfc::doi_per_cell_reference(load(none));
  EXPECT_EQ(ones, std::vector<double>(ones.size(), 1.0));
}

TEST(FlowScene, BadFieldsNameTheFileAndField) {
  json d = scene_doc("resample");
  d["grid"] = 0;
  EXPECT_NE(load_error(d).find("s.json: grid"), std::string::npos) << load_error(d);
  d["grid"] = 60000;
  EXPECT_NE(load_error(d).find("GiB"), std::string::npos) << load_error(d);
  d = scene_doc("resample");
  d["lookup"] = {"velocity", "vorticity"};
  EXPECT_NE(load_error(d).find("lookup[1]"), std::string::npos) << load_error(d);
  d = scene_doc("brush");
  d["brushes"]["brushes"][0]["axis"] = "speed";
  EXPECT_NE(load_error(d).find("speed"), std::string::npos) << load_error(d);
  EXPECT_NE(load_error(d).find("s.json"), std::string::npos) << load_error(d);
  d = scene_doc("brush");
  d["derived"] = {"vorticity(pressure)"};
  EXPECT_NE(load_error(d).find("derived[0]"), std::string::npos) << load_error(d);
  d = scene_doc("brush");
  d["dataset"] = "gaussian-blob:size=8";
  EXPECT_NE(load_error(d).find("needs a mesh"), std::string::npos) << load_error(d);
  d = scene_doc("brush");
  d["mode"] = "volume-render";  // no such mode (part 2 has "render")
  EXPECT_NE(load_error(d).find("mode"), std::string::npos) << load_error(d);
}

// A legacy VTK file of two tetrahedra and a hexahedron; `edit` changes its text.
std::filesystem::path write_mesh(const std::string& name, const std::string& cells, const std::string& point_data) {
  const auto dir = std::filesystem::temp_directory_path() / "fcv_flowfc_scene_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream f(path);
  f << "# vtk DataFile Version 2.0\ntest\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 9 float\n"
       "0 0 0\n1 0 0\n0 1 0\n0 0 1\n2 0 0\n3 0 0\n3 1 0\n2 1 0\n2 0 1\n"
    << cells << point_data;
  return path;
}

TEST(FlowScene, BadMeshesAndTheRepeatedPointRule) {
  const std::string types = "CELL_TYPES 2\n10\n12\n";
  const std::string good_data = "POINT_DATA 9\nSCALARS s float 1\nLOOKUP_TABLE default\n0 1 2 3 4 5 6 7 8\n";
  // A hexahedron with a repeated point: loads; never located; counted.
  const auto repeated = write_mesh("repeated.vtk", "CELLS 2 14\n4 0 1 2 3\n8 4 5 6 7 8 8 8 8\n" + types, good_data);
  json d = {{"technique", "flowfc"}, {"mode", "resample"}, {"dataset", {{"path", repeated.string()}}}, {"grid", 12}};
  const RenderOutput out = render_reference(d);
  EXPECT_EQ(out.counters.at("degenerate_cells"), 1);
  for (std::int32_t c : out.grid.cell) EXPECT_NE(c, 1);
  EXPECT_GT(out.counters.at("voxels_inside"), 0);
  // An index out of range, an attribute of the wrong length: InputError naming the file.
  const auto out_of_range = write_mesh("index.vtk", "CELLS 2 14\n4 0 1 2 30\n8 4 5 6 7 8 8 8 8\n" + types, good_data);
  d["dataset"] = {{"path", out_of_range.string()}};
  EXPECT_NE(load_error(d).find("index.vtk"), std::string::npos) << load_error(d);
  const auto short_data = write_mesh("short.vtk", "CELLS 2 14\n4 0 1 2 3\n8 4 5 6 7 8 8 8 8\n" + types,
                                     "POINT_DATA 8\nSCALARS s float 1\nLOOKUP_TABLE default\n0 1 2 3 4 5 6 7\n");
  d["dataset"] = {{"path", short_data.string()}};
  EXPECT_NE(load_error(d).find("short.vtk"), std::string::npos) << load_error(d);
}

TEST(FlowReference, ResampledVelocityIsWithinACellOfTheAnalyticField) {
  json d = scene_doc("resample");
  d["lookup"] = {"velocity", "pressure"};
  const RenderOutput a = render_reference(d, 1), b = render_reference(d, 2);
  EXPECT_EQ(a.grid.cell, b.grid.cell);
  ASSERT_EQ(a.grid.arrays.size(), 3u);  // velocity, pressure, doi
  EXPECT_EQ(a.grid.arrays[2].name, "doi");
  EXPECT_EQ(a.counters.at("voxels_inside"), double(a.grid.voxels()));
  // The lookup gives the cell's mean of its points' velocities: for the rigid rotation
  // |v(x) - mean v(p_i)| = omega |x - centroid| <= omega * (the cell's diameter); cubes of
  // side h = 1/4 (800 cells: m = 4), jittered by 0.3 h: diameter <= sqrt(3) * 1.3 h.
  const double h = 0.25;
  EXPECT_LE(a.counters.at("velocity_max_error_vs_analytic"), std::sqrt(3.0) * 1.3 * h);
  EXPECT_GT(a.counters.at("velocity_max_error_vs_analytic"), 0);
  EXPECT_GT(a.counters.at("candidate_tests"), a.counters.at("voxels"));
}

TEST(FlowReference, BrushModeWritesTheDoiOnTheMesh) {
  const RenderOutput out = render_reference(scene_doc("brush"));
  ASSERT_TRUE(out.rows_mesh);
  EXPECT_EQ(out.rows.size(), out.rows_mesh->cell_count());
  EXPECT_EQ(out.rows_name, "doi");
  EXPECT_GT(out.counters.at("rows_touched"), 0);
}

}  // namespace fcv::test::flowfc_scene_test
