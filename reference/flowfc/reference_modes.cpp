#include "reference/flowfc/reference_modes.h"

#include <map>
#include <stdexcept>

namespace fcv::flowfc {

namespace {
std::map<std::string, ModeVariantFactory>& mode_factories() {
  static std::map<std::string, ModeVariantFactory> m;
  return m;
}
}  // namespace

void register_reference_mode(const std::string& mode, ModeVariantFactory factory) {
  if (!mode_factories().emplace(mode, std::move(factory)).second)
    throw std::logic_error("flowfc: a second reference for mode '" + mode + "'");
}

std::unique_ptr<Variant> make_reference_for_mode(const std::string& mode) {
  const auto it = mode_factories().find(mode);
  return it == mode_factories().end() ? nullptr : it->second();
}

}  // namespace fcv::flowfc
