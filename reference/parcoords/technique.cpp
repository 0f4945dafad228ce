// The parcoords technique's descriptor (core/registry.h): parallel coordinates with angular,
// smooth and composite brushes (thesis ch. 5, TECHNIQUES.md §4), and its conformance cases:
// small tables (cars, the procedural table with NaN cells) at 160x120, small enough for the
// exact-coverage reference at 1 and 2 threads.
#include "core/registry.h"

namespace fcv {
namespace {

// The brushes of the cars cases: a smooth range brush, a smooth angular brush and their
// Lukasiewicz AND, OR'ed with a sharp range brush (min/max).
nlohmann::json cars_brushes() {
  using nlohmann::json;
  return {{"brushes",
           json::array({{{"name", "light"}, {"type", "range"}, {"axis", "Weight_in_lbs"}, {"range", {1600, 2600}}, {"smooth", 25}},
                        {{"name", "economical"}, {"type", "angular"}, {"axes", {"Miles_per_Gallon", "Cylinders"}}, {"angles", {-40, -10}}, {"smooth", 30}},
                        {{"name", "light-economical"}, {"type", "and"}, {"norm", "lukasiewicz"}, {"of", {"light", "economical"}}},
                        {{"type", "or"}, {"of", json::array({"light-economical", {{"type", "range"}, {"axis", "Horsepower"}, {"range", {180, 230}}}})}}})}};
}

nlohmann::json cars_scene(const std::string& blend) {
  return {{"technique", "parcoords"}, {"dataset", "cars"}, {"image", {160, 120}}, {"padding", 8},
          {"line_width", 1.5},        {"blend", blend},    {"brushes", cars_brushes()}};
}

TechniqueInfo parcoords_technique() {
  TechniqueInfo t;
  t.name = "parcoords";
  t.description = "parallel coordinates with angular, smooth and composite brushes: DOI-driven anti-aliased polylines, over or density blending";
  t.chapter = "thesis ch. 5; TECHNIQUES.md §4";
  t.modes = {{"render", {"image"}, "reference"}, {"brush", {"rows"}, "reference"}};
  t.report_counters = {"segments_drawn", "pixels_touched", "gap_rasterizations", "bins_drawn", "nan_segments_skipped", "rows",
                       "preview_ms", "preview_psnr_db"};
  // Budgets. render: 30 dB against the exact coverage (the float scanline's one-pixel falloff
  // measures 36-44 dB on these cases, the density bins' endpoint quantization to one bin per
  // pixel row ~36 dB); a blank image scores below 20 dB (the conformance test's negative control
  // checks that the budget rejects it). brush: the blocked evaluator uses the reference's
  // per-value functions, so it must agree to rounding (max_abs 1e-12).
  nlohmann::json nan_table = {{"technique", "parcoords"}, {"dataset", "table:rows=600,dims=5,nan=0.03,seed=7"},
                              {"image", {160, 120}}, {"padding", 8}, {"blend", "density"}, {"density_gain", 2.0},
                              {"brushes", {{"brushes", nlohmann::json::array({{{"type", "angular"}, {"axes", {"x0", "x1"}}, {"angles", {0, 20}}, {"smooth", 50}}})}}}};
  nlohmann::json brush_scene = cars_scene("over");
  brush_scene["mode"] = "brush";
  t.conformance = {
      // The peers draw aliased one-pixel GL lines with their own opacity model (docs/techniques/
      // parcoords.md "Peers"): measured 13.1 dB (vtk-chart) and 14.1 dB (plotly), a blank frame 7.8 dB.
      {"cars-over", cars_scene("over"), {{"psnr_db_min", 30}}, {}, {{"vtk-chart", {{"psnr_db_min", 11}}}, {"plotly", {{"psnr_db_min", 12}}}}},
      {"cars-density", cars_scene("density"), {{"psnr_db_min", 30}}, {}, {}},
      {"table-nan-density", nan_table, {{"psnr_db_min", 30}}, {}, {}},
      {"cars-brush", brush_scene, {{"max_abs_max", 1e-12}}, {}, {}},
  };
  return t;
}

}  // namespace

FCV_REGISTER_TECHNIQUE(parcoords, parcoords_technique());

}  // namespace fcv
