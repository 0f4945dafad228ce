// Shared by the parcoords tests: one frame of a variant on a scene document, and the small
// procedural-table scene with an angular brush that several tests draw.
#pragma once
#include "core/registry.h"

#include <nlohmann/json.hpp>

#include <cstring>
#include <string>

namespace fcv::test {

// One frame of parcoords variant `variant` on `scene` ("technique" filled in) at `threads`.
// `steady`: render a warm-up frame first and return the second (the peers' first frame
// includes their start-up).
inline RenderOutput render_parcoords(const std::string& variant, const nlohmann::json& scene, int threads = 1, bool steady = false) {
  nlohmann::json j = scene;
  j["technique"] = "parcoords";
  auto v = VariantRegistry::find("parcoords", variant).create();
  v->prepare(Scene::parse(j, "parcoords-test.json"), RenderSettings{threads});
  if (steady) v->render();
  return v->render();
}

// 256x160, padding 10, line width 1.25, density gain 3, a smooth angular brush between x1 and x2.
inline nlohmann::json table_scene(const std::string& table, const std::string& blend) {
  using nlohmann::json;
  return {{"dataset", table}, {"image", {256, 160}}, {"padding", 10}, {"blend", blend}, {"line_width", 1.25}, {"density_gain", 3.0},
          {"brushes", {{"brushes", json::array({{{"type", "angular"}, {"axes", {"x1", "x2"}}, {"angles", {-10, 25}}, {"smooth", 40}}})}}}};
}

inline bool same_pixels(const Image& a, const Image& b) {
  return a.pixels.size() == b.pixels.size() && std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

}  // namespace fcv::test
