// Shared by the SDOF applications (applications.h): a scene field naming an input file,
// resolved against the scene's folder, and checked to exist (InputError naming the scene file
// and field otherwise).
#pragma once
#include "core/scene.h"

#include <filesystem>
#include <string>

namespace fcv::sdof {

inline std::filesystem::path input_file(const Scene& scene, const JsonFields& fields, const std::string& key) {
  std::filesystem::path p = fields.string(key);
  if (p.empty()) fields.fail(key, "expected a file name");
  if (!p.is_absolute()) p = scene.base_dir() / p;
  if (!std::filesystem::is_regular_file(p)) fields.fail(key, "file not found: " + p.string());
  return p;
}

}  // namespace fcv::sdof
