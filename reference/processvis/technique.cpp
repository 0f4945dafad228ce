// The processvis technique's descriptor (core/registry.h): process visualization with levels of
// detail driven by DOI, 3D anchoring on a wire-frame model and collision-free spring layout
// (thesis ch. 7, TECHNIQUES.md §6). Modes: "layout" (the instruments' boxes, compared by the
// boxes metrics: displacement of each box centre from the reference's) and "frame" (the drawn
// frame, compared by PSNR). Conformance cases: the procedural process on the procedural plant,
// at most 40 instruments, small screens.
#include "core/registry.h"

#include <map>

namespace fcv {
namespace {

// A feasible case (the boxes' total area fits the screen; the reference reaches zero overlap): the
// lens covers the middle of the plant, so a few groups are detailed and their neighbours overlap.
nlohmann::json processvis_case(int sensors, int group_size, int width, int height, int lens_radius, const std::string& mode) {
  return {{"technique", "processvis"},
          {"mode", mode},
          {"dataset", "plant"},
          {"image", {width, height}},
          {"camera", {{"azimuth", 30}, {"elevation", 25}, {"zoom", 1.1}}},
          {"process",
           {{"procedural",
             {{"sensors", sensors}, {"group_size", group_size}, {"seed", 3}, {"duration", 120},
              {"events", nlohmann::json::array({{{"type", "alarm"}, {"sensor", 1}, {"start", 30}, {"end", 90}}})}}}}},
          {"time", 60},
          {"lod", {{"lens", {{"x", width / 2}, {"y", height / 2}, {"radius", lens_radius}}}, {"alarms", true}}}};
}

TechniqueInfo processvis_technique() {
  TechniqueInfo t;
  t.name = "processvis";
  t.description = "process visualization: instruments with DOI-driven levels of detail, anchored at a 3D wire-frame model's projections, "
                  "placed collision-free by annealed springs";
  t.chapter = "thesis ch. 7; TECHNIQUES.md §6";
  t.modes = {{"layout", {"boxes"}, "reference"}, {"frame", {"image"}, "reference"}};
  t.report_counters = {"instruments", "overlap_area", "mean_displacement", "max_displacement", "iterations", "jitter",
                       "feasible", "converged", "alarming", "detailed", "frames", "draw_ms"};
  // Budgets. layout: box centres within 8 px on average (40 px at worst) of the reference's
  // equilibrium: fast solvers stop at their own tolerance and may settle into a neighbouring
  // equilibrium for a few boxes; a variant that leaves every box at its anchor moves the
  // overlapping ones by tens of px and fails. frame: 30 dB against the reference's drawing;
  // a blank frame scores below 15 dB.
  nlohmann::json rotate = processvis_case(64, 4, 960, 540, 100, "layout");
  rotate["frames"] = 4;
  rotate["rotate_deg_per_frame"] = 5;
  // The fast solver and the peers settle into other equilibria where the plant's anchors cluster
  // (measured: spring-hash 111-140 px from the reference's boxes on average, the Graphviz peers
  // 186-229 px, all with zero overlap where the reference has none): their budget bounds the
  // mean distance to the reference's boxes at 300 px; a layout left at the origin is farther.
  // Graphviz's prism differs between runs by about 2e-11 px (vpsc is bit-identical).
  const nlohmann::json other_equilibria = {{"mean_displacement_max", 300}};
  const std::map<std::string, nlohmann::json> layout_variants = {
      {"spring-hash", other_equilibria}, {"graphviz-prism", other_equilibria}, {"graphviz-vpsc", other_equilibria}};
  const std::map<std::string, nlohmann::json> prism_runs = {{"graphviz-prism", {{"max_displacement_max", 1e-6}}}};
  t.conformance = {
      {"plant-16-layout", processvis_case(64, 4, 960, 540, 100, "layout"), {{"mean_displacement_max", 8}, {"max_displacement_max", 40}},
       prism_runs, layout_variants},
      {"plant-16-rotate", rotate, {{"mean_displacement_max", 8}, {"max_displacement_max", 40}}, prism_runs, layout_variants},
      // The fast solver's frame shows its own equilibrium (measured 21.8 dB against the reference's):
      // 18 dB; a blank frame is below 15.
      {"plant-8-frame", processvis_case(24, 3, 640, 360, 80, "frame"), {{"psnr_db_min", 30}}, {},
       {{"spring-hash", {{"psnr_db_min", 18}}}}},
  };
  return t;
}

}  // namespace

FCV_REGISTER_TECHNIQUE(processvis, processvis_technique());

}  // namespace fcv
