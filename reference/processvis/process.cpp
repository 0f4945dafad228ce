// The process description (JSON) and the process stream (CSV) of processvis (process_model.h;
// scenes/processvis/README.md "Process description" and "Stream"). Every error names the file
// and the field (description) or the line and column (stream).
#include "core/error.h"
#include "core/json_fields.h"
#include "datasets/readers.h"
#include "reference/processvis/lod.h"
#include "reference/processvis/process_model.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace fcv::processvis {

namespace {

struct InstrumentTypeName {
  InstrumentType type;
  const char* name;
};
constexpr InstrumentTypeName kInstrumentTypeNames[] = {
    {InstrumentType::Bar, "bar"},         {InstrumentType::Bars, "bars"},         {InstrumentType::Gauge, "gauge"},
    {InstrumentType::Led, "led"},         {InstrumentType::Numeric, "numeric"},   {InstrumentType::Trace, "trace"},
    {InstrumentType::Icon, "icon"},       {InstrumentType::Text, "text"},         {InstrumentType::MultiBar, "multibar"},
    {InstrumentType::MultiGauge, "multigauge"},
};

// The display scale's default: the admissible range widened by this fraction of its width on each side.
constexpr double kDefaultScaleMargin = 0.25;

// A JSON array of sensor ids as indices; InputError naming the field for an unknown id.
std::vector<int> process_sensor_list(const JsonFields& parent, const std::string& key, const ProcessDescription& d) {
  if (!parent.has(key)) parent.fail(key, "missing required field (a non-empty array of sensor ids)");
  const auto& v = parent.json().at(key);
  if (!v.is_array() || v.empty()) parent.fail(key, "expected a non-empty array of sensor ids");
  std::vector<int> out;
  for (const auto& e : v) {
    if (!e.is_string()) parent.fail(key, "expected sensor ids (strings)");
    const int s = d.sensor_index(e.get<std::string>());
    if (s < 0) parent.fail(key, "no sensor '" + e.get<std::string>() + "'");
    out.push_back(s);
  }
  return out;
}

SensorSpec parse_sensor(const JsonFields& f) {
  f.warn_unknown({"id", "column", "caption", "unit", "range", "scale", "anchor"});
  SensorSpec s;
  s.id = f.string("id");
  if (s.id.empty()) f.fail("id", "expected a non-empty id");
  s.column = f.string("column", s.id);
  s.caption = f.string("caption", s.id);
  s.unit = f.string("unit", "");
  const auto range = f.numbers("range", 2);
  if (range[0] > range[1])
    f.fail("range", "admissible range with min " + std::to_string(range[0]) + " > max " + std::to_string(range[1]));
  s.range_min = range[0];
  s.range_max = range[1];
  const double margin = kDefaultScaleMargin * std::max(range[1] - range[0], 1e-9);
  if (f.has("scale")) {
    const auto scale = f.numbers("scale", 2);
    if (!(scale[0] < scale[1])) f.fail("scale", "expected [min, max] with min < max");
    s.scale_min = scale[0];
    s.scale_max = scale[1];
  } else {
    s.scale_min = range[0] - margin;
    s.scale_max = range[1] + margin;
  }
  if (!f.has("anchor")) f.fail("anchor", "missing required field (a part name or a point [x, y, z])");
  const auto& a = f.json().at("anchor");
  if (a.is_string()) {
    s.anchor_part = a.get<std::string>();
  } else {
    const auto p = f.numbers("anchor", 3);
    s.anchor = {p[0], p[1], p[2]};
  }
  return s;
}

LodLevel parse_lod_node(const JsonFields& f, const SensorGroup& g, const ProcessDescription& d) {
  LodLevel l;
  l.id = f.string("id");
  l.type = instrument_type_from_name(f.choice("instrument", instrument_type_names()));
  l.sensors = f.has("sensors") ? process_sensor_list(f, "sensors", d) : g.sensors;
  const auto size = default_instrument_size(l.type, int(l.sensors.size()));
  if (f.has("size")) {
    const auto s = f.numbers("size", 2);
    if (!(s[0] > 0 && s[1] > 0)) f.fail("size", "expected [width, height] > 0");
    l.width = s[0];
    l.height = s[1];
  } else {
    l.width = size[0];
    l.height = size[1];
  }
  l.min_doi = f.number("min_doi", -1, -1, 1);  // -1: the default threshold, set once the order is known
  const std::string base = f.choice("base", {"decimal", "hex", "binary"}, "decimal");
  l.base = base == "hex" ? NumericBase::Hex : base == "binary" ? NumericBase::Binary : NumericBase::Decimal;
  l.digits = int(f.integer("digits", 1, 0, 6));
  l.history = int(f.integer("history", 0, 0, 64));
  l.trace_seconds = f.number("trace_seconds", 60, 1e-6);
  if (f.has("intervals"))
    for (const auto& i : f.array("intervals")) {
      ValueInterval v{i.number("from"), i.number("to"), i.string("label")};
      if (!(v.from < v.to)) i.fail("to", "expected from < to");
      l.intervals.push_back(v);
    }
  l.caption = f.string("caption", g.caption);
  return l;
}

// The levels of a group's LOD tree in order: from the node that no node names as `coarser` along
// the `coarser` links. A cycle, an unknown link, two starts or an unreached node is an InputError.
std::vector<LodLevel> order_lod_tree(const JsonFields& group, const SensorGroup& g, const ProcessDescription& d) {
  const auto nodes = group.array("lod");
  if (nodes.empty()) group.fail("lod", "expected at least one level");
  std::vector<LodLevel> levels;
  std::map<std::string, int> by_id;
  std::vector<std::string> coarser(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    nodes[i].warn_unknown({"id", "instrument", "sensors", "size", "min_doi", "base", "digits", "history", "trace_seconds",
                           "intervals", "caption", "coarser"});
    levels.push_back(parse_lod_node(nodes[i], g, d));
    if (!by_id.emplace(levels.back().id, int(i)).second) nodes[i].fail("id", "two LOD levels named '" + levels.back().id + "'");
    coarser[i] = nodes[i].string("coarser", "");
  }
  std::set<std::string> named_coarser;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (coarser[i].empty()) continue;
    if (!by_id.count(coarser[i])) nodes[i].fail("coarser", "no LOD level '" + coarser[i] + "' in this group");
    named_coarser.insert(coarser[i]);
  }
  int start = -1;
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (!named_coarser.count(levels[i].id)) {
      if (start >= 0) group.fail("lod", "two most detailed levels ('" + levels[std::size_t(start)].id + "', '" + levels[i].id +
                                            "'): every level but one must be some level's 'coarser'");
      start = int(i);
    }
  std::vector<LodLevel> ordered;
  std::vector<bool> visited(nodes.size(), false);
  std::string path;
  for (int i = start < 0 ? 0 : start; i >= 0;) {
    path += (path.empty() ? "" : " -> ") + levels[std::size_t(i)].id;
    if (visited[std::size_t(i)]) group.fail("lod", "the LOD tree has a cycle: " + path);
    visited[std::size_t(i)] = true;
    ordered.push_back(levels[std::size_t(i)]);
    i = coarser[std::size_t(i)].empty() ? -1 : by_id.at(coarser[std::size_t(i)]);
  }
  if (start < 0) group.fail("lod", "the LOD tree has a cycle: " + path);
  if (ordered.size() != nodes.size()) group.fail("lod", "levels not reached from '" + ordered.front().id + "' along 'coarser'");
  for (std::size_t i = 0; i < ordered.size(); ++i)
    if (ordered[i].min_doi < 0) ordered[i].min_doi = default_min_doi(int(i), int(ordered.size()));
  return ordered;
}

}  // namespace

