#include "bench/runner/suite.h"

#include "bench/runner/error_metrics.h"
#include "core/error.h"
#include "core/files.h"
#include "core/registry.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace fcv {

std::filesystem::path find_suite_file(const std::string& name_or_path) {
  namespace fs = std::filesystem;
  const fs::path as_path(name_or_path);
  if (fs::is_regular_file(as_path)) return as_path;
  const fs::path named = fcv_root() / "bench" / "suites" / (name_or_path + ".json");
  if (as_path.extension() != ".json" && fs::is_regular_file(named)) return named;
  fail_input(name_or_path, "no such suite: expected a name in " + (fcv_root() / "bench" / "suites").string() +
                               " (fcv list suites) or a suite file");
}

void set_json_path(nlohmann::json& doc, const std::string& path, const nlohmann::json& value) {
  nlohmann::json* node = &doc;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (key.empty()) throw InputError("field path '" + path + "': empty component");
    // A numeric component indexes an existing array ("image.0"); anything else names an object's key.
    const bool index = node->is_array() && key.find_first_not_of("0123456789") == std::string::npos;
    if (index && std::stoul(key) >= node->size())
      throw InputError("field path '" + path + "': index " + key + " beyond the array's " + std::to_string(node->size()) + " elements");
    if (!index && !node->is_object()) *node = nlohmann::json::object();
    nlohmann::json& child = index ? (*node)[std::stoul(key)] : (*node)[key];
    if (dot == std::string::npos) {
      child = value;
      return;
    }
    node = &child;
    start = dot + 1;
  }
}

void apply_override(nlohmann::json& scene, const nlohmann::json& override_fields) {
  for (auto it = override_fields.begin(); it != override_fields.end(); ++it) {
    if (it.key().find('.') != std::string::npos) {
      set_json_path(scene, it.key(), it.value());
    } else {
      nlohmann::json patch = nlohmann::json::object();
      patch[it.key()] = it.value();
      scene.merge_patch(patch);
    }
  }
}

std::vector<double> sweep_values(const JsonFields& sweep) {
  std::vector<double> values;
  if (sweep.has("values")) {
    const auto& v = sweep.json().at("values");
    if (!v.is_array() || v.empty()) sweep.fail("values", "expected a non-empty array of numbers");
    for (const auto& x : v) {
      if (!x.is_number()) sweep.fail("values", "expected numbers, got " + x.dump());
      values.push_back(x.get<double>());
    }
    return values;
  }
  const double from = sweep.number("from"), to = sweep.number("to"), step = sweep.number("step");
  if (step == 0 || (to - from) * step < 0) sweep.fail("step", "expected a step that goes from 'from' towards 'to'");
  const double count = std::floor((to - from) / step + 1e-9) + 1;
  if (count > 100000) sweep.fail("step", "expected at most 100000 values");
  for (long i = 0; i < long(count); ++i) values.push_back(from + double(i) * step);
  return values;
}

std::string sweep_case_name(const std::string& group, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", value);
  return group + "@" + buf;
}

bool is_budget_key(const std::string& key) {
  for (const char* suffix : {"_min", "_max"}) {
    const std::string s(suffix);
    if (key.size() > s.size() && key.compare(key.size() - s.size(), s.size(), s) == 0) {
      const std::string metric = key.substr(0, key.size() - s.size());
      const auto& known = error_metric_names();
      if (std::find(known.begin(), known.end(), metric) != known.end()) return true;
    }
  }
  return false;
}

