// An sdof scene (scenes/sdof/README.md): the application's frame (applications.h), and each
// object's blur from its relevance: the blur function (Fig. 6.3) after the per-image
// calibration (§6.5.1), or, in a 3D scene, the adaptive camera (eq. 6.3/6.4, cameras.h);
// the 2D photo-realistic camera (eq. 6.1/6.2) reports the depth each object is placed at.
// Transitions animate b, not r (§6.5.2), and the auto focus makes everything sharp after its
// timeout: both are a scene's time fields, one frame per time.
#pragma once
#include "core/scene.h"
#include "reference/sdof/sdof_frame.h"

#include <nlohmann/json.hpp>

namespace fcv::sdof {

struct SdofScene {
  Frame frame;                  // objects with relevance and blur assigned
  BlurFunction blur_function;   // after calibration
  nlohmann::json details;       // per object: name, relevance, blur, depth / focus distance (the record's details)
};

// Throws InputError naming the scene file and field (r outside [0, 1], t or s outside their
// ranges, b_max < s, ...).
SdofScene load_sdof_scene(const Scene& scene, int threads);

}  // namespace fcv::sdof
