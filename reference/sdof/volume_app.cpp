// The "volume" application (applications.h; thesis §6.4.3 and Fig. 6.6: SDOF in a 3D scene,
// each object blurred by the adaptive camera): the objects of a two-level volume rendering
// scene (reference/twolevel, TECHNIQUES.md §1), each rendered alone by fcv's own reference ray
// caster (a twolevel scene whose "objects" list holds just that object, so the other objects
// are empty space) into its own layer, cropped to the pixels it covers. Each object's depth is
// the distance from the eye to the centroid of its labelled voxels (the adaptive camera focuses
// per object, cameras.h). Fields:
//   "twolevel": file                a twolevel scene (its data set, labels, objects, camera,
//                                   clipping planes, lighting), relative to this scene's folder
//   "camera": {...}                 optional: replaces the twolevel scene's camera
//   "relevance": {"<label or object name>": r, ...}   r per object; "default_relevance" (0) for the others
// The frame's size is this scene's "image". Objects are listed far to near (decreasing depth):
// the composition (sdof_frame.h) draws ties in blur in that order, back to front. Occlusion
// between objects is that of the layers' order, not per pixel: an object rendered alone shows
// its parts hidden behind other objects (the layered model of §6.4.2).
#include "core/camera.h"
#include "core/error.h"
#include "datasets/registry.h"
#include "reference/sdof/app_inputs.h"
#include "reference/sdof/applications.h"
#include "reference/twolevel/ray_caster.h"
#include "reference/twolevel/twolevel_scene.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace fcv::sdof {

namespace volume_detail {

using nlohmann::json;

// Centroids (centred world frame) of every label's voxels.
std::map<std::uint16_t, Eigen::Vector3d> label_centroids(const LabelVolume& labels) {
  std::map<std::uint16_t, std::pair<Eigen::Vector3d, double>> sums;
  const Grid& g = labels.grid;
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i) {
        auto& s = sums[labels.at(i, j, k)];
        if (s.second == 0) s.first.setZero();
        s.first += Eigen::Vector3d(i, j, k);
        s.second += 1;
      }
  std::map<std::uint16_t, Eigen::Vector3d> out;
  for (const auto& [label, s] : sums) out[label] = g.index_to_centred(s.first / s.second);
  return out;
}

// The layer of a rendered image: the bounding box of its non-transparent pixels.
Object cropped_object(const std::string& name, const Image& image) {
  int x0 = image.width, y0 = image.height, x1 = -1, y1 = -1;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (image.at(x, y)[3] > 0) x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
  Object o;
  o.name = name;
  if (x1 < 0) return o;  // nothing visible: an empty layer
  o.x0 = x0;
  o.y0 = y0;
  o.layer = Image(x1 - x0 + 1, y1 - y0 + 1);
  for (int y = y0; y <= y1; ++y) std::copy_n(image.at(x0, y), 4 * std::size_t(x1 - x0 + 1), o.layer.at(0, y - y0));
  return o;
}

Frame build_volume(const Scene& scene, int threads) {
  const JsonFields f = scene.fields();
  const std::filesystem::path twolevel_file = input_file(scene, f, "twolevel");
  json doc = read_json_file(twolevel_file);
  if (!doc.is_object() || !doc.contains("objects") || !doc["objects"].is_array() || doc["objects"].empty())
    f.fail("twolevel", twolevel_file.string() + ": expected a twolevel scene with an \"objects\" list");
  doc["image"] = {scene.width, scene.height};
  if (f.has("camera")) doc["camera"] = scene.json.at("camera");
  // the whole scene, parsed once: the objects' styles with their default colours (a palette
  // by list position, which a one-object list would change), the data and the camera
  const Scene whole = Scene::parse(doc, twolevel_file);
  const TwoLevelScene parsed = parse_twolevel_scene(whole, LocalMode::Dvr);
  const auto dataset = load_dataset_cached(whole.dataset);
  const Volume* volume = dataset->volume();
  if (!volume) fail_input(twolevel_file.string() + ": dataset", "expected a scalar volume, got a " + std::string(dataset->kind()));
  const std::shared_ptr<const Volume> shared_volume(dataset, volume);
  const LabelVolume labels = scene_labels(whole, *volume);
  const auto centroids = label_centroids(labels);
  const Camera camera(whole.camera, volume->grid.bounding_radius(), scene.width, scene.height);

  std::map<std::string, double> relevance;  // by label number or object name
  if (f.has("relevance")) {
    const JsonFields r = f.child("relevance");
    for (const auto& [key, value] : r.json().items()) {
      bool known = false;
      for (std::size_t i = 0; i < parsed.object_count; ++i)
        known |= key == std::to_string(parsed.styles[i].label) || key == parsed.styles[i].name;
      if (!known) r.fail(key, "no object with that label or name in " + twolevel_file.string());
      relevance[key] = r.number(key, std::nullopt, 0.0, 1.0);
    }
  }
  const double default_relevance = f.number("default_relevance", 0.0, 0.0, 1.0);

  Frame frame;
  frame.width = scene.width;
  frame.height = scene.height;
  for (std::size_t i = 0; i < parsed.object_count; ++i) {
    const ObjectStyle& style = parsed.styles[i];
    if (!style.visible) continue;
    const auto centroid = centroids.find(style.label);
    if (centroid == centroids.end()) continue;  // the label does not occur (the twolevel scene warns)
    json one = doc;
    json object = doc["objects"][i];
    if (!object.contains("color")) object["color"] = {style.colour.x(), style.colour.y(), style.colour.z()};
    one["objects"] = json::array({object});
    const Scene alone = Scene::parse(one, twolevel_file);
    TwoLevelRayCaster caster(parse_twolevel_scene(alone, LocalMode::Dvr), shared_volume, labels, twolevel_file.string(), threads);
    Object o = cropped_object(style.name, caster.render(camera, threads));
    const std::string label_key = std::to_string(style.label);
    o.relevance = relevance.count(label_key) ? relevance[label_key] : relevance.count(style.name) ? relevance[style.name] : default_relevance;
    o.depth = (centroid->second - camera.eye()).norm();
    frame.objects.push_back(std::move(o));
  }
  if (frame.objects.empty()) f.fail("twolevel", twolevel_file.string() + ": no visible object has voxels");
  std::stable_sort(frame.objects.begin(), frame.objects.end(), [](const Object& a, const Object& b) { return a.depth > b.depth; });
  return frame;
}

}  // namespace volume_detail

FCV_SDOF_APPLICATION(volume, "volume", volume_detail::build_volume);

}  // namespace fcv::sdof