namespace {

void check_budget(const JsonFields& parent, const nlohmann::json& budget) {
  for (auto it = budget.begin(); it != budget.end(); ++it) {
    if (!is_budget_key(it.key()))
      parent.child("budget").fail(it.key(), "expected <metric>_min or <metric>_max with a metric of: " + error_metric_list());
    if (!it.value().is_number()) parent.child("budget").fail(it.key(), "expected a number");
  }
}

// The scene document of a case and the file that anchors its relative paths.
std::pair<nlohmann::json, std::filesystem::path> case_scene_source(const JsonFields& c, const std::filesystem::path& suite_file) {
  if (!c.has("scene")) c.fail("scene", "missing required field: a scene file path (relative to the suite) or a scene object");
  const auto& v = c.json().at("scene");
  if (v.is_object()) return {v, suite_file};
  if (!v.is_string()) c.fail("scene", "expected a scene file path (relative to the suite) or a scene object");
  std::filesystem::path p = v.get<std::string>();
  if (p.is_relative()) p = (suite_file.has_parent_path() ? suite_file.parent_path() : ".") / p;
  return {read_json_file(p), p};
}

// The mode a case's scene renders (core/registry.h); empty when the technique is not registered
// in this program (then "all" finds no variants and the variant lookup names the technique).
std::string mode_of_scene(const nlohmann::json& scene_json, const std::string& technique, const std::string& file) {
  const TechniqueInfo* t = TechniqueRegistry::find(technique);
  return t ? t->mode_of(scene_json, file).name : std::string();
}

std::vector<std::string> case_variants(const JsonFields& c, const std::string& technique, const std::string& mode,
                                       const std::string& reference) {
  std::vector<std::string> names{reference};
  auto add = [&](const std::string& n) {
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  };
  const nlohmann::json v = c.has("variants") ? c.json().at("variants") : nlohmann::json("all");
  if (v.is_string() && v.get<std::string>() == "all") {
    for (const auto* info : VariantRegistry::of(technique, mode)) add(info->name);  // those that render the mode
  } else if (v.is_array()) {
    for (const auto& n : v) {
      if (!n.is_string()) c.fail("variants", "expected variant names, got " + n.dump());
      add(n.get<std::string>());
    }
  } else {
    c.fail("variants", "expected \"all\" or an array of variant names");
  }
  return names;
}

Case make_case(const std::string& name, const nlohmann::json& scene_json, const std::filesystem::path& scene_file,
               const JsonFields& c, const std::string& reference, const std::vector<std::string>& variants,
               const nlohmann::json* point_budget) {
  Case k;
  k.name = name;
  k.scene = Scene::parse(scene_json, scene_file);
  k.reference = reference;
  k.variants = variants;
  k.budget = point_budget ? *point_budget : c.has("budget") ? c.json().at("budget") : k.scene.budget;
  if (!k.budget.is_object()) c.fail("budget", "expected an object of <metric>_min / <metric>_max entries");
  check_budget(c, k.budget);
  k.scene.budget = k.budget;
  k.scene.json["budget"] = k.budget;
  if (c.has("repeat")) k.repeat = int(c.integer("repeat", std::nullopt, 0, 100000));
  k.count_instructions = c.boolean("count_instructions", false);
  return k;
}

// "threads": [1, 0] runs the case once per thread count: "<name>@1t", "<name>@all" (0 = all cores).
std::vector<Case> per_thread_count(const JsonFields& c, Case k) {
  if (!c.has("threads")) return {std::move(k)};
  const auto& t = c.json().at("threads");
  if (!t.is_array() || t.empty()) c.fail("threads", "expected an array of thread counts, e.g. [1, 0] (0 = all cores)");
  std::vector<Case> out;
  for (const auto& n : t) {
    if (!n.is_number_integer() || n.get<long>() < 0 || n.get<long>() > 4096)
      c.fail("threads", "expected thread counts in [0, 4096] (0 = all cores), got " + n.dump());
    Case x = k;
    x.threads = int(n.get<long>());
    std::string suffix = "@all";
    if (*x.threads != 0) suffix = "@" + std::to_string(*x.threads) + "t";
    x.name += suffix;
    if (x.sweep) x.sweep->group += suffix;
    out.push_back(std::move(x));
  }
  return out;
}

// {"include": "rbf"} or {"include": "rbf", "cases": ["name", ...]}: the cases of another suite
// (a name in bench/suites or a path relative to this suite), all or those named (a sweep by its
// name), as that suite defines them.
void include_cases(const JsonFields& c, const std::filesystem::path& file, std::vector<std::filesystem::path>& stack,
                   std::vector<Case>& out);

Suite parse_suite_file(const nlohmann::json& j, const std::filesystem::path& file, std::vector<std::filesystem::path>& stack) {
  const JsonFields f(j, file.string());
  if (!j.is_object()) throw InputError(file.string() + ": expected a suite object with \"cases\"");
  f.warn_unknown({"name", "description", "repeat", "max_seconds_per_case", "cases", "kind"});
  Suite s;
  s.file = file;
  s.name = f.string("name", file.stem().string());
  s.description = f.string("description", "");
  s.kind = f.string("kind", "");
  s.repeat = int(f.integer("repeat", 5, 0, 100000));
  s.max_seconds_per_case = f.number("max_seconds_per_case", 10.0, 0.0);
  const auto cases = f.array("cases");
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const JsonFields& c = cases[i];
    if (c.has("include")) {
      c.warn_unknown({"include", "cases", "description"});
      include_cases(c, file, stack, s.cases);
      continue;
    }
    c.warn_unknown({"name", "scene", "override", "variants", "reference", "budget", "sweep", "description",
                    "repeat", "threads", "count_instructions"});
    const std::string name = c.string("name");
    // (no structured binding: clang 14, the fuzz preset's compiler, cannot capture one in the lambda below)
    auto scene_source = case_scene_source(c, file);
    nlohmann::json& scene_json = scene_source.first;
    std::filesystem::path& scene_file = scene_source.second;
    if (c.has("override")) apply_override(scene_json, c.child("override").json());
    const JsonFields scene_fields(scene_json, scene_file.string());
    const std::string technique = scene_fields.string("technique");
    const std::string mode = mode_of_scene(scene_json, technique, scene_file.string());
    const std::string reference = c.string("reference", scene_fields.string("reference", [&] {
      const TechniqueInfo* t = TechniqueRegistry::find(technique);
      return t ? t->mode_of(scene_json, scene_file.string()).reference : std::string("reference");
    }()));
    const auto variants = case_variants(c, technique, mode, reference);
    if (!c.has("sweep")) {
      for (auto& k : per_thread_count(c, make_case(name, scene_json, scene_file, c, reference, variants, nullptr)))
        s.cases.push_back(std::move(k));
      continue;
    }
    const JsonFields sweep = c.child("sweep");
    sweep.warn_unknown({"field", "from", "to", "step", "values", "budgets", "kind", "also", "format"});
    const std::string field = sweep.string("field");
    // "also": more paths that take the same value ("image.1" with "image.0"); "format": the value is
    // written as this string with "{}" replaced by the number ("marschner-lobb:size={}").
    std::vector<std::string> also;
    if (sweep.has("also")) {
      const auto& a = sweep.json().at("also");
      if (!a.is_array()) sweep.fail("also", "expected an array of field paths");
      for (const auto& x : a) {
        if (!x.is_string()) sweep.fail("also", "expected field paths (strings), got " + x.dump());
        also.push_back(x.get<std::string>());
      }
    }
    const std::string format = sweep.string("format", "");
    if (sweep.has("format") && format.find("{}") == std::string::npos) sweep.fail("format", "expected a string with {} where the value goes");
    const std::vector<double> values = sweep_values(sweep);
    // "budgets": one budget per value (replacing the case's "budget" at that point).
    const nlohmann::json* budgets = sweep.has("budgets") ? &sweep.json().at("budgets") : nullptr;
    if (budgets && (!budgets->is_array() || budgets->size() != values.size()))
      sweep.fail("budgets", "expected an array of " + std::to_string(values.size()) + " budget objects, one per sweep value");
    for (std::size_t vi = 0; vi < values.size(); ++vi) {
      const double value = values[vi];
      nlohmann::json point = scene_json;
      const bool integral = value == std::floor(value) && std::abs(value) < 1e15;
      nlohmann::json v = integral ? nlohmann::json(long(value)) : nlohmann::json(value);
      if (!format.empty()) v = std::string(format).replace(format.find("{}"), 2, v.dump());
      for (const auto& path : also) set_json_path(point, path, v);
      set_json_path(point, field, v);
      Case k = make_case(sweep_case_name(name, value), point, scene_file, c, reference, variants, budgets ? &(*budgets)[vi] : nullptr);
      k.sweep = SweepPoint{name, field, value, sweep.string("kind", "")};
      for (auto& x : per_thread_count(c, std::move(k))) s.cases.push_back(std::move(x));
    }
  }
  for (std::size_t a = 0; a < s.cases.size(); ++a)
    for (std::size_t b = a + 1; b < s.cases.size(); ++b)
      if (s.cases[a].name == s.cases[b].name) fail_input(file.string(), "cases: two cases named '" + s.cases[a].name + "'");
  return s;
}

