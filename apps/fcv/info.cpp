// fcv info NAME|PATH [--json]: what the reader saw in a data set: kind, format, dimensions,
// spacing, origin, value type and range; label histograms; mesh attributes with their
// components and ranges; table columns with their types and ranges.
#include "apps/fcv/command.h"
#include "core/files.h"
#include "datasets/registry.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <set>

namespace fcv {
namespace {

using nlohmann::json;

json vec3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json grid_json(const Grid& g) {
  return {{"dimensions", g.dims}, {"spacing", vec3(g.spacing)}, {"origin", vec3(g.origin)}, {"voxels", g.voxel_count()}};
}

json attribute_json(const Attribute& a) {
  json ranges = json::array();
  for (int c = 0; c < a.components; ++c) {
    const auto r = a.range(c);
    ranges.push_back({r[0], r[1]});
  }
  json out = {{"name", a.name}, {"components", a.components}, {"tuples", a.tuples()}, {"range", ranges}};
  if (a.components > 1) {
    const auto m = a.range(-1);
    out["magnitude_range"] = {m[0], m[1]};
  }
  return out;
}

json column_json(const Column& c) {
  json out = {{"name", c.name}, {"type", c.numeric ? "numeric" : "text"}};
  if (c.numeric) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    std::size_t missing = 0;
    for (double v : c.values) {
      if (std::isnan(v)) {
        ++missing;
        continue;
      }
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    out["range"] = missing == c.values.size() ? json(nullptr) : json::array({lo, hi});
    out["missing"] = missing;
  } else {
    std::set<std::string> distinct(c.text.begin(), c.text.end());
    out["distinct"] = distinct.size();
    if (distinct.size() <= 10) out["values"] = distinct;
  }
  return out;
}

json describe(const Dataset& d) {
  json out = {{"name", d.name}, {"kind", d.kind()}, {"format", d.format}, {"source", d.source}};
  if (const auto* v = d.volume()) {
    out.update(grid_json(v->grid));
    out["value_type"] = to_string(v->source_type);
    out["range"] = v->range;
    out["bytes"] = v->bytes();
  } else if (const auto* l = d.label_volume()) {
    out.update(grid_json(l->grid));
    out["value_type"] = to_string(l->source_type);
    json histogram = json::array();
    for (const auto& [label, count] : l->histogram()) histogram.push_back({{"label", label}, {"voxels", count}});
    out["labels"] = histogram;
    out["bytes"] = l->labels.size() * sizeof(std::uint16_t);
  } else if (const auto* m = d.mesh()) {
    if (m->is_structured()) out["dimensions"] = m->structured_dims;
    out["points"] = m->points.size();
    out["cells"] = m->cell_count();
    std::map<std::string, std::size_t> types;
    if (m->is_structured()) types["hexahedron"] = m->cell_count();
    for (auto t : m->cell_types) ++types[to_string(t)];
    out["cell_types"] = types;
    const auto b = m->bounds();
    out["bounds"] = {vec3(b[0]), vec3(b[1])};
    json pd = json::array(), cd = json::array();
    for (const auto& a : m->point_data) pd.push_back(attribute_json(a));
    for (const auto& a : m->cell_data) cd.push_back(attribute_json(a));
    out["point_attributes"] = pd;
    out["cell_attributes"] = cd;
    out["bytes"] = m->bytes();
  } else if (const auto* p = d.picture()) {
    out["dims"] = {p->image.width, p->image.height};
    out["channels"] = "RGBA float, premultiplied";
    out["bytes"] = p->image.bytes();
  } else if (const auto* t = d.table()) {
    out["rows"] = t->rows();
    json columns = json::array();
    for (const auto& c : t->columns) columns.push_back(column_json(c));
    out["columns"] = columns;
    out["bytes"] = t->bytes();
  }
  return out;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string triple(const json& a) {
  std::string s;
  for (const auto& x : a) s += (s.empty() ? "" : " x ") + (x.is_number_integer() ? std::to_string(x.get<long long>()) : num(x.get<double>()));
  return s;
}

std::string range_text(const json& r) { return r.is_null() ? "-" : num(r[0].get<double>()) + " .. " + num(r[1].get<double>()); }

void print_text(const json& j) {
  auto line = [](const std::string& key, const std::string& value) {
    std::string k = key + ":";
    k.resize(std::max<std::size_t>(k.size() + 1, 14), ' ');
    std::cout << k << value << "\n";
  };
  line("name", j["name"]);
  line("kind", j["kind"]);
  line("format", j["format"]);
  line("source", j["source"]);
  if (j.contains("dimensions")) line("dimensions", triple(j["dimensions"]));
  if (j.contains("spacing")) line("spacing", triple(j["spacing"]));
  if (j.contains("origin")) line("origin", triple(j["origin"]));
  if (j.contains("value_type")) line("value type", j["value_type"]);
  if (j.contains("range")) line("range", range_text(j["range"]));
  if (j.contains("labels")) {
    line("labels", std::to_string(j["labels"].size()) + " distinct");
    for (const auto& l : j["labels"]) std::cout << "  " << l["label"] << ": " << l["voxels"] << " voxels\n";
  }
  if (j.contains("points")) {
    line("points", std::to_string(j["points"].get<std::size_t>()));
    std::string types;
    for (const auto& [t, n] : j["cell_types"].items()) types += (types.empty() ? "" : ", ") + t + ": " + std::to_string(n.get<std::size_t>());
    line("cells", std::to_string(j["cells"].get<std::size_t>()) + (types.empty() ? "" : " (" + types + ")"));
    line("bounds", "[" + triple(j["bounds"][0]) + "] .. [" + triple(j["bounds"][1]) + "]");
    for (const char* which : {"point_attributes", "cell_attributes"}) {
      if (j[which].empty()) continue;
      line(std::string(which) == "point_attributes" ? "point data" : "cell data", std::to_string(j[which].size()) + " attributes");
      for (const auto& a : j[which]) {
        std::string s = "  " + a["name"].get<std::string>() + " (" + std::to_string(a["components"].get<int>()) + " component" +
                        (a["components"].get<int>() > 1 ? "s" : "") + "): ";
        for (std::size_t c = 0; c < a["range"].size(); ++c) s += (c ? ", " : "") + range_text(a["range"][c]);
        if (a.contains("magnitude_range")) s += "; magnitude " + range_text(a["magnitude_range"]);
        std::cout << s << "\n";
      }
    }
  }
  if (j.contains("rows")) {
    line("rows", std::to_string(j["rows"].get<std::size_t>()));
    line("columns", std::to_string(j["columns"].size()));
    for (const auto& c : j["columns"]) {
      std::string s = "  " + c["name"].get<std::string>() + " (" + c["type"].get<std::string>() + "): ";
      if (c["type"] == "numeric") {
        s += range_text(c["range"]);
        if (c["missing"].get<std::size_t>()) s += ", " + std::to_string(c["missing"].get<std::size_t>()) + " missing";
      } else {
        s += std::to_string(c["distinct"].get<std::size_t>()) + " distinct values";
      }
      std::cout << s << "\n";
    }
  }
  line("memory", human_bytes(j["bytes"].get<double>()));
}

struct InfoOptions {
  std::string dataset;
  bool json = false;
};

CommandRegistrar reg_info(20, [](CLI::App& app) {
  auto opts = std::make_shared<InfoOptions>();
  auto* c = app.add_subcommand("info", "describe a data set (a name from 'fcv list datasets', or a file) as the reader saw it");
  c->add_option("dataset", opts->dataset, "data set name (with parameters, e.g. gaussian-blob:size=32) or file path")->required();
  c->add_flag("--json", opts->json, "print JSON instead of text");
  c->callback([opts] {
    const json j = describe(load_dataset(opts->dataset));
    if (opts->json) std::cout << j.dump(2) << "\n";
    else print_text(j);
  });
});

}  // namespace
}  // namespace fcv
