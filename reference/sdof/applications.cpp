// The registry of SDOF applications (applications.h).
#include "reference/sdof/applications.h"

#include "core/error.h"

#include <map>

namespace fcv::sdof {

namespace {
std::map<std::string, ApplicationBuilder>& application_registry() {
  static std::map<std::string, ApplicationBuilder> registry;
  return registry;
}
}  // namespace

void register_application(const std::string& name, ApplicationBuilder builder) { application_registry()[name] = std::move(builder); }

std::vector<std::string> application_names() {
  std::vector<std::string> names;
  for (const auto& [name, builder] : application_registry()) names.push_back(name);
  return names;
}

Frame build_application(const Scene& scene, int threads) {
  const auto& registry = application_registry();
  const std::string name = scene.fields().choice("application", application_names());
  return registry.at(name)(scene, threads);
}

}  // namespace fcv::sdof
