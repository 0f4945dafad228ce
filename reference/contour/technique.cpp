// The contour technique's descriptor (core/registry.h): non-photorealistic contour rendering
// (thesis ch. 3, TECHNIQUES.md §2), and its conformance case: a contour of procedural spheres.
#include "core/registry.h"

namespace fcv {
namespace {

TechniqueInfo contour_technique() {
  TechniqueInfo t;
  t.name = "contour";
  t.description = "non-photorealistic contour rendering with voxel orderings that skip most voxels";
  t.chapter = "thesis ch. 3; TECHNIQUES.md §2";
  t.modes = {{"render", {"image"}, "reference"}};
  t.report_counters = {"voxels_processed", "voxels_skipped"};
  // Budget: the quick suite's phantom-contour case (contours are thin: SSIM, not PSNR).
  t.conformance = {
      {"spheres-contour",
       {{"technique", "contour"}, {"dataset", "phantom-spheres:size=32"}, {"camera", {{"azimuth", 30}, {"elevation", 20}}},
        {"image", {48, 48}}, {"objects", nlohmann::json::array({{{"label", 1}, {"mode", "contour"}}})}},
       {{"ssim_min", 0.9}}, {}, {}},
  };
  return t;
}

}  // namespace

FCV_REGISTER_TECHNIQUE(contour, contour_technique());

}  // namespace fcv