void include_cases(const JsonFields& c, const std::filesystem::path& file, std::vector<std::filesystem::path>& stack,
                   std::vector<Case>& out) {
  const std::string what = c.string("include");
  std::filesystem::path target = what;
  if (target.extension() == ".json" && target.is_relative()) target = (file.has_parent_path() ? file.parent_path() : ".") / target;
  if (target.extension() != ".json") {
    const auto sibling = (file.has_parent_path() ? file.parent_path() : std::filesystem::path(".")) / (what + ".json");
    target = std::filesystem::is_regular_file(sibling) ? sibling : find_suite_file(what);
  }
  if (!std::filesystem::is_regular_file(target)) c.fail("include", "no such suite file: " + target.string());
  const auto canonical = std::filesystem::weakly_canonical(target);
  for (const auto& f : stack)
    if (f == canonical) c.fail("include", "suite '" + target.string() + "' includes itself (through " + stack.back().string() + ")");
  stack.push_back(canonical);
  const Suite included = parse_suite_file(read_json_file(target), target, stack);
  stack.pop_back();
  if (!c.has("cases")) {
    out.insert(out.end(), included.cases.begin(), included.cases.end());
    return;
  }
  const auto& names = c.json().at("cases");
  if (!names.is_array() || names.empty()) c.fail("cases", "expected a non-empty array of case names of '" + what + "'");
  for (const auto& n : names) {
    if (!n.is_string()) c.fail("cases", "expected case names, got " + n.dump());
    const std::string name = n.get<std::string>();
    bool found = false;
    for (const auto& k : included.cases) {
      const std::string base = k.name.substr(0, k.name.find('@'));
      if (k.name == name || base == name || (k.sweep && k.sweep->group == name)) {
        out.push_back(k);
        found = true;
      }
    }
    if (!found) c.fail("cases", "suite '" + what + "' has no case named '" + name + "'");
  }
}

}  // namespace

Suite parse_suite(const nlohmann::json& j, const std::filesystem::path& file) {
  std::vector<std::filesystem::path> stack{std::filesystem::weakly_canonical(file)};
  return parse_suite_file(j, file, stack);
}

Suite load_suite(const std::filesystem::path& file) { return parse_suite(read_json_file(file), file); }

}  // namespace fcv
