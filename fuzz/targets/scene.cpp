// Scene JSON: Scene::load (core/scene.h), then the technique's own parse through the registry:
// the scene's reference variant (its "reference", "input" for RBF encoding scenes) is created
// and prepare()d with 1 thread, which parses every technique field and binds it to the data
// (twolevel, contour, rbf, parcoords).
//
// Harness limits (legitimate work, not parsing: an input beyond them is clamped or skipped so
// that -timeout=1 and -malloc_limit_mb=2048 flag parser faults only; found by the first runs,
// whose 1-s timeouts were an RBF encoder fitting 500 RBFs to disk-out-ref inside prepare()):
//  - the image is clamped to 48x48 for RBF scenes (their prepare() builds every fragment of the
//    frame), to 256x256 for the others; RBF "slices" to 4;
//  - an RBF scene that encodes its data set when loaded ("tolerance" instead of "model") is not
//    encoded (seconds of Levenberg-Marquardt under the sanitizers even for 2 RBFs of 10^3
//    points): its encoder fields are parsed (encoder_options_from) and the scene is bound to a
//    fixed 2-RBF model (parse_rbf_scene) instead;
//  - data sets must be tiny: the bundled cars and tetramesh, procedural ones with size <= 24,
//    rows <= 2000, dims <= 16, aa <= 2, iterations <= 32;
//    paths resolve in the scratch folder (which holds the bundled RBF models and brush files
//    the seeds name).
#include "common/fuzz_io.h"
#include "core/registry.h"
#include "core/scene.h"
#include "reference/rbf/encoder.h"
#include "reference/rbf/rbf_scene.h"

#include <algorithm>
#include <charconv>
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
                                                   "basins", "basins-labels", "table"};
  const auto colon = ref.name.find(':');
  const std::string base = ref.name.substr(0, colon);
  if (tiny.count(base)) return true;
  if (!procedural.count(base)) return base.find_first_of("/.") == std::string::npos && !fcv::fuzz::is_bundled_name(base);
  if (colon == std::string::npos) return false;  // the defaults (size 64, 10^4 rows) are too big for 1 s
  bool sized = base == "table";                  // a table's default dims (8) are fine, its rows are checked below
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
                           : key == "aa" ? 2 : key == "iterations" ? 32 : 1e301;
      if (!(v <= limit)) return false;
      if (key == "size" || key == "rows") sized = true;
    }
    if (comma == std::string_view::npos) break;
    rest = rest.substr(comma + 1);
  }
  return sized;
}

void copy_bundled(const fs::path& scratch) {
  const fs::path root = FCV_SOURCE_ROOT;
  for (const char* f : {"scenes/rbf/neghip.model.json", "scenes/rbf/bluntfin.model.json", "scenes/rbf/disk_out_ref.model.json",
                        "scenes/parcoords/cars_brushes.json", "scenes/parcoords/table_brushes.json", "scenes/parcoords/table_1m_brush.json"}) {
    std::error_code ec;
    fs::copy_file(root / f, scratch / fs::path(f).filename(), fs::copy_options::overwrite_existing, ec);
  }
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
    const int side = scene.technique == "rbf" ? 48 : 256;
    scene.width = std::min(scene.width, side);
    scene.height = std::min(scene.height, side);
    if (scene.json.is_object()) {
      if (scene.json.contains("image")) scene.json["image"] = {scene.width, scene.height};
      nlohmann::json& j = scene.json;
      if (scene.technique == "rbf" && j.contains("slices") && j["slices"].is_number() && j["slices"].get<double>() > 4) j["slices"] = 4;
    }
    const TechniqueInfo& technique = TechniqueRegistry::get(scene.technique);
    const ModeInfo& mode = technique.mode_of(scene.json, scene.file.string());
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
  });
  return 0;
}
