// The SDOF map's vector layers (reference/sdof/map_app.cpp: a GeoJSON FeatureCollection of
// points, lines and polygons, layered by a feature property). The input is the GeoJSON file; a
// fixed "map" scene (scratch_dir()/in.scene.json, 128x96, a style for some layers; no "order"
// or "relevance", which would reject every file without those layers) builds the application
// over it and the frame must be valid (common/check_frame.h).
#include "common/check_frame.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  using namespace fcv;
  fuzz::write_input("in.geojson", {reinterpret_cast<const char*>(data), size});
  static const nlohmann::json scene = nlohmann::json::parse(R"({
    "technique": "sdof", "dataset": "town-map", "application": "map", "image": [128, 96], "geojson": "in.geojson",
    "default_relevance": 0.1,
    "style": {"roads": {"width": 3, "color": [0.2, 0.2, 0.2, 1]}, "pois": {"radius": 4}}, "margin": 6})");
  fuzz::run_contract([&] { fuzz::run_application(scene); });
  return 0;
}
