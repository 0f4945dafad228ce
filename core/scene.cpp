#include "core/scene.h"

#include "core/registry.h"

#include "core/error.h"

namespace fcv {

DatasetRef parse_dataset_ref(const JsonFields& parent, const std::string& key, const std::filesystem::path& base) {
  if (!parent.has(key)) parent.fail(key, "missing required field");
  const auto& v = parent.json().at(key);
  DatasetRef ref;
  if (v.is_string()) {
    ref.name = v.get<std::string>();
    if (ref.name.empty()) parent.fail(key, "expected a data set name, got an empty string");
    return ref;
  }
  if (v.is_object()) {
    JsonFields f = parent.child(key);
    if (f.has("path")) {
      std::filesystem::path p = f.string("path");
      ref.path = p.is_absolute() ? p : base / p;
      return ref;
    }
    if (f.has("name")) {
      ref.name = f.string("name");
      return ref;
    }
  }
  parent.fail(key, "expected a data set name or {\"path\": \"file\"}");
}

CameraSpec parse_camera(const JsonFields& c) {
  c.warn_unknown({"azimuth", "elevation", "zoom", "projection", "fov", "distance"});
  CameraSpec s;
  s.azimuth_deg = c.number("azimuth", 0.0);
  s.elevation_deg = c.number("elevation", 0.0, -90.0, 90.0);
  s.zoom = c.number("zoom", 1.0);
  if (s.zoom <= 0) c.fail("zoom", "expected a number > 0");
  const std::string proj = c.choice("projection", {"orthographic", "perspective"}, "orthographic");
  s.projection = proj == "perspective" ? Projection::Perspective : Projection::Orthographic;
  s.fov_deg = c.number("fov", 30.0);
  if (s.fov_deg <= 0 || s.fov_deg >= 170) c.fail("fov", "expected a field of view in (0, 170) degrees");
  s.distance = c.number("distance", 0.0, 0.0);
  return s;
}

Scene Scene::parse(const nlohmann::json& j, const std::filesystem::path& file) {
  Scene s;
  s.file = file;
  s.json = j;
  const JsonFields f(s.json, file.string());
  if (!j.is_object()) throw InputError(file.string() + ": expected a JSON object with a \"technique\" field");
  s.technique = f.string("technique");
  s.dataset = parse_dataset_ref(f, "dataset", s.base_dir());
  if (f.has("labels")) {
    LabelsRef l;
    const auto& v = j.at("labels");
    if (v.is_object() && v.contains("threshold")) {
      const auto& t = v.at("threshold");
      if (!t.is_array() || t.empty()) f.child("labels").fail("threshold", "expected [[lo, hi], ...]");
      for (std::size_t i = 0; i < t.size(); ++i) {
        if (!t[i].is_array() || t[i].size() != 2 || !t[i][0].is_number() || !t[i][1].is_number() ||
            t[i][0].get<double>() > t[i][1].get<double>())
          f.child("labels").fail("threshold[" + std::to_string(i) + "]", "expected [lo, hi] with lo <= hi");
        l.thresholds.push_back({t[i][0].get<double>(), t[i][1].get<double>()});
      }
    } else {
      l.source = parse_dataset_ref(f, "labels", s.base_dir());
    }
    s.labels = l;
  }
  if (f.has("camera")) s.camera = parse_camera(f.child("camera"));
  if (f.has("image")) {
    const auto size = f.numbers("image", 2);
    for (int i = 0; i < 2; ++i)
      if (size[i] < 1 || size[i] > kMaxImageSide || size[i] != double(long(size[i])))
        f.fail("image", "expected [width, height], integers in [1, " + std::to_string(kMaxImageSide) + "]");
    s.width = int(size[0]);
    s.height = int(size[1]);
  }
  // The default reference is the one of the scene's mode (core/registry.h) when the technique is
  // registered in this program; an unregistered technique is reported when a variant is looked up.
  std::string default_reference = "reference";
  if (const TechniqueInfo* t = TechniqueRegistry::find(s.technique)) default_reference = t->mode_of(j, file.string()).reference;
  s.reference = f.string("reference", default_reference);
  if (f.has("budget")) {
    const JsonFields b = f.child("budget");
    for (auto it = b.json().begin(); it != b.json().end(); ++it) b.number(it.key());  // every budget entry is a number
    s.budget = b.json();
  }
  return s;
}

Scene Scene::load(const std::filesystem::path& path) { return parse(read_json_file(path), path); }

}  // namespace fcv
