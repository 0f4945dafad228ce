#include "core/registry.h"

#include "core/error.h"

#include <algorithm>

namespace fcv {

const std::vector<TechniqueInfo>& techniques() {
  static const std::vector<TechniqueInfo> list = {
      {"twolevel", "two-level volume rendering of segmented volumes (thesis ch. 2)"},
      {"contour", "non-photorealistic contour rendering (thesis ch. 3)"},
      {"flowfc", "focus+context of 3D flow data: DOI brushing, resampling, isosurfaces, streamlines (thesis ch. 4)"},
      {"parcoords", "parallel coordinates with angular, smooth and composite brushes (thesis ch. 5)"},
      {"sdof", "semantic depth of field (thesis ch. 6)"},
      {"processvis", "process visualization with levels of detail (thesis ch. 7)"},
      {"rbf", "RBF encoding and octree-accelerated reconstruction (VisSym 2004)"},
  };
  return list;
}

bool is_technique(const std::string& name) {
  for (const auto& t : techniques())
    if (t.name == name) return true;
  return false;
}

static std::vector<VariantInfo>& storage() {
  static std::vector<VariantInfo> v;
  return v;
}

void VariantRegistry::add(VariantInfo info) { storage().push_back(std::move(info)); }

const std::vector<VariantInfo>& VariantRegistry::all() {
  auto& v = storage();
  // Stable order regardless of link order: by technique (contract order), reference first, then name.
  auto rank = [](const std::string& t) {
    const auto& ts = techniques();
    for (std::size_t i = 0; i < ts.size(); ++i)
      if (ts[i].name == t) return i;
    return ts.size();
  };
  std::stable_sort(v.begin(), v.end(), [&](const VariantInfo& a, const VariantInfo& b) {
    if (a.technique != b.technique) return rank(a.technique) < rank(b.technique);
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

const VariantInfo& VariantRegistry::find(const std::string& technique, const std::string& name) {
  std::string known;
  for (const auto* v : of(technique)) {
    if (v->name == name) return *v;
    known += (known.empty() ? "" : ", ") + v->name;
  }
  if (!is_technique(technique)) throw InputError("technique: unknown technique '" + technique + "'");
  throw InputError("variant: technique '" + technique + "' has no variant '" + name + "' (known: " +
                   (known.empty() ? "none yet" : known) + ")");
}

}  // namespace fcv
