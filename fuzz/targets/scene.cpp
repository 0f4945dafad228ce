// Scene JSON: Scene::load (core/scene.h), then the technique's own parse through the registry:
// the scene's reference variant (its "reference", "input" for RBF encoding scenes) is created
// and prepare()d with 1 thread, which parses every technique field and binds it to the data
// (twolevel, contour, rbf, parcoords, sdof with each application, flowfc modes resample / brush /
// scatterplot, processvis).
//
// Harness limits (legitimate work, not parsing: an input beyond them is clamped or skipped so
// that -timeout=1 and -malloc_limit_mb=2048 flag parser faults only; found by the first runs,
// whose 1-s timeouts were an RBF encoder fitting 500 RBFs to disk-out-ref inside prepare()):
//  - the image is clamped to 48x48 for RBF scenes (their prepare() builds every fragment of the
//    frame), to 160x160 for sdof (its applications draw every object's layer) and 16x16 for its
//    volume application (which ray casts every object), to 256x256 for the others; RBF "slices"
//    to 4;
//  - an RBF scene that encodes its data set when loaded ("tolerance" instead of "model") is not
//    encoded (seconds of Levenberg-Marquardt under the sanitizers even for 2 RBFs of 10^3
//    points): its encoder fields are parsed (encoder_options_from) and the scene is bound to a
//    fixed 2-RBF model (parse_rbf_scene) instead;
//  - data sets must be tiny: the bundled cars and tetramesh, procedural ones with size <= 24,
//    rows <= 2000, dims <= 16, aa <= 2, iterations <= 32, flow cells <= 2000, plant tanks and
//    pumps <= 8 and circle <= 32 (the plant's defaults are small; the others' are not);
//  - flowfc: "grid" <= 24 (12 in mode render); part 2's modes (streamlines, trace, isosurface,
//    render) are also rendered once after prepare() (their work is in render(): the lines, the iso
//    voxels, the frame),
//    with at most 8 evenly spaced lines ("max_lines" given; 4 in mode render), a lattice of at
//    most 2 or at most 8 seeds (one of them given), an RK45 tolerance of at least 1e-5 (set so when
//    absent: the reference's default is 1e-8), lines at most 2 long (the procedural flow's longest
//    side), a line width of at most 2 voxels and a 32x32 image (the reference locates every
//    step's points exactly and covers voxels by exact capsules: under the sanitizers the seeds'
//    32 lines at grid 16 took 1-2 s, 16 lines 4 long timed out on the loaded machine);
//  - sdof: at most 24 shapes ("count" or "objects") of "size" <= 64 px (the shapes application;
//    its seed of 20 shapes up to 320 px took 1.1 s at 160x120);
//  - processvis: a procedural process of at most 64 sensors and 2000 samples
//    (duration / sample_interval), "frames" <= 4;
//  - paths resolve in the scratch folder, which holds the bundled files the seeds name (RBF
//    models, brush files, the sdof listing, the processvis plant description and stream), sdof's
//    town map cut to two features a layer, and an 8^3 copy of scenes/twolevel/basins.json for
//    sdof's volume application.
#include "common/check_flowfc.h"
#include "common/fuzz_io.h"
#include "core/registry.h"
#include "core/scene.h"
#include "reference/rbf/encoder.h"
#include "reference/rbf/rbf_scene.h"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <map>
#include <set>

namespace fcv::fuzz {
// Bundled data sets other than the tiny ones: too big to bind in 1 s under the sanitizers.
inline bool is_bundled_name(const std::string& n) {
  static const std::set<std::string> bundled = {"neghip", "bluntfin", "tooth", "headsq", "headmr", "mri-t1", "mri-t1-labels", "mri-t1-nifti",
                                                "frog-labels", "disk-out-ref", "disk-out-ref-hex", "disk-out-ref-tet", "office", "flights-200k"};
  return bundled.count(n) > 0;
}
}  // namespace fcv::fuzz

