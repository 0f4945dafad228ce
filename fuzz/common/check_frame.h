// "A valid object" for the SDOF applications (fuzz/README.md): the Frame an application built
// from a fuzzed input file has the frame's size, relevances in [0, 1], finite blurs and depths,
// and layers of finite premultiplied RGBA (alpha in [0, 1], colour <= alpha up to rounding);
// a violation aborts (a fuzz finding). run_application builds a fixed scene's application over
// the fuzzed file (the targets listing and geojson).
#pragma once
#include "common/check_data.h"
#include "common/fuzz_io.h"
#include "core/scene.h"
#include "reference/sdof/applications.h"
#include "reference/sdof/sdof_frame.h"

#include <cmath>

namespace fcv::fuzz {

inline void check_frame(const sdof::Frame& frame, int width, int height) {
  if (frame.width != width || frame.height != height) invalid("sdof frame: not the scene's image size");
  for (const sdof::Object& o : frame.objects) {
    if (!(o.relevance >= 0 && o.relevance <= 1)) invalid("sdof frame: an object's relevance is not in [0, 1]");
    if (!(std::isfinite(o.blur) && o.blur >= 0)) invalid("sdof frame: an object's blur is not a finite number >= 0");
    if (!std::isfinite(o.depth)) invalid("sdof frame: an object's depth is not finite");
    if (o.layer.width < 0 || o.layer.height < 0 || o.layer.pixels.size() != std::size_t(o.layer.width) * std::size_t(o.layer.height) * 4)
      invalid("sdof frame: a layer's pixels do not match its size");
    for (std::size_t i = 0; i < o.layer.pixels.size(); i += 4) {
      const float a = o.layer.pixels[i + 3];
      if (!(a >= 0 && a <= 1.0f + 1e-5f)) invalid("sdof frame: a layer's alpha is not in [0, 1]");
      for (int c = 0; c < 3; ++c) {
        const float v = o.layer.pixels[i + std::size_t(c)];
        if (!(v >= 0 && v <= a + 1e-5f)) invalid("sdof frame: a layer's colour is not premultiplied (0 <= c <= alpha)");
      }
    }
  }
}

// Writes `scene` (a small image: drawing is not parsing) as scratch_dir()/in.scene.json next to
// the input file it names, loads it and builds its application with 1 thread; checks the frame.
inline void run_application(const nlohmann::json& scene) {
  const auto path = write_input("in.scene.json", scene.dump());
  const Scene s = Scene::load(path);
  check_frame(sdof::build_application(s, 1), s.width, s.height);
}

}  // namespace fcv::fuzz
