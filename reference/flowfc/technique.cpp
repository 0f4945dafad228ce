// The flowfc technique's descriptor (core/registry.h): flow focus+context (thesis ch. 4,
// TECHNIQUES.md §3). Part 1: many attributes per cell, smooth and composite brushing into a DOI,
// the linked scatterplot, and resampling of unstructured and curvilinear meshes to a voxel grid.
// Part 2 (§4.4-4.5; reference_modes.h): streamlines, isosurfaces and the rendered mappings, whose
// conformance cases and counters come from their own files (streamlines.h, mappings.h).
// Conformance cases: the procedural flow (datasets/flow_fields.h) at a few thousand cells and a
// grid of 24 along the longest side, small enough for the exact reference at 1 and 2 threads.
#include "core/registry.h"
#include "reference/flowfc/mappings.h"
#include "reference/flowfc/streamlines.h"

#include <algorithm>

namespace fcv {
namespace {

// Three smooth brushes on the procedural flow's attributes (datasets/flow_fields.h): fast and
// high pressure combined by the Lukasiewicz AND, OR'ed (min/max) with a warm region.
nlohmann::json flow_brushes() {
  using nlohmann::json;
  return {{"brushes",
           json::array({{{"name", "fast"}, {"type", "range"}, {"axis", "|velocity|"}, {"range", {0.3, 0.6}}, {"smooth", 30}},
                        {{"name", "high-pressure"}, {"type", "range"}, {"axis", "pressure"}, {"range", {0.1, 0.3}}, {"smooth", 20}},
                        {{"name", "fast-high-pressure"}, {"type", "and"}, {"norm", "lukasiewicz"}, {"of", {"fast", "high-pressure"}}},
                        {{"type", "or"},
                         {"of", json::array({"fast-high-pressure", {{"type", "range"}, {"axis", "temperature"}, {"range", {315, 320}}, {"smooth", 10}}})}}})}};
}

// A case's scene on a procedural flow (datasets/flow_fields.h: 3000 tetrahedra requested give
// 12 * 6^3 = 2592; 2000 hexahedra 2 * 10^3).
nlohmann::json flow_scene(const std::string& mode, const std::string& dataset) {
  nlohmann::json s = {{"technique", "flowfc"}, {"mode", mode}, {"dataset", dataset}, {"brushes", flow_brushes()}};
  if (mode == "resample") {
    s["grid"] = 24;
    s["lookup"] = {"velocity", "pressure"};
  }
  if (mode == "scatterplot") {
    s["image"] = {96, 96};
    s["scatterplot"] = {{"x", "pressure"}, {"y", "|velocity|"}};
  }
  return s;
}

TechniqueInfo flowfc_technique() {
  TechniqueInfo t;
  t.name = "flowfc";
  t.description =
      "flow focus+context: many attributes per cell, smooth and composite brushing into a DOI, the linked scatterplot, "
      "resampling of unstructured and curvilinear meshes to a voxel grid (exact point location, redirection table); "
      "part 2: DOI-seeded evenly spaced streamlines, gradient-dependent isosurfaces and triplets, DOI volume rendering, "
      "drawn as voxel objects by the two-level renderers";
  t.chapter = "thesis ch. 4; TECHNIQUES.md §3";
  t.modes = {{"resample", {"grid"}, "reference"},     {"brush", {"rows"}, "reference"},
             {"scatterplot", {"image"}, "reference"},  {"streamlines", {"polylines"}, "reference"},
             {"trace", {"polylines"}, "reference"},    {"isosurface", {"grid"}, "reference"},
             {"render", {"image"}, "reference"}};
  t.report_counters = {"voxels",          "voxels_inside",   "tie_voxels",         "cells",        "tets",
                       "candidate_tests", "bytes_per_voxel", "locator_bytes", "degenerate_cells",   "rows_selected", "rows_touched",
                       "velocity_max_error_vs_analytic",     "pressure_max_error_vs_analytic",
                       // part 2's peers (vtk_stream_peer.cpp, vtk_contour_peer.cpp)
                       "integrate_ms", "vtk_steps", "vtk_contour_ms", "vtk_triangles", "fcv_iso_voxel_distance_mean",
                       "fcv_iso_voxel_distance_max", "smp_threads"};
  // Budgets. resample: at most 0.1% of the voxels in another cell than the reference's away from
  // face ties (the 99.9%); the arrays are looked up through the cell, so a variant that
  // finds the same cells has them exactly. A blank grid (every voxel outside) misses every voxel
  // inside the mesh (all of them here), far above the budget. Cases: jittered tetrahedra (no
  // ties); unjittered ones on a grid whose centres fall on the Kuhn split's planes (52% of the
  // voxels are face ties: the tie rule); jittered hexahedra, whose faces are bilinear (the
  // reference tests the true cell, the redirection table the two triangles of each face: measured
  // 0.41% of voxels apart at jitter 0.2, 3.4% at 0.3; budget 1%). brush: the blocked evaluator uses
  // the reference's per-value functions (max_abs 1e-12); a blank DOI column differs by 1 where the
  // brushes select. scatterplot: 30 dB against the exact-coverage reference.
  const std::string tets = "flow:cells=3000,field=rotation,jitter=0.3,seed=3";
  const std::string ties = "flow:cells=3000,field=uniform,jitter=0,seed=1";
  const std::string hexes = "flow:cells=2000,field=abc,cell=hex,jitter=0.2,seed=5";
  // VTK's locators find another cell than the exact test for 0.93% of this case's voxels (none
  // of them face ties: VTK's own tolerance); its budget is 2%.
  const nlohmann::json vtk_budget = {{"cell_mismatch_fraction_max", 0.02}};
  // VTK 9.1's image probe loops over the cells in parallel and each writes every centre it accepts:
  // a centre two cells accept (1.6% of this case's voxels) goes to whichever thread writes last,
  // so its 2-thread grid may differ there from its 1-thread grid (measured 0 or 1 of 3456 voxels).
  const nlohmann::json vtk_threads = {{"cell_mismatch_fraction_max", 0.02}};
  nlohmann::json tie_scene = flow_scene("resample", ties);
  tie_scene["grid"] = 20;  // centres (i + 1/2) / 10 against cubes of 1/6: x - y in Z/6 for half of them
  t.conformance = {
      {"flow-tets-resample", flow_scene("resample", tets), {{"cell_mismatch_fraction_max", 0.001}},
       {{"vtk-probe", vtk_threads}, {"vtk-resample-to-image", vtk_threads}},
       {{"vtk-probe", vtk_budget}, {"vtk-resample-to-image", vtk_budget}}},
      {"flow-ties-resample", tie_scene, {{"cell_mismatch_fraction_max", 0.001}}, {}, {}},
      {"flow-hex-resample", flow_scene("resample", hexes), {{"cell_mismatch_fraction_max", 0.01}}, {}, {}},
      {"flow-brush", flow_scene("brush", tets), {{"max_abs_max", 1e-12}}, {}, {}},
      {"flow-scatterplot", flow_scene("scatterplot", tets), {{"psnr_db_min", 30}}, {}, {}},
  };
  // Part 2 (streamlines.h, mappings.h): each mode's cases and counters live with its code.
  for (auto cases : {flowfc::streamline_conformance_cases(), flowfc::mapping_conformance_cases()})
    for (auto& c : cases) t.conformance.push_back(std::move(c));
  for (auto names : {flowfc::streamline_report_counters(), flowfc::mapping_report_counters()})
    for (auto& n : names)
      if (std::find(t.report_counters.begin(), t.report_counters.end(), n) == t.report_counters.end()) t.report_counters.push_back(n);
  return t;
}

}  // namespace

FCV_REGISTER_TECHNIQUE(flowfc, flowfc_technique());

}  // namespace fcv