namespace {

namespace fs = std::filesystem;

bool small_dataset(const fcv::DatasetRef& ref, double max_size) {
  if (ref.is_path()) return true;  // files in the scratch folder only (written by this target)
  static const std::set<std::string> tiny = {"cars", "tetramesh"};
  static const std::set<std::string> procedural = {"phantom-spheres", "phantom-labels", "gaussian-blob", "ramp", "marschner-lobb",
                                                   "basins", "basins-labels", "table", "flow", "plant"};
  const auto colon = ref.name.find(':');
  const std::string base = ref.name.substr(0, colon);
  if (tiny.count(base)) return true;
  if (!procedural.count(base)) return base.find_first_of("/.") == std::string::npos && !fcv::fuzz::is_bundled_name(base);
  if (colon == std::string::npos) return base == "plant";  // the defaults (size 64, 10^4 rows or cells) are too big for 1 s
  bool sized = base == "table" || base == "plant";         // a table's default dims (8) are fine, its rows are checked below
  // "k=v,k=v": the size-like parameters bounded
  std::string_view rest = std::string_view(ref.name).substr(colon + 1);
  while (!rest.empty()) {
    const auto comma = rest.find(',');
    const std::string_view item = rest.substr(0, comma);
    const auto eq = item.find('=');
    if (eq != std::string_view::npos) {
      const std::string_view key = item.substr(0, eq), value = item.substr(eq + 1);
      double v = 1e300;
      std::from_chars(value.data(), value.data() + value.size(), v);
      const double limit = key == "size" ? max_size : key == "rows" || key == "distinct" ? 2000 : key == "dims" || key == "constant" ? 16
                           : key == "aa" ? 2 : key == "iterations" ? 32 : key == "cells" ? 2000 : key == "tanks" || key == "pumps" ? 8
                           : key == "circle" ? 32 : 1e301;
      if (!(v <= limit)) return false;
      if (key == "size" || key == "rows" || key == "cells") sized = true;
    }
    if (comma == std::string_view::npos) break;
    rest = rest.substr(comma + 1);
  }
  return sized;
}

// The files the seeds name (make_seeds.py writes their paths as bare file names), sdof's
// map.geojson cut to two features a layer, and twolevel_basins.json: scenes/twolevel/basins.json
// on an 8^3 grid (sdof's volume application renders each of its objects).
void copy_bundled(const fs::path& scratch) {
  const fs::path root = FCV_SOURCE_ROOT;
  for (const char* f : {"scenes/rbf/neghip.model.json", "scenes/rbf/bluntfin.model.json", "scenes/rbf/disk_out_ref.model.json",
                        "scenes/parcoords/cars_brushes.json", "scenes/parcoords/table_brushes.json", "scenes/parcoords/table_1m_brush.json",
                        "scenes/sdof/listing.csv", "scenes/processvis/plant_process.json",
                        "scenes/processvis/plant_stream.csv", "scenes/flowfc/brushes/hot_fast.json", "scenes/flowfc/brushes/disk_hot_fast.json"}) {
    std::error_code ec;
    fs::copy_file(root / f, scratch / fs::path(f).filename(), fs::copy_options::overwrite_existing, ec);
  }
  nlohmann::json basins = fcv::read_json_file(root / "scenes/twolevel/basins.json");
  basins["dataset"] = "basins:size=8,iterations=8";
  basins["labels"] = "basins-labels:size=8,iterations=8";
  std::ofstream(scratch / "twolevel_basins.json") << basins.dump(1);
  // the map: its first two features of each layer (the whole town takes 0.6 s to draw at 64x48)
  nlohmann::json town = fcv::read_json_file(root / "scenes/sdof/map.geojson");
  std::map<std::string, int> per_layer;
  nlohmann::json kept = nlohmann::json::array();
  for (const auto& f : town["features"])
    if (++per_layer[f["properties"]["layer"].get<std::string>()] <= 2) kept.push_back(f);
  town["features"] = kept;
  std::ofstream(scratch / "map.geojson") << town.dump(1);
}

// A number field of `j` (an object) above `limit`; false when absent or not a number.
bool above(const nlohmann::json& j, const char* key, double limit) {
  return j.is_object() && j.contains(key) && j[key].is_number() && j[key].get<double>() > limit;
}

// The work limits of the header comment that are not the data set's size.
bool within_limits(const fcv::Scene& scene, const std::string& mode) {
  const nlohmann::json& j = scene.json;
  if (scene.technique == "flowfc") {
    if (above(j, "grid", mode == "render" ? 12 : 24)) return false;
    if (j.contains("streamlines") && j["streamlines"].is_object()) {
      const nlohmann::json& s = j["streamlines"];
      // the render mode covers voxels by exact capsules (line_raster.h), the slowest part by far
      if (above(s, "max_lines", mode == "render" ? 4 : 8) || above(s, "lattice", 2) || above(s, "max_length", 2) || above(s, "width", 2))
        return false;
      if (!s.contains("max_lines") && mode != "trace") return false;  // its default is 10^5 lines
      if (mode == "trace" && !s.contains("lattice") && !s.contains("seeds")) return false;  // the default lattice is 8
      if (s.contains("tolerance") && s["tolerance"].is_number() && s["tolerance"].get<double>() < 1e-5) return false;
      if (s.contains("seeds") && s["seeds"].is_array() && s["seeds"].size() > 8) return false;
    }
  }
  if (scene.technique == "sdof") {  // shapes: their number and size (each draws a layer of exact coverage)
    if (above(j, "count", 24)) return false;
    if (j.contains("size") && j["size"].is_array())
      for (const auto& v : j["size"])
        if (!v.is_number() || v.get<double>() > 64) return false;
    if (j.contains("objects") && j["objects"].is_array() && j["objects"].size() > 24) return false;
  }
  if (scene.technique == "processvis") {
    if (above(j, "frames", 4)) return false;
    if (j.contains("process") && j["process"].is_object() && j["process"].contains("procedural")) {
      const nlohmann::json& p = j["process"]["procedural"];
      if (!p.is_object() || above(p, "sensors", 64)) return false;  // the defaults: 16 sensors, 600 s at 1 s
      const double duration = p.contains("duration") && p["duration"].is_number() ? p["duration"].get<double>() : 600;
      const double interval = p.contains("sample_interval") && p["sample_interval"].is_number() ? p["sample_interval"].get<double>() : 1;
      if (!(duration / interval <= 2000)) return false;
    }
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  using namespace fcv;
  static const bool copied = (copy_bundled(fuzz::scratch_dir()), true);
  (void)copied;
  const auto path = fuzz::write_input("in.scene.json", {reinterpret_cast<const char*>(data), size});
  fuzz::run_contract([&] {
    Scene scene = Scene::load(path);
    const bool encodes = scene.technique == "rbf" && scene.json.is_object() && !scene.json.contains("model");
    if (!small_dataset(scene.dataset, 24)) return;
    if (scene.labels && scene.labels->source && !small_dataset(*scene.labels->source, 24)) return;
    const bool sdof_volume = scene.technique == "sdof" && scene.json.is_object() && scene.json.value("application", nlohmann::json()) == "volume";
    const int side = scene.technique == "rbf" ? 48 : sdof_volume ? 16 : scene.technique == "sdof" ? 160 : scene.technique == "flowfc" ? 32 : 256;
    scene.width = std::min(scene.width, side);
    scene.height = std::min(scene.height, side);
    if (scene.json.is_object()) {
      if (scene.json.contains("image")) scene.json["image"] = {scene.width, scene.height};
      nlohmann::json& j = scene.json;
      if (scene.technique == "rbf" && j.contains("slices") && j["slices"].is_number() && j["slices"].get<double>() > 4) j["slices"] = 4;
      if (scene.technique == "flowfc" && j.contains("streamlines") && j["streamlines"].is_object() && !j["streamlines"].contains("tolerance"))
        j["streamlines"]["tolerance"] = 1e-5;  // the reference's default is 1e-8
    }
    const TechniqueInfo& technique = TechniqueRegistry::get(scene.technique);
    const ModeInfo& mode = technique.mode_of(scene.json, scene.file.string());
    if (!within_limits(scene, mode.name)) return;
    const std::string reference = scene.json.contains("reference") ? scene.reference : mode.reference;
    const VariantInfo& variant = VariantRegistry::find(scene.technique, reference);
    if (!variant.accepts(mode.name)) return;
    if (encodes && reference == "reference") {
      static const rbf::Model tiny = [] {
        rbf::Model m;
        m.add(Eigen::Vector3d(0, 0, 0), 1.0, 1.0);
        m.add(Eigen::Vector3d(1, 0.5, 0), 0.5, -0.5);
        m.input.points = 2;
        m.input.bounds = {Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, 1)};
        m.input.range = {-0.5, 1};
        return m;
      }();
      (void)rbf::encoder_options_from(scene.fields());
      (void)rbf::parse_rbf_scene(scene, tiny);
      return;
    }
    std::unique_ptr<Variant> v = variant.create();
    RenderSettings settings;
    settings.threads = 1;
    v->prepare(scene, settings);
    if (scene.technique == "flowfc" && mode.name != "resample" && mode.name != "brush" && mode.name != "scatterplot")
      fuzz::check_part2_output(v->render(), mode.name);
  });
  return 0;
}