const char* to_string(InstrumentType type) {
  for (const auto& t : kInstrumentTypeNames)
    if (t.type == type) return t.name;
  return "?";
}

const std::vector<std::string>& instrument_type_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& t : kInstrumentTypeNames) v.push_back(t.name);
    return v;
  }();
  return names;
}

InstrumentType instrument_type_from_name(const std::string& name) {
  for (const auto& t : kInstrumentTypeNames)
    if (name == t.name) return t.type;
  throw InputError("unknown instrument type '" + name + "'");
}

int ProcessDescription::sensor_index(const std::string& id) const {
  for (std::size_t i = 0; i < sensors.size(); ++i)
    if (sensors[i].id == id) return int(i);
  return -1;
}

std::size_t ProcessStream::sample_at(double t) const {
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  return it == times.begin() ? 0 : std::size_t(it - times.begin()) - 1;
}

std::array<double, 2> default_instrument_size(InstrumentType type, int sensors) {
  const double n = std::max(sensors, 1);
  switch (type) {
    case InstrumentType::Bar: return {56, 120};
    case InstrumentType::Bars: return {40 * n + 16, 120};
    case InstrumentType::Gauge: return {110, 110};
    case InstrumentType::Led: return {22, 22};
    case InstrumentType::Numeric: return {84, 32};
    case InstrumentType::Trace: return {200, 100};
    case InstrumentType::Icon: return {40, 40};
    case InstrumentType::Text: return {96, 40};
    case InstrumentType::MultiBar: return {24 * n + 72, 120};
    case InstrumentType::MultiGauge: return {150, 150};
  }
  return {64, 64};
}

