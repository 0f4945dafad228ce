// fcv list [techniques|variants|datasets|suites] [--json]
#include "apps/fcv/command.h"
#include "core/files.h"
#include "core/registry.h"
#include "datasets/registry.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>

namespace fcv {
namespace {

nlohmann::json list_techniques() {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& t : TechniqueRegistry::all()) {  // registered from each technique's folder
    nlohmann::json variants = nlohmann::json::array();
    for (const auto* v : VariantRegistry::of(t.name)) variants.push_back(v->name);
    if (variants.empty()) continue;  // nothing to run yet
    nlohmann::json j = t.to_json();
    j["variants"] = variants;
    out.push_back(j);
  }
  return out;
}

nlohmann::json list_variants() {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& v : VariantRegistry::all())
    out.push_back({{"technique", v.technique}, {"name", v.name}, {"peer", v.peer}, {"modes", v.modes}, {"description", v.description}});
  return out;
}

std::string dims_of(const Dataset& d) {
  char buf[96];
  if (const auto* v = d.volume()) {
    std::snprintf(buf, sizeof buf, "%dx%dx%d", v->grid.dims[0], v->grid.dims[1], v->grid.dims[2]);
  } else if (const auto* l = d.label_volume()) {
    std::snprintf(buf, sizeof buf, "%dx%dx%d", l->grid.dims[0], l->grid.dims[1], l->grid.dims[2]);
  } else if (const auto* m = d.mesh()) {
    if (m->is_structured())
      std::snprintf(buf, sizeof buf, "%dx%dx%d", m->structured_dims[0], m->structured_dims[1], m->structured_dims[2]);
    else
      std::snprintf(buf, sizeof buf, "%zu points, %zu cells", m->points.size(), m->cell_count());
  } else if (const auto* p = d.picture()) {
    std::snprintf(buf, sizeof buf, "%dx%d", p->image.width, p->image.height);
  } else {
    const auto* t = d.table();
    std::snprintf(buf, sizeof buf, "%zu rows x %zu columns", t->rows(), t->columns.size());
  }
  return buf;
}

std::string value_type_of(const Dataset& d) {
  if (const auto* v = d.volume()) return to_string(v->source_type);
  if (const auto* l = d.label_volume()) return to_string(l->source_type);
  if (const auto* m = d.mesh()) return std::to_string(m->point_data.size()) + " point + " + std::to_string(m->cell_data.size()) + " cell attributes";
  if (d.picture()) return "RGBA float";
  return "mixed columns";
}

std::size_t bytes_of(const Dataset& d) {
  if (const auto* v = d.volume()) return v->bytes();
  if (const auto* l = d.label_volume()) return l->labels.size() * sizeof(std::uint16_t);
  if (const auto* m = d.mesh()) return m->bytes();
  if (const auto* p = d.picture()) return p->image.bytes();
  return d.table()->bytes();
}

nlohmann::json list_datasets() {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& e : dataset_entries()) {
    const Dataset d = load_dataset(e.name);
    nlohmann::json row = {{"name", e.name},        {"kind", e.kind},
                          {"format", e.format},    {"dimensions", dims_of(d)},
                          {"value_type", value_type_of(d)}, {"bytes", bytes_of(d)},
                          {"description", e.description}};
    if (!e.parameters.empty()) row["parameters"] = e.parameters;
    if (!e.file.empty()) row["file"] = (std::filesystem::path("datasets") / e.file).string();
    out.push_back(row);
  }
  return out;
}

nlohmann::json list_suites() {
  nlohmann::json out = nlohmann::json::array();
  const auto dir = fcv_root() / "bench" / "suites";
  std::vector<std::filesystem::path> files;
  if (std::filesystem::is_directory(dir))
    for (const auto& f : std::filesystem::directory_iterator(dir))
      if (f.path().extension() == ".json") files.push_back(f.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    std::string description;
    try {
      const auto j = read_json_file(f);
      description = j.value("description", "");
    } catch (const std::exception&) {
      description = "(unreadable)";
    }
    out.push_back({{"name", f.stem().string()}, {"file", f.string()}, {"description", description}});
  }
  return out;
}

void print_table(const nlohmann::json& rows, const std::vector<std::string>& keys) {
  std::vector<std::size_t> width(keys.size());
  auto cell = [](const nlohmann::json& v) {
    if (v.is_string()) return v.get<std::string>();
    if (v.is_array()) {
      std::string s;
      for (const auto& x : v) s += (s.empty() ? "" : ", ") + (x.is_string() ? x.get<std::string>() : x.dump());
      return s;
    }
    if (v.is_null()) return std::string("-");
    return v.dump();
  };
  for (std::size_t k = 0; k < keys.size(); ++k) {
    width[k] = keys[k].size();
    for (const auto& r : rows) width[k] = std::max(width[k], cell(r.value(keys[k], nlohmann::json())).size());
  }
  auto line = [&](auto get) {
    std::string s;
    for (std::size_t k = 0; k < keys.size(); ++k) {
      std::string c = get(k);
      if (k + 1 < keys.size()) c.resize(width[k] + 2, ' ');
      s += c;
    }
    std::cout << s << "\n";
  };
  line([&](std::size_t k) { return keys[k]; });
  for (const auto& r : rows) line([&](std::size_t k) { return cell(r.value(keys[k], nlohmann::json())); });
}

struct ListOptions {
  std::string what = "techniques";
  bool json = false;
};

CommandRegistrar reg_list(10, [](CLI::App& app) {
  auto opts = std::make_shared<ListOptions>();
  auto* c = app.add_subcommand("list", "list techniques, variants, data sets or suites");
  c->add_option("what", opts->what, "techniques | variants | datasets | suites")
      ->check(CLI::IsMember({"techniques", "variants", "datasets", "suites"}));
  c->add_flag("--json", opts->json, "print JSON instead of a table");
  c->callback([opts] {
    nlohmann::json rows;
    std::vector<std::string> keys;
    if (opts->what == "techniques") {
      rows = list_techniques();
      keys = {"name", "variants", "description"};
    } else if (opts->what == "variants") {
      rows = list_variants();
      keys = {"technique", "name", "peer", "description"};
    } else if (opts->what == "datasets") {
      rows = list_datasets();
      keys = {"name", "kind", "format", "dimensions", "value_type", "bytes", "parameters"};
    } else {
      rows = list_suites();
      keys = {"name", "description"};
    }
    if (opts->json) std::cout << rows.dump(2) << "\n";
    else print_table(rows, keys);
  });
});

}  // namespace
}  // namespace fcv
