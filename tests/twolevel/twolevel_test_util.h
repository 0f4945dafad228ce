// Volumes, label volumes and scenes built in code for the two-level and contour tests.
#pragma once
#include "core/registry.h"
#include "reference/twolevel/ray_caster.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <memory>

namespace fcv::test {

// A volume of dims with unit spacing (or `spacing`) whose voxel (i, j, k) holds f(centred world position).
inline std::shared_ptr<Volume> make_volume(std::array<int, 3> dims, const std::function<double(const Eigen::Vector3d&)>& f,
                                           Eigen::Vector3d spacing = {1, 1, 1}) {
  auto v = std::make_shared<Volume>();
  v->name = "test volume";
  v->grid.dims = dims;
  v->grid.spacing = spacing;
  v->values.resize(v->grid.voxel_count());
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i)
        v->values[v->grid.index(i, j, k)] = float(f(v->grid.index_to_centred(Eigen::Vector3d(i, j, k))));
  v->update_range();
  return v;
}

// A label volume on `grid` whose voxel holds label(centred world position of its centre).
inline LabelVolume make_labels(const Grid& grid, const std::function<std::uint16_t(const Eigen::Vector3d&)>& label) {
  LabelVolume l;
  l.name = "test labels";
  l.grid = grid;
  l.labels.resize(grid.voxel_count());
  for (int k = 0; k < grid.dims[2]; ++k)
    for (int j = 0; j < grid.dims[1]; ++j)
      for (int i = 0; i < grid.dims[0]; ++i)
        l.labels[grid.index(i, j, k)] = label(grid.index_to_centred(Eigen::Vector3d(i, j, k)));
  return l;
}

inline LabelVolume uniform_labels(const Grid& grid, std::uint16_t label = 1) {
  return make_labels(grid, [label](const Eigen::Vector3d&) { return label; });
}

// A scene from technique fields (the data come from code, not from "dataset").
inline Scene inline_scene(nlohmann::json j, const std::string& technique = "twolevel") {
  j["technique"] = technique;
  if (!j.contains("dataset")) j["dataset"] = "in-code";
  return Scene::parse(j, "test-scene.json");
}

inline TwoLevelRayCaster make_caster(const nlohmann::json& fields, std::shared_ptr<const Volume> volume,
                                     LabelVolume labels, LocalMode default_mode = LocalMode::Dvr) {
  const Scene scene = inline_scene(fields, default_mode == LocalMode::Contour ? "contour" : "twolevel");
  return TwoLevelRayCaster(parse_twolevel_scene(scene, default_mode), std::move(volume), std::move(labels),
                           scene.file.string(), 1);
}

inline Ray ray_through(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) { return {origin, dir.normalized()}; }

}  // namespace fcv::test


namespace fcv::test {

// The example scenes of scenes/<folder>/ (source tree), each rendered by the reference at a
// small size: total alpha of each image, keyed by file name.
inline std::vector<std::pair<std::string, double>> render_example_scenes(const std::string& folder, int size = 40) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(FCV_SOURCE_ROOT) / "scenes" / folder))
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  std::vector<std::pair<std::string, double>> out;
  for (const auto& file : files) {
    Scene scene = Scene::load(file);
    scene.width = scene.height = size;
    auto variant = VariantRegistry::find(scene.technique, "reference").create();
    variant->prepare(scene, RenderSettings{2});
    const RenderOutput r = variant->render();
    double alpha = 0;
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) alpha += r.image.rgba(x, y)[3];
    out.push_back({file.filename().string(), alpha});
  }
  return out;
}

}  // namespace fcv::test
