#include "bench/runner/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

namespace fcv {

std::size_t Comparison::regression_count() const {
  return std::size_t(std::count_if(rows.begin(), rows.end(), [](const ComparisonRow& r) { return !r.regressions.empty(); }));
}

namespace {

using Key = std::pair<std::string, std::string>;  // case, variant

Key key_of(const nlohmann::json& r) { return {r.value("case", std::string()), r.value("variant", std::string())}; }
bool failed(const nlohmann::json& r) { return r.value("failed", false); }

std::optional<double> time_of(const nlohmann::json& r, const char* statistic) {
  if (failed(r) || !r.contains("time_ms") || !r["time_ms"].is_object()) return std::nullopt;
  const auto& m = r["time_ms"].value(statistic, nlohmann::json());
  if (!m.is_number() || m.get<double>() <= 0) return std::nullopt;
  return m.get<double>();
}
std::optional<double> median_ms(const nlohmann::json& r) { return time_of(r, "median"); }
std::optional<double> min_ms(const nlohmann::json& r) { return time_of(r, "min"); }

// The reference record of a case in one result file: the one with "error": null.
std::map<std::string, const nlohmann::json*> references_by_case(const nlohmann::json& results) {
  std::map<std::string, const nlohmann::json*> out;
  for (const auto& r : results.at("records"))
    if (!failed(r) && r.contains("error") && r["error"].is_null()) out.emplace(r.value("case", std::string()), &r);
  return out;
}

std::optional<double> work_growth(const nlohmann::json& base, const nlohmann::json& now) {
  if (!base.contains("counters") || !now.contains("counters")) return std::nullopt;
  std::optional<double> worst;
  for (auto it = base["counters"].begin(); it != base["counters"].end(); ++it) {
    if (!it.value().is_number() || it.value().get<double>() <= 0) continue;
    const auto& n = now["counters"].value(it.key(), nlohmann::json());
    if (!n.is_number()) continue;
    const double g = n.get<double>() / it.value().get<double>();
    worst = worst ? std::max(*worst, g) : g;
  }
  return worst;
}

// PSNR beyond this is treated as this (identical images are written as 999 dB).
constexpr double kPsnrCeiling = 100;

void compare_error(ComparisonRow& row, const nlohmann::json& base, const nlohmann::json& now) {
  const auto& be = base.value("error", nlohmann::json()), ne = now.value("error", nlohmann::json());
  if (!be.is_object() || !ne.is_object()) return;
  auto num = [](const nlohmann::json& e, const char* k) -> std::optional<double> {
    if (!e.contains(k) || !e[k].is_number()) return std::nullopt;
    return e[k].get<double>();
  };
  if (auto b = num(be, "psnr_db"), n = num(ne, "psnr_db"); b && n) {
    row.error_metric = "psnr_db";
    row.base_error = b;
    row.new_error = n;
    row.error_growth = std::pow(10.0, (std::min(*b, kPsnrCeiling) - std::min(*n, kPsnrCeiling)) / 20.0);
  } else if (auto b2 = num(be, "rms_rel"), n2 = num(ne, "rms_rel"); b2 && n2) {
    row.error_metric = "rms_rel";
    row.base_error = b2;
    row.new_error = n2;
    row.error_growth = *n2 / std::max(*b2, 1e-12);
    if (*n2 <= 1e-12) row.error_growth = 1.0;
  }
}

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

// How much slower the machine ran the references overall: the median raw ratio over the
// cases whose reference both files measured (needs 3, else 1: no correction).
double machine_factor(const std::map<std::string, const nlohmann::json*>& base_refs,
                      const std::map<std::string, const nlohmann::json*>& now_refs) {
  std::vector<double> ratios;
  for (const auto& [name, base] : base_refs) {
    auto it = now_refs.find(name);
    if (it == now_refs.end()) continue;
    if (auto b = median_ms(*base), n = median_ms(*it->second); b && n) ratios.push_back(*n / *b);
  }
  if (ratios.size() < 3) return 1.0;
  std::sort(ratios.begin(), ratios.end());
  const std::size_t m = ratios.size();
  return m % 2 ? ratios[m / 2] : 0.5 * (ratios[m / 2 - 1] + ratios[m / 2]);
}

ComparisonRow compare_pair(const nlohmann::json& base, const nlohmann::json& now, const nlohmann::json* base_ref,
                           const nlohmann::json* now_ref, double machine, const CompareThresholds& t) {
  ComparisonRow row;
  std::tie(row.case_name, row.variant) = key_of(base);
  if (failed(now)) {
    if (failed(base)) row.note = "both failed";
    else row.regressions.push_back("failed: " + now.value("message", std::string("?")));
    return row;
  }
  if (failed(base)) row.note = "fixed";
  row.base_ms = median_ms(base);
  row.new_ms = median_ms(now);
  if (row.base_ms && row.new_ms) {
    row.raw_slowdown = *row.new_ms / *row.base_ms;
    const bool is_reference = base_ref == &base;
    if (is_reference && machine != 1.0) {
      row.relative_slowdown = *row.raw_slowdown / machine;
    } else if (!is_reference && base_ref && now_ref) {
      if (auto br = median_ms(*base_ref), nr = median_ms(*now_ref); br && nr)
        row.relative_slowdown = (*row.new_ms / *nr) / (*row.base_ms / *br);
    }
    if (auto bm = min_ms(base), nm = min_ms(now); bm && nm) row.min_slowdown = *nm / *bm;
    double slowdown = *row.raw_slowdown;
    if (row.relative_slowdown) slowdown = std::min(slowdown, *row.relative_slowdown);
    if (row.min_slowdown) slowdown = std::min(slowdown, *row.min_slowdown);
    if (slowdown > t.max_slowdown) row.regressions.push_back("slower " + fmt("%.2fx", slowdown));
  }
  row.work_growth = work_growth(base, now);
  if (!row.regressions.empty() && row.work_growth && *row.work_growth <= 1.0) row.regressions.back() += " (same work)";
  if (row.work_growth && *row.work_growth > t.max_slowdown)
    row.regressions.push_back("more work " + fmt("%.2fx", *row.work_growth));
  compare_error(row, base, now);
  if (row.error_growth && *row.error_growth > t.max_error_growth)
    row.regressions.push_back("error " + fmt("%.2fx", *row.error_growth));
  if (base.value("within_budget", false) && !now.value("within_budget", false)) row.regressions.push_back("over budget");
  return row;
}

}  // namespace

Comparison compare_results(const nlohmann::json& baseline, const nlohmann::json& results, const CompareThresholds& t) {
  std::map<Key, const nlohmann::json*> now_by_key;
  for (const auto& r : results.at("records")) now_by_key.emplace(key_of(r), &r);
  const auto base_refs = references_by_case(baseline), now_refs = references_by_case(results);
  auto ref_of = [](const auto& refs, const std::string& c) -> const nlohmann::json* {
    auto it = refs.find(c);
    return it == refs.end() ? nullptr : it->second;
  };
  const double machine = machine_factor(base_refs, now_refs);
  Comparison c;
  std::map<Key, bool> seen;
  for (const auto& base : baseline.at("records")) {
    const Key k = key_of(base);
    seen[k] = true;
    auto it = now_by_key.find(k);
    if (it == now_by_key.end()) {
      ComparisonRow row;
      std::tie(row.case_name, row.variant) = k;
      row.regressions.push_back("missing from the results");
      c.rows.push_back(row);
      continue;
    }
    c.rows.push_back(compare_pair(base, *it->second, ref_of(base_refs, k.first), ref_of(now_refs, k.first),
                                machine, t));
  }
  for (const auto& r : results.at("records"))
    if (!seen.count(key_of(r))) {
      ComparisonRow row;
      std::tie(row.case_name, row.variant) = key_of(r);
      row.note = "new";
      c.rows.push_back(row);
    }
  return c;
}

std::string format_comparison(const Comparison& c, const CompareThresholds& t) {
  const std::vector<std::string> header = {"case", "variant", "base ms", "new ms", "median", "min", "vs ref", "work", "error", "err growth", "verdict"};
  std::vector<std::vector<std::string>> cells;
  auto opt = [](const std::optional<double>& x, const char* f) { return x ? fmt(f, *x) : std::string("-"); };
  for (const auto& r : c.rows) {
    std::string err = "-";
    if (r.base_error && r.new_error)
      err = r.error_metric == "psnr_db" ? fmt("%.1f", *r.base_error) + "->" + fmt("%.1f dB", *r.new_error)
                                        : fmt("%.3g", *r.base_error) + "->" + fmt("%.3g", *r.new_error);
    std::string verdict = r.regressions.empty() ? (r.note.empty() ? "ok" : r.note) : "REGRESSION: ";
    for (std::size_t i = 0; i < r.regressions.size(); ++i) verdict += (i ? ", " : "") + r.regressions[i];
    cells.push_back({r.case_name, r.variant, opt(r.base_ms, "%.3g"), opt(r.new_ms, "%.3g"), opt(r.raw_slowdown, "%.2fx"),
                     opt(r.min_slowdown, "%.2fx"), opt(r.relative_slowdown, "%.2fx"), opt(r.work_growth, "%.2fx"), err, opt(r.error_growth, "%.2fx"), verdict});
  }
  std::vector<std::size_t> width(header.size());
  for (std::size_t k = 0; k < header.size(); ++k) {
    width[k] = header[k].size();
    for (const auto& row : cells) width[k] = std::max(width[k], row[k].size());
  }
  std::string out;
  auto line = [&](const std::vector<std::string>& row) {
    for (std::size_t k = 0; k < row.size(); ++k) {
      std::string cell = row[k];
      if (k + 1 < row.size()) cell.resize(width[k] + 2, ' ');
      out += cell;
    }
    out += "\n";
  };
  line(header);
  for (const auto& row : cells) line(row);
  const std::size_t n = c.regression_count();
  out += fmt("%.0f", double(c.rows.size())) + " pairs, " + std::to_string(n) + (n == 1 ? " regression" : " regressions") +
         " (thresholds: slowdown " + fmt("%.3gx", t.max_slowdown) + ", error growth " + fmt("%.3gx", t.max_error_growth) + ")\n";
  return out;
}

}  // namespace fcv
