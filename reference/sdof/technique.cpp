// The sdof technique's descriptor (core/registry.h): semantic depth of field, objects blurred by
// their relevance (thesis ch. 6, TECHNIQUES.md §5), and its conformance cases: small "shapes"
// frames (shapes_app.cpp) with non-integer blurs from the blur function, an object across the
// frame border, a blur larger than the frame, a full-frame backdrop, a calibrated blur function
// and a transition half-way, small enough for the direct-sum reference at 1 and 2 threads.
#include "core/registry.h"

#include <map>

namespace fcv::sdof::technique_detail {

// 96x80, 12 random objects on 4 relevance levels: r = 1 sharp, r = 2/3, 1/3, 0 blurred by
// 1.5 + (0.9 - r) / 0.9 * 10 = 4.09, 7.80, 11.5 pixels; plus a rectangle across the left border
// (b = 5.5) and a disc with b = 120, larger than the frame (its blur spreads it over the frame).
nlohmann::json mixed_scene() {
  using nlohmann::json;
  return {{"technique", "sdof"},
          {"dataset", "shapes"},
          {"application", "shapes"},
          {"image", {96, 80}},
          {"count", 12},
          {"levels", 4},
          {"seed", 5},
          {"size", {6, 30}},
          {"blur", {{"threshold", 0.9}, {"step", 1.5}, {"max", 11.5}}},
          {"objects", json::array({{{"shape", "rect"}, {"at", {-6, 30}}, {"size", {20, 18}}, {"color", {0.9, 0.8, 0.1, 1}}, {"blur", 5.5}},
                                   {{"shape", "disc"}, {"at", {48, 40}}, {"size", {30}}, {"color", {0.2, 0.4, 1, 1}}, {"blur", 120}}})}};
}

// 64x48: the backdrop (r = 0) under 6 discs on 3 levels; min_difference 3 grows b_max from 4 to
// 2 + 3 * 0.8 / 0.5 = 6.8 so that r = 0 and r = 0.5 get blurs 3 apart.
nlohmann::json backdrop_scene() {
  return {{"technique", "sdof"}, {"dataset", "shapes"}, {"application", "shapes"}, {"image", {64, 48}},
          {"count", 6},          {"levels", 3},         {"seed", 11},              {"kind", "discs"},
          {"size", {5, 20}},     {"backdrop", {{"relevance", 0.0}}},
          {"blur", {{"threshold", 0.8}, {"step", 2.0}, {"max", 4.0}, {"min_difference", 3.0}, {"max_limit", 20.0}}}};
}

// The mixed frame 0.35 s into a 1 s linear transition from a steeper blur function: every b
// between its old and its new value, none of them integer.
nlohmann::json transition_scene() {
  nlohmann::json s = mixed_scene();
  s["transition"] = {{"from", {{"blur", {{"threshold", 0.5}, {"step", 3.0}, {"max", 17.0}}}}}, {"duration_s", 1.0}, {"easing", "linear"}};
  s["time_s"] = 0.35;
  return s;
}

TechniqueInfo sdof_technique() {
  TechniqueInfo t;
  t.name = "sdof";
  t.description = "semantic depth of field: objects blurred by relevance (generalized box filter of size b = blur(r)), layered composition";
  t.chapter = "thesis ch. 6; TECHNIQUES.md §5";
  t.modes = {{"render", {"image"}, "reference"}};
  t.report_counters = {"objects", "distinct_blurs", "blurred_pixels", "max_blur", "spill_outside_fraction", "spill_neighbour_fraction"};
  // Budget: 45 dB against the double reference (the fast-vs-reference bound for float
  // paths); a blank frame scores far below it (the conformance test's negative control).
  const nlohmann::json budget = {{"psnr_db_min", 45}};
  // Variants that compute a related but different frame, with budgets below their measured
  // PSNR on these three cases (helper measurements, 2026-12-17; to be confirmed by their
  // authors): the 8-bit accumulation emulation (34.1-34.8 dB), the peers' integer boxes
  // (OIIO 34.2-36.2 dB, OpenCV 30.6-39.7 dB) and the per-b shared canvases where equal-b
  // objects overlap (41.9 dB).
  const std::map<std::string, nlohmann::json> related = {{"accum8", {{"psnr_db_min", 30}}},
                                                         {"oiio-box", {{"psnr_db_min", 30}}},
                                                         {"oiio-box-2d", {{"psnr_db_min", 30}}},
                                                         {"opencv-box", {{"psnr_db_min", 27}}},
                                                         {"running-sums-per-b", {{"psnr_db_min", 38}}}};
  t.conformance = {
      {"shapes-mixed", mixed_scene(), budget, {}, related},
      {"shapes-backdrop", backdrop_scene(), budget, {}, related},
      {"shapes-transition", transition_scene(), budget, {}, related},
  };
  return t;
}

}  // namespace fcv::sdof::technique_detail

FCV_REGISTER_TECHNIQUE(sdof, fcv::sdof::technique_detail::sdof_technique());
