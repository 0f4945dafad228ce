// The twolevel technique's descriptor (core/registry.h): two-level volume rendering of
// segmented volumes (thesis ch. 2, TECHNIQUES.md §1), and its conformance cases: labelled
// procedural spheres (datasets/phantoms.h), small enough for every variant at 1 and 2 threads.
#include "core/registry.h"

namespace fcv {
namespace {

nlohmann::json phantom_scene(const nlohmann::json& objects, const std::string& global) {
  return {{"technique", "twolevel"},
          {"dataset", "phantom-spheres:size=32"},
          {"labels", "phantom-labels:size=32"},
          {"camera", {{"azimuth", 30}, {"elevation", 20}}},
          {"image", {48, 48}},
          {"global", global},
          {"objects", objects}};
}

TechniqueInfo twolevel_technique() {
  TechniqueInfo t;
  t.name = "twolevel";
  t.description = "two-level volume rendering of segmented volumes: per-object DVR, MIP, surface, x-ray, contour, LMIP; global DVR or MIP of MIPs";
  t.chapter = "thesis ch. 2; TECHNIQUES.md §1";
  t.modes = {{"render", {"image"}, "reference"}};
  t.report_counters = {"voxels_processed", "samples"};
  // Budgets: 25 dB. On 32³ phantoms seen at 48² the shear-warp family's nearest-voxel base-plane
  // compositing (Lacroute & Levoy 1994) measures 29.9 dB and VolPack (8-bit pre-classified
  // opacities) 26.7 dB against the ray caster; a blank image scores about 10 dB (the conformance
  // test's negative control checks that every budget rejects it). The VTK fixed-point caster is
  // not deterministic across threads (TOOLCHAIN.md: a shading seam on the middle slice).
  const nlohmann::json one_object_dvr = nlohmann::json::array({{{"label", 1}, {"mode", "dvr"}}});
  t.conformance = {
      {"spheres-dvr", {{"technique", "twolevel"}, {"dataset", "phantom-spheres:size=32"}, {"camera", {{"azimuth", 30}, {"elevation", 20}}},
                       {"image", {48, 48}}, {"objects", one_object_dvr}},
       {{"psnr_db_min", 25}}, {{"vtk-fixedpoint", {{"psnr_db_min", 30}}}}, {}},
      {"spheres-two-level", phantom_scene(nlohmann::json::array({{{"label", 1}, {"mode", "dvr"}, {"color", {1.0, 0.8, 0.6}}},
                                                                  {{"label", 2}, {"mode", "mip"}, {"color", {0.4, 0.7, 1.0}}},
                                                                  {{"label", 3}, {"mode", "surface"}, {"color", {0.9, 0.3, 0.3}}}}),
                                          "dvr"),
       {{"psnr_db_min", 25}}, {{"vtk-fixedpoint", {{"psnr_db_min", 30}}}}, {}},
      {"spheres-mip-of-mip", phantom_scene(nlohmann::json::array({{{"label", 1}, {"mode", "mip"}}, {{"label", 2}, {"mode", "mip"}}}), "mip"),
       {{"psnr_db_min", 25}}, {{"vtk-fixedpoint", {{"psnr_db_min", 30}}}}, {}},
  };
  return t;
}

}  // namespace

FCV_REGISTER_TECHNIQUE(twolevel, twolevel_technique());

}  // namespace fcv