std::vector<LodLevel> standard_lod_tree(const std::vector<int>& sensors, InstrumentType detailed) {
  std::vector<InstrumentType> types = {detailed};
  if (sensors.size() > 1 && detailed != InstrumentType::MultiBar) types.push_back(InstrumentType::MultiBar);
  types.push_back(InstrumentType::Numeric);
  types.push_back(InstrumentType::Led);
  std::vector<LodLevel> levels;
  for (std::size_t i = 0; i < types.size(); ++i) {
    LodLevel l;
    l.type = types[i];
    l.id = to_string(types[i]);
    l.sensors = sensors;
    const auto size = default_instrument_size(l.type, int(sensors.size()));
    l.width = size[0];
    l.height = size[1];
    l.min_doi = default_min_doi(int(i), int(types.size()));
    l.history = i == 0 ? kDefaultHistory : 0;
    levels.push_back(l);
  }
  return levels;
}

ProcessDescription parse_process_description(const nlohmann::json& doc, const std::string& file) {
  const JsonFields f(doc, file);
  f.warn_unknown({"sensors", "groups", "time_column"});
  ProcessDescription d;
  d.file = file;
  d.time_column = f.string("time_column", "time");
  for (const auto& s : f.array("sensors")) {
    d.sensors.push_back(parse_sensor(s));
    if (d.sensor_index(d.sensors.back().id) != int(d.sensors.size()) - 1) s.fail("id", "two sensors named '" + d.sensors.back().id + "'");
  }
  if (d.sensors.empty()) f.fail("sensors", "expected at least one sensor");
  std::vector<bool> grouped(d.sensors.size(), false);
  if (f.has("groups"))
    for (const auto& gf : f.array("groups")) {
      gf.warn_unknown({"id", "caption", "sensors", "lod"});
      SensorGroup g;
      g.id = gf.string("id");
      g.caption = gf.string("caption", g.id);
      g.sensors = process_sensor_list(gf, "sensors", d);
      for (const auto& other : d.groups)
        if (other.id == g.id) gf.fail("id", "two groups named '" + g.id + "'");
      g.levels = gf.has("lod") ? order_lod_tree(gf, g, d) : standard_lod_tree(g.sensors, InstrumentType::MultiBar);
      for (int s : g.sensors) grouped[std::size_t(s)] = true;
      d.groups.push_back(std::move(g));
    }
  for (std::size_t s = 0; s < d.sensors.size(); ++s)
    if (!grouped[s]) {
      SensorGroup g;
      g.id = d.sensors[s].id;
      g.caption = d.sensors[s].caption;
      g.sensors = {int(s)};
      g.levels = standard_lod_tree(g.sensors, InstrumentType::Bar);
      for (const auto& other : d.groups)
        if (other.id == g.id) f.fail("groups", "a group is named like the ungrouped sensor '" + g.id + "'");
      d.groups.push_back(std::move(g));
    }
  return d;
}

ProcessDescription read_process_description(const std::filesystem::path& path) {
  return parse_process_description(read_json_file(path), path.string());
}

ProcessStream read_process_stream(const std::filesystem::path& path, const ProcessDescription& d) {
  const std::string where = path.string();
  // First the columns (a sensor without a column names the sensor), then the values as numbers
  // (read_csv names the line, column and value that does not parse).
  const Table header = read_csv(path);
  std::vector<std::string> numeric = {d.time_column};
  if (!header.find(d.time_column)) fail_input(where, "line 1: no time column '" + d.time_column + "'");
  for (std::size_t s = 0; s < d.sensors.size(); ++s) {
    if (!header.find(d.sensors[s].column))
      fail_input(where, "line 1: no column '" + d.sensors[s].column + "' for sensor '" + d.sensors[s].id + "' (" + d.file +
                            ": sensors[" + std::to_string(s) + "].column)");
    numeric.push_back(d.sensors[s].column);
  }
  const Table t = read_csv(path, numeric);
  if (t.rows() == 0) fail_input(where, "the stream has no samples");
  // Data row r is on line r + 2 (line 1 is the header).
  constexpr std::size_t kFirstDataLine = 2;
  ProcessStream stream;
  stream.file = where;
  stream.times = t.find(d.time_column)->values;
  for (std::size_t r = 1; r < stream.times.size(); ++r)
    if (stream.times[r] < stream.times[r - 1])
      fail_input(where, "line " + std::to_string(r + kFirstDataLine) + ": " + d.time_column + ": timestamp " +
                            std::to_string(stream.times[r]) + " goes backwards (previous " + std::to_string(stream.times[r - 1]) + ")");
  for (const auto& s : d.sensors) stream.values.push_back(t.find(s.column)->values);
  return stream;
}

}  // namespace fcv::processvis
