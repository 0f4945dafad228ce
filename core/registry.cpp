#include "core/registry.h"

#include "core/error.h"
#include "core/json_fields.h"

#include <algorithm>

namespace fcv {

namespace {

// CONTRACT.md "Technique names", in order: listings sort by it, other names follow by name.
std::size_t contract_rank(const std::string& technique) {
  static const std::vector<std::string> order = {"twolevel", "contour", "flowfc", "parcoords", "sdof", "processvis", "rbf"};
  const auto it = std::find(order.begin(), order.end(), technique);
  return std::size_t(it - order.begin());
}

bool technique_before(const std::string& a, const std::string& b) {
  const std::size_t ra = contract_rank(a), rb = contract_rank(b);
  return ra != rb ? ra < rb : a < b;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

std::vector<TechniqueInfo>& technique_storage() {
  static std::vector<TechniqueInfo> v;
  return v;
}

std::vector<VariantInfo>& variant_storage() {
  static std::vector<VariantInfo> v;
  return v;
}

}  // namespace

// ---- techniques

const ModeInfo* TechniqueInfo::mode(const std::string& name) const {
  for (const auto& m : modes)
    if (m.name == name) return &m;
  return nullptr;
}

const ModeInfo& TechniqueInfo::mode_of(const nlohmann::json& scene, const std::string& file) const {
  if (modes.empty()) throw std::logic_error("technique '" + name + "' registers no mode");
  if (!scene.is_object() || !scene.contains("mode")) return modes.front();
  const auto& m = scene.at("mode");
  std::vector<std::string> names;
  for (const auto& x : modes) names.push_back(x.name);
  if (!m.is_string()) fail_input(file + ": mode", "expected one of " + join(names) + " (a string)");
  if (const ModeInfo* found = mode(m.get<std::string>())) return *found;
  fail_input(file + ": mode", "technique '" + name + "' has no mode '" + m.get<std::string>() + "' (expected one of " +
                                  join(names) + ")");
}

nlohmann::json TechniqueInfo::to_json() const {
  nlohmann::json ms = nlohmann::json::array();
  for (const auto& m : modes) ms.push_back({{"name", m.name}, {"outputs", m.outputs}, {"reference", m.reference}});
  return {{"name", name},
          {"description", description},
          {"chapter", chapter},
          {"modes", ms},
          {"report_counters", report_counters},
          {"section", report_section.empty() ? name : report_section}};
}

void TechniqueRegistry::add(TechniqueInfo info) {
  auto& v = technique_storage();
  for (const auto& t : v)
    if (t.name == info.name) throw std::logic_error("technique '" + info.name + "' registered twice");
  v.push_back(std::move(info));
}

const std::vector<TechniqueInfo>& TechniqueRegistry::all() {
  auto& v = technique_storage();
  std::stable_sort(v.begin(), v.end(), [](const TechniqueInfo& a, const TechniqueInfo& b) { return technique_before(a.name, b.name); });
  return v;
}

const TechniqueInfo* TechniqueRegistry::find(const std::string& name) {
  for (const auto& t : all())
    if (t.name == name) return &t;
  return nullptr;
}

const TechniqueInfo& TechniqueRegistry::get(const std::string& name) {
  if (const TechniqueInfo* t = find(name)) return *t;
  std::vector<std::string> names;
  for (const auto& t : all()) names.push_back(t.name);
  throw InputError("technique: unknown technique '" + name + "' (implemented: " + join(names) + ")");
}

// ---- variants

bool VariantInfo::accepts(const std::string& mode) const {
  return modes.empty() || std::find(modes.begin(), modes.end(), mode) != modes.end();
}

void VariantRegistry::add(VariantInfo info) { variant_storage().push_back(std::move(info)); }

const std::vector<VariantInfo>& VariantRegistry::all() {
  auto& v = variant_storage();
  // Stable order regardless of link order: by technique (contract order), reference first, then name.
  std::stable_sort(v.begin(), v.end(), [&](const VariantInfo& a, const VariantInfo& b) {
    if (a.technique != b.technique) return technique_before(a.technique, b.technique);
    if ((a.name == "reference") != (b.name == "reference")) return a.name == "reference";
    return a.name < b.name;
  });
  return v;
}

std::vector<const VariantInfo*> VariantRegistry::of(const std::string& technique) {
  std::vector<const VariantInfo*> out;
  for (const auto& v : all())
    if (v.technique == technique) out.push_back(&v);
  return out;
}

std::vector<const VariantInfo*> VariantRegistry::of(const std::string& technique, const std::string& mode) {
  std::vector<const VariantInfo*> out;
  for (const auto* v : of(technique))
    if (v->accepts(mode)) out.push_back(v);
  return out;
}

const VariantInfo& VariantRegistry::find(const std::string& technique, const std::string& name) {
  std::vector<std::string> known;
  for (const auto* v : of(technique)) {
    if (v->name == name) return *v;
    known.push_back(v->name);
  }
  TechniqueRegistry::get(technique);  // unknown technique: says so
  throw InputError("variant: technique '" + technique + "' has no variant '" + name + "' (known: " +
                   (known.empty() ? std::string("none yet") : join(known)) + ")");
}

}  // namespace fcv
