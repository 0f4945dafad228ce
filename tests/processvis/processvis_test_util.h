// Shared by the processvis scene tests (process, LOD, anchoring, frame): inline scenes on the
// procedural plant with the procedural process, and temporary description / stream files.
#pragma once
#include "core/error.h"
#include "core/scene.h"
#include "reference/processvis/process_model.h"
#include "reference/processvis/processvis_scene.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

namespace fcv::test {

// 640x360 view of the plant; `sensors` procedural sensors in groups of 4, an alarm on sensor 1
// over [30, 90) s.
inline nlohmann::json pv_procedural_scene(int sensors = 16, double time = 10) {
  return {{"technique", "processvis"},
          {"dataset", "plant"},
          {"image", {640, 360}},
          {"camera", {{"azimuth", 30}, {"elevation", 25}}},
          {"process",
           {{"procedural",
             {{"sensors", sensors}, {"group_size", 4}, {"seed", 5}, {"duration", 120},
              {"events", nlohmann::json::array({{{"type", "alarm"}, {"sensor", 1}, {"start", 30}, {"end", 90}}})}}}}},
          {"time", time}};
}

inline std::shared_ptr<const processvis::ProcessScene> pv_load(const nlohmann::json& j, const std::string& file = "pv-test.json") {
  return processvis::load_process_scene(Scene::parse(j, file));
}

// A folder under the system's temporary folder for one test's files.
inline std::filesystem::path pv_temp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("fcv_processvis_" + name);
  std::filesystem::create_directories(d);
  return d;
}

inline void pv_write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

}  // namespace fcv::test
