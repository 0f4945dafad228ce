// Scene files (CONTRACT.md "Scene files"): the fields common to every technique, parsed and
// validated here; technique fields are parsed by each technique from `fields()`.
#pragma once
#include "core/camera.h"
#include "core/json_fields.h"

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fcv {

// A data set reference: a registry name (optionally with parameters, "gaussian-blob:size=64")
// or a file path (absolute, or already resolved against the scene's folder).
struct DatasetRef {
  std::string name;
  std::filesystem::path path;
  bool is_path() const { return !path.empty(); }
  std::string display() const { return is_path() ? path.string() : name; }
};

struct LabelsRef {
  std::optional<DatasetRef> source;                  // {"path": ...} or {"dataset": name} or a name string
  std::vector<std::array<double, 2>> thresholds;     // {"threshold": [[lo, hi], ...]}
};

struct Scene {
  std::filesystem::path file;  // the scene file ("<inline>" for scenes built in code)
  nlohmann::json json;         // the whole document, for technique fields
  std::string technique;
  DatasetRef dataset;
  std::optional<LabelsRef> labels;
  CameraSpec camera;
  int width = 512, height = 512;
  nlohmann::json budget = nlohmann::json::object();
  std::string reference = "reference";  // the variant others are measured against ("input" for RBF encoding scenes)

  JsonFields fields() const { return JsonFields(json, file.string()); }
  std::filesystem::path base_dir() const { return file.has_parent_path() ? file.parent_path() : "."; }

  static Scene load(const std::filesystem::path& path);
  // `file` names the source in errors and anchors relative paths.
  static Scene parse(const nlohmann::json& j, const std::filesystem::path& file);
};

// Parses a dataset reference value: "name" or {"path": "..."} (relative to base) or {"name": ...}.
DatasetRef parse_dataset_ref(const JsonFields& parent, const std::string& key, const std::filesystem::path& base);
// Parses the contract's camera object.
CameraSpec parse_camera(const JsonFields& camera);

// Largest image side accepted anywhere.
constexpr int kMaxImageSide = 16384;

}  // namespace fcv
