#include "bench/runner/error_metrics.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace fcv {

const std::vector<std::string>& error_metric_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& k : output_kinds())
      for (const auto& m : k.metrics)
        if (std::find(v.begin(), v.end(), m.name) == v.end()) v.push_back(m.name);
    return v;
  }();
  return names;
}

std::string error_metric_list() {
  std::string s;
  for (const auto& n : error_metric_names()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

void ErrorResult::write_to(nlohmann::json& record) const {
  nlohmann::json e = nlohmann::json::object();
  for (auto it = values.begin(); it != values.end(); ++it)
    e[it.key()] = it.value().is_number_float() && !std::isfinite(it.value().get<double>()) ? nlohmann::json() : it.value();
  if (nonfinite.count) e["nonfinite"] = nonfinite.to_json();
  record["error"] = e;
  if (!kind) return;
  record["output"] = kind->name;
  nlohmann::json meta = nlohmann::json::object();
  for (const auto& m : kind->metrics) meta[m.name] = m.to_json();
  record["metrics"] = meta;
  record["primary_metric"] = kind->primary_metric;
}

ErrorResult compare_outputs(const RenderOutput& reference, const RenderOutput& test, const std::vector<std::string>& outputs) {
  std::vector<const OutputKind*> candidates;
  if (outputs.empty()) {
    for (const auto& k : output_kinds()) candidates.push_back(&k);
  } else {
    for (const auto& name : outputs)
      if (const OutputKind* k = find_output_kind(name)) candidates.push_back(k);
      else throw std::logic_error("unknown output kind '" + name + "'");
  }
  for (const OutputKind* k : candidates) {
    if (!k->present(reference)) continue;
    if (!k->present(test)) throw InputError("error: the reference produced an output of kind '" + k->name + "', the variant none");
    ErrorResult r;
    r.kind = k;
    r.values = k->error(reference, test);
    r.nonfinite = nonfinite_values(test);
    return r;
  }
  std::string names;
  for (const auto* k : candidates) names += (names.empty() ? "" : ", ") + k->name;
  throw InputError("error: the reference produced no output of a compared kind (" + names + ")");
}

nlohmann::json error_between(const RenderOutput& reference, const RenderOutput& test) {
  return compare_outputs(reference, test).values;
}

namespace {

std::string format_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

}  // namespace

std::vector<std::string> budget_violations(const nlohmann::json& error, const nlohmann::json& budget) {
  std::vector<std::string> out;
  if (!error.is_object()) return out;
  if (error.contains("nonfinite") && error["nonfinite"].is_object())
    out.push_back(nonfinite_violation(error["nonfinite"].value("count", std::size_t(0)), error["nonfinite"].value("first", std::string("?"))));
  for (auto it = budget.begin(); it != budget.end(); ++it) {
    const std::string& key = it.key();
    if (key.size() < 5 || !it.value().is_number()) continue;
    const bool is_min = key.ends_with("_min");
    const std::string metric = key.substr(0, key.size() - 4);
    if (!error.contains(metric)) continue;
    const nlohmann::json& v = error[metric];
    const double limit = it.value().get<double>();
    if (!v.is_number() || std::isnan(v.get<double>())) {  // NaN is written as null: never within a bound
      out.push_back(metric + " is not a number (" + key + " " + format_number(limit) + ")");
      continue;
    }
    const double value = v.get<double>();
    if (is_min ? value < limit : value > limit)
      out.push_back(metric + " " + format_number(value) + (is_min ? " < " : " > ") + key + " " + format_number(limit));
  }
  return out;
}

}  // namespace fcv
