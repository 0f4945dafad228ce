#include "reference/rbf/rbf_scene.h"

#include "core/error.h"
#include "datasets/registry.h"
#include "reference/rbf/encoder.h"
#include "reference/rbf/render_frame.h"
#include "reference/rbf/scalar_points.h"

#include <algorithm>
#include <map>
#include <mutex>
#include <sstream>

namespace fcv::rbf {

const char* to_string(RenderMode m) {
  switch (m) {
    case RenderMode::Slices: return "slices";
    case RenderMode::Plane: return "plane";
    case RenderMode::Iso: return "iso";
  }
  return "?";
}

namespace {

// Grey ramp: transparent at the low end of the range, 0.15 opacity per slice at the top.
TransferFunction default_table() {
  return TransferFunction({{0.0, {0.1f, 0.1f, 0.3f}, 0.0f}, {0.5f, {0.8f, 0.5f, 0.2f}, 0.03f}, {1.0, {1.0f, 1.0f, 0.9f}, 0.15f}});
}

OctreeSettings parse_octree(const JsonFields& f) {
  f.warn_unknown({"epsilon", "max_rbfs_per_cell", "min_reduction", "max_depth", "most_significant",
                  "corner_correction", "programs", "bound"});
  OctreeSettings s;
  s.epsilon = f.number("epsilon", s.epsilon, 1e-12, 1.0);
  s.max_rbfs_per_cell = int(f.integer("max_rbfs_per_cell", s.max_rbfs_per_cell, 1, 1000000));
  s.min_reduction = f.number("min_reduction", s.min_reduction, 0.0, 1.0);
  s.max_depth = int(f.integer("max_depth", s.max_depth, 0, 16));
  s.most_significant = int(f.integer("most_significant", s.most_significant, 0, 1000000));
  s.corner_correction = f.boolean("corner_correction", s.corner_correction);
  s.total_bound = f.choice("bound", {"per-rbf", "total"}, "per-rbf") == "total";
  if (f.has("programs")) {
    const auto& a = f.json().at("programs");
    if (!a.is_array()) f.fail("programs", "expected an array of fragment-program sizes, e.g. [20, 40, 60, 80, 100]");
    for (const auto& v : a) {
      if (!v.is_number_integer() || v.get<long>() < 1) f.fail("programs", "expected positive integers");
      s.programs.push_back(v.get<int>());
    }
    std::sort(s.programs.begin(), s.programs.end());
  }
  return s;
}

}  // namespace

RbfScene parse_rbf_scene(const Scene& scene, const Model& model) {
  const JsonFields f = scene.fields();
  f.warn_unknown({"technique", "dataset", "labels", "camera", "image", "budget", "model", "tolerance", "max_rbfs",
                  "criterion", "max_error", "centres", "basis", "seed", "max_width", "reference", "attribute", "mode", "slices", "table", "scale_bias", "opacity_slices", "plane", "isovalue",
                  "iso_color", "octree", "description", "allow_fallback"});
  (void)f.boolean("allow_fallback", false);  // read by the harness (a fallback within budget); must be a boolean
  RbfScene s;
  if (f.string("mode", std::string("slices")) == "encode")
    f.fail("mode", "\"encode\" scenes measure the encoder: render them with the variants \"input\" and \"encoder\"");
  const std::string mode = f.choice("mode", {"slices", "plane", "iso"}, std::string("slices"));
  s.mode = mode == "plane" ? RenderMode::Plane : mode == "iso" ? RenderMode::Iso : RenderMode::Slices;
  s.slices = int(f.integer("slices", 32, 1, 4096));
  s.table = f.has("table") ? TransferFunction::from_json(f.child("table"), Eigen::Vector3f(1, 1, 1)) : default_table();
  const double lo = model.input.range[0], hi = model.input.range[1];
  s.bias = -lo;
  s.scale = hi > lo ? 1.0 / (hi - lo) : 1.0;
  if (f.has("scale_bias")) {
    const auto sb = f.numbers("scale_bias", 2);
    s.scale = sb[0];
    s.bias = sb[1];
  }
  s.opacity_slices = f.number("opacity_slices", double(s.slices), 1e-6);
  if (f.has("plane")) {
    const JsonFields p = f.child("plane");
    p.warn_unknown({"normal", "offset"});
    if (p.has("normal")) {
      const auto n = p.numbers("normal", 3);
      s.plane_normal = Eigen::Vector3d(n[0], n[1], n[2]);
      if (s.plane_normal.norm() < 1e-12) p.fail("normal", "expected a non-zero vector");
      s.plane_normal.normalize();
    }
    s.plane_offset = p.number("offset", 0.0);
  }
  s.isovalue = f.number("isovalue", 0.5 * (lo + hi));
  if (f.has("iso_color")) {
    const auto c = f.numbers("iso_color", 3);
    s.iso_color = Eigen::Vector3d(c[0], c[1], c[2]);
  }
  if (f.has("octree")) s.octree = parse_octree(f.child("octree"));
  return s;
}

std::shared_ptr<const Model> load_scene_model(const Scene& scene, int threads) {
  const JsonFields f = scene.fields();
  std::ostringstream key;
  EncoderOptions options;
  std::filesystem::path model_path;
  std::string attribute;
  if (f.has("model")) {
    const JsonFields m = f.child("model");
    m.warn_unknown({"path"});
    model_path = m.string("path");
    if (model_path.is_relative()) model_path = scene.base_dir() / model_path;
    key << "file:" << model_path.string();
  } else {
    if (!f.has("tolerance"))
      f.fail("model", "expected \"model\": {\"path\": \"model.json\"}, or a \"tolerance\" to encode the data set with");
    options = encoder_options_from(f);
    attribute = f.string("attribute", std::string());
    options.threads = threads;
    key << "encode:" << scene.dataset.display() << ":" << attribute << ":" << to_string(options.criterion) << ":"
        << options.tolerance << ":" << options.max_rbfs << ":" << to_string(options.centres) << ":"
        << to_string(options.basis) << ":" << options.seed << ":" << options.max_error.value_or(0) << ":" << options.max_width;
  }

  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const Model>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  if (auto it = cache.find(key.str()); it != cache.end()) return it->second;
  std::shared_ptr<const Model> model;
  if (!model_path.empty()) {
    model = std::make_shared<const Model>(read_model(model_path));
  } else {
    const auto data = load_dataset_cached(scene.dataset);
    ScalarPoints points = points_from_dataset(*data, attribute);
    model = std::make_shared<const Model>(encode(points, options).model);
  }
  cache.emplace(key.str(), model);
  return model;
}

LoadedRbfScene load_rbf_scene(const Scene& scene, int threads) {
  LoadedRbfScene s;
  s.model = load_scene_model(scene, threads);
  s.rbf = parse_rbf_scene(scene, *s.model);
  s.frame = std::make_shared<const RenderFrame>(scene, *s.model, s.rbf);
  return s;
}

}  // namespace fcv::rbf
