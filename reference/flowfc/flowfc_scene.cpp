// A flowfc scene (flowfc_scene.h; scenes/flowfc/README.md documents every field): the mesh with
// its derived attributes, the cells' attribute table, the brushes over it and the resampling
// settings; and the DOI per cell by the brush language's two evaluators (core/brush.h).
#include "reference/flowfc/flowfc_scene.h"

#include "core/attribute_table.h"
#include "core/error.h"
#include "core/registry.h"
#include "datasets/flow_fields.h"
#include "datasets/registry.h"
#include "reference/flowfc/derived.h"
#include "reference/flowfc/resample.h"

namespace fcv::flowfc {

namespace scene_detail {

std::vector<std::string> string_list(const JsonFields& f, const std::string& key) {
  const nlohmann::json& j = f.json().at(key);
  if (!j.is_array()) f.fail(key, "expected an array of names");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_string() || j[i].get<std::string>().empty())
      f.fail(key + "[" + std::to_string(i) + "]", "expected a non-empty name");
    out.push_back(j[i].get<std::string>());
  }
  return out;
}

}  // namespace scene_detail

using namespace scene_detail;

FlowScene load_flow_scene(const Scene& scene) {
  const JsonFields f = scene.fields();
  f.warn_unknown({"technique", "dataset", "mode", "image", "camera", "budget", "reference", "labels", "derived", "grid", "lookup",
                  "brushes", "doi", "scatterplot", "allow_fallback",
                  "streamlines", "mappings", "render"});
  FlowScene s;
  s.file = scene.file.string();
  s.mode = TechniqueRegistry::get("flowfc").mode_of(scene.json, s.file).name;

  const std::shared_ptr<const Dataset> ds = load_dataset_cached(scene.dataset);
  if (!ds->mesh())
    fail_input(s.file + ": dataset", "'" + scene.dataset.display() + "' is a " + ds->kind() +
                                         ", flowfc needs a mesh (unstructured or curvilinear)");
  const std::string dataset_where = s.file + ": dataset '" + scene.dataset.display() + "'";
  ds->mesh()->validate(dataset_where);
  if (ds->format == "procedural" && ds->name.rfind("flow:", 0) == 0)
    if (const auto field = flow::flow_field_of_parameters(ds->source)) s.analytic_field = flow::to_string(*field);

  std::vector<std::string> derived;
  if (f.has("derived")) derived = string_list(f, "derived");
  if (derived.empty()) {
    s.mesh = std::shared_ptr<const Mesh>(ds, ds->mesh());
  } else {
    auto mesh = std::make_shared<Mesh>(*ds->mesh());
    add_derived_attributes(*mesh, derived, s.file + ": derived", 0);
    s.mesh = std::move(mesh);
  }
  s.cells = std::make_shared<const Table>(attribute_table(*s.mesh, AttributeSite::Cells));
  s.view = default_axis_view(*s.cells);

  const std::string doi = f.has("doi") ? f.string("doi") : "";
  if (f.has("brushes")) {
    const nlohmann::json& b = f.json().at("brushes");
    if (b.is_string()) {
      std::filesystem::path p = b.get<std::string>();
      if (p.is_relative()) p = scene.base_dir() / p;
      if (!std::filesystem::exists(p)) f.fail("brushes", "no brush file '" + p.string() + "'");
      s.brushes = load_brushes(p, *s.cells, s.view, doi);
    } else if (b.is_object()) {
      s.brushes = parse_brushes(b, s.file + ": brushes", *s.cells, s.view, doi);
    } else {
      f.fail("brushes", "expected a brush file's path or an inline {\"brushes\": [...]} document");
    }
  }

  s.longest_side = int(f.integer("grid", kDefaultLongestSide, 1, kMaxLongestSide));
  if (f.has("lookup")) {
    s.lookup = string_list(f, "lookup");
    for (std::size_t i = 0; i < s.lookup.size(); ++i)
      if (!s.mesh->find_point_attribute(s.lookup[i]) && !s.mesh->find_cell_attribute(s.lookup[i]))
        f.fail("lookup[" + std::to_string(i) + "]", "the mesh has no point or cell attribute '" + s.lookup[i] + "'");
  } else {  // every attribute
    for (const auto& a : s.mesh->point_data) s.lookup.push_back(a.name);
    for (const auto& a : s.mesh->cell_data) s.lookup.push_back(a.name);
  }
  if (s.mode != "brush" && s.mode != "scatterplot") {  // every mode that resamples to the grid
    grid_over(*s.mesh, s.longest_side, s.file);  // a bad grid fails here, before any work
    s.lookup_cells = cell_arrays(*s.mesh, s.lookup, 0, s.file);
  }
  return s;
}

std::vector<double> doi_per_cell_reference(const FlowScene& scene) {
  const std::size_t rows = scene.cells->rows();
  if (!scene.brushes) return std::vector<double>(rows, 1.0);
  std::vector<double> doi(rows);
  for (std::size_t r = 0; r < rows; ++r) doi[r] = brush_doi_of_row(*scene.brushes, scene.brushes->result, *scene.cells, scene.view, r);
  return doi;
}

std::vector<double> doi_per_cell_blocked(const FlowScene& scene, int threads) {
  if (!scene.brushes) return std::vector<double>(scene.cells->rows(), 1.0);
  return brush_doi(*scene.brushes, *scene.cells, scene.view, threads);
}

}  // namespace fcv::flowfc
