#include "bench/runner/compare.h"

#include "bench/runner/output_kinds.h"

#include "core/error.h"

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
using nlohmann::json;

Key key_of(const json& r) { return {r.value("case", std::string()), r.value("variant", std::string())}; }
bool failed(const json& r) { return r.value("failed", false); }
std::string text_of(const json& r, const char* k) {
  return r.contains(k) && r[k].is_string() ? r[k].get<std::string>() : std::string();
}

// Thresholds are "at or above"; the tolerance keeps an exactly planted 2x at 2x.
bool reaches(double ratio, double threshold) { return ratio >= threshold * (1 - 1e-9); }

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

std::optional<double> time_of(const json& r, const char* statistic) {
  if (failed(r) || !r.contains("time_ms") || !r["time_ms"].is_object()) return std::nullopt;
  const auto& m = r["time_ms"].value(statistic, json());
  if (!m.is_number() || m.get<double>() <= 0) return std::nullopt;
  return m.get<double>();
}
std::optional<double> median_ms(const json& r) { return time_of(r, "median"); }
std::optional<double> min_ms(const json& r) { return time_of(r, "min"); }

// The reference record of a case in one result file: the one with "error": null.
std::map<std::string, const json*> references_by_case(const json& results) {
  std::map<std::string, const json*> out;
  for (const auto& r : results.at("records"))
    if (!failed(r) && r.contains("error") && r["error"].is_null()) out.emplace(r.value("case", std::string()), &r);
  return out;
}

// How much slower the machine ran the references overall: the median raw ratio over the
// cases whose reference both files measured (needs 3, else 1: no correction).
double machine_factor(const std::map<std::string, const json*>& base_refs, const std::map<std::string, const json*>& now_refs) {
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

// Counters whose value depends on the build and CPU (bench/runner/instructions.h).
bool machine_dependent(const std::string& counter) { return counter == "instructions"; }
bool counter_ends_with(const std::string& s, const char* tail) {
  const std::string t = tail;
  return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}
// Rates and times in the counters (kernel_ms, kernel_gaussians_per_s, kernel_gflop_per_s_per_core):
// measurements, not work.
bool rate_counter(const std::string& counter) {
  return counter_ends_with(counter, "_per_s") || counter_ends_with(counter, "_per_s_per_core") || counter_ends_with(counter, "_ms");
}

// The time verdicts of a pair (both records measured).
void compare_time(ComparisonRow& row, const json& base, const json& now, const json* base_ref, const json* now_ref,
                  double machine, const CompareThresholds& t) {
  row.base_ms = median_ms(base);
  row.new_ms = median_ms(now);
  if (!row.base_ms || !row.new_ms) return;
  row.raw_slowdown = *row.new_ms / *row.base_ms;
  const bool is_reference = base_ref == &base;
  if (is_reference && machine != 1.0) {
    row.relative_slowdown = *row.raw_slowdown / machine;
  } else if (!is_reference && base_ref && now_ref) {
    if (auto br = median_ms(*base_ref), nr = median_ms(*now_ref); br && nr)
      row.relative_slowdown = (*row.new_ms / *nr) / (*row.base_ms / *br);
  }
  if (auto bm = min_ms(base), nm = min_ms(now); bm && nm) row.min_slowdown = *nm / *bm;
  std::string threads;
  if (base.contains("threads") && now.contains("threads") && base["threads"] != now["threads"])
    threads = " (threads " + base["threads"].dump() + " -> " + now["threads"].dump() + ")";
  double relative = *row.raw_slowdown;
  if (row.relative_slowdown) relative = std::min(relative, *row.relative_slowdown);
  if (row.min_slowdown) relative = std::min(relative, *row.min_slowdown);
  if (reaches(relative, t.max_slowdown))
    row.regressions.push_back("slower " + fmt("%.2fx", relative) + threads);
  else if (row.min_slowdown && reaches(*row.min_slowdown, t.max_abs_slowdown))
    row.regressions.push_back("slower " + fmt("%.2fx", *row.min_slowdown) + " (absolute, minima)" + threads);
}

// The largest growth of a work counter; a counter of the baseline missing now is a regression.
void compare_work(ComparisonRow& row, const json& base, const json& now, bool same_machine, const CompareThresholds& t) {
  if (!base.contains("counters") || !base["counters"].is_object()) return;
  const json counters = now.contains("counters") && now["counters"].is_object() ? now["counters"] : json::object();
  for (auto it = base["counters"].begin(); it != base["counters"].end(); ++it) {
    if ((!same_machine && machine_dependent(it.key())) || rate_counter(it.key())) continue;
    if (!it.value().is_number() || it.value().get<double>() <= 0) continue;
    const auto& n = counters.value(it.key(), json());
    if (!n.is_number()) {
      row.regressions.push_back("counter " + it.key() + " missing");
      continue;
    }
    const double g = n.get<double>() / it.value().get<double>();
    if (!row.work_growth || g > *row.work_growth) {
      row.work_growth = g;
      row.work_counter = it.key();
    }
  }
  if (!row.regressions.empty() && row.work_growth && *row.work_growth <= 1.0 &&
      row.regressions.back().rfind("slower", 0) == 0)
    row.regressions.back() += " (same work)";
  if (row.work_growth && reaches(*row.work_growth, t.max_work_growth))
    row.regressions.push_back("more work " + fmt("%.2fx", *row.work_growth) + " (" + row.work_counter + ")");
}

// "non-finite output: 3 values, first at <position>" from a {"count", "first"} object.
std::string nonfinite_text(const json& nf) {
  const json count = nf.is_object() ? nf.value("count", json()) : json();
  const json first = nf.is_object() ? nf.value("first", json()) : json();
  return "non-finite output: " + (count.is_null() ? std::string("?") : count.dump()) + " values, first at " +
         (first.is_string() ? first.get<std::string>() : first.dump());
}

// Why the new record's output or error is not finite; empty when it is. A reference's own
// non-finite values are in the record's "nonfinite", a variant's in its error's.
std::string nonfinite_error(const json& base, const json& now) {
  if (now.contains("nonfinite")) return nonfinite_text(now["nonfinite"]);
  const json& e = now.contains("error") ? now["error"] : json();
  if (e.is_null()) {
    const bool base_has = base.contains("error") && base["error"].is_object();
    return base_has ? "error: null, the baseline has one" : "";
  }
  if (!e.is_object()) return "error: not an object";
  if (e.contains("nonfinite")) return nonfinite_text(e["nonfinite"]);
  for (auto it = e.begin(); it != e.end(); ++it)
    if (!it.value().is_number()) return "error." + it.key() + ": " + it.value().dump() + " (not finite)";
  return "";
}

void compare_error(ComparisonRow& row, const json& base, const json& now, const CompareThresholds& t) {
  if (const std::string why = nonfinite_error(base, now); !why.empty()) row.regressions.push_back(why);
  const auto m = primary_error_metric(base, now);
  if (!m) return;
  row.error_metric = m->name;
  row.error_unit = m->unit;
  const json& be = base["error"];
  const json& ne = now["error"];
  if (be.value(m->name, json()).is_number()) row.base_error = be[m->name].get<double>();
  if (ne.value(m->name, json()).is_number()) row.new_error = ne[m->name].get<double>();
  if (!row.base_error || !row.new_error) return;
  row.error_growth = error_growth(*m, *row.base_error, *row.new_error);
  if (reaches(*row.error_growth, t.max_error_growth)) row.regressions.push_back("error " + fmt("%.2fx", *row.error_growth));
}

ComparisonRow compare_pair(const json& base, const json& now, const json* base_ref, const json* now_ref, double machine,
                           bool same_machine, const CompareThresholds& t) {
  ComparisonRow row;
  std::tie(row.case_name, row.variant) = key_of(base);
  if (failed(now)) {
    if (failed(base)) row.note = "both failed";
    else row.regressions.push_back("failed: " + now.value("message", std::string("?")));
    return row;
  }
  if (failed(base)) row.note = "fixed";
  const std::string path_change = code_path_change(base, now);
  if (!path_change.empty()) {
    if (t.allow_cpu_change) row.note = "time not judged: code path " + path_change;
    else row.regressions.push_back("code path changed: " + path_change + " (times not judged; --allow-cpu-change)");
    same_machine = false;  // neither times nor instruction counts of two code paths are comparable
  }
  if (same_machine) {
    compare_time(row, base, now, base_ref, now_ref, machine, t);
  } else {
    row.base_ms = median_ms(base);
    row.new_ms = median_ms(now);
  }
  compare_work(row, base, now, same_machine, t);
  compare_error(row, base, now, t);
  if (const std::string fb = text_of(now, "fallback"); !fb.empty() && text_of(base, "fallback").empty())
    row.regressions.push_back("fell back: " + fb);
  if (base.value("within_budget", false) && !now.value("within_budget", false)) row.regressions.push_back("over budget");
  return row;
}

std::string machine_refusal(const std::string& difference) {
  return difference + ": times (and instruction counts) of different CPUs are not comparable; "
                      "pass --allow-cpu-change to judge work counters, errors and budgets only";
}

}  // namespace

std::optional<ErrorMetric> primary_error_metric(const json& base, const json& now) {
  const json& be = base.contains("error") ? base["error"] : json();
  const json& ne = now.contains("error") ? now["error"] : json();
  if (!be.is_object() || !ne.is_object()) return std::nullopt;
  for (const json* r : {&now, &base}) {
    const std::string name = text_of(*r, "primary_metric");
    if (name.empty()) continue;
    ErrorMetric m;
    m.name = name;
    const json d = r->contains("metrics") && (*r)["metrics"].is_object() ? (*r)["metrics"].value(name, json::object())
                                                                         : json::object();
    m.unit = text_of(d, "unit");
    m.higher_is_better = text_of(d, "better") == "higher";
    m.db = text_of(d, "scale") == "db";
    if (d.value("cap", json()).is_number()) m.cap = d["cap"].get<double>();
    return m;
  }
  // Files written before records described their metrics.
  auto has = [](const json& e, const char* k) { return e.contains(k); };
  if (has(be, "psnr_db") && has(ne, "psnr_db")) {
    const MetricInfo& psnr = find_output_kind("image")->metrics.front();  // bench/runner/output_kinds.h
    return ErrorMetric{psnr.name, psnr.unit, psnr.higher_is_better, psnr.db_scale, psnr.cap};
  }
  if (has(be, "rms_rel") && has(ne, "rms_rel")) return ErrorMetric{"rms_rel", "", false, false, std::nullopt};
  return std::nullopt;
}

double error_growth(const ErrorMetric& m, double before, double after) {
  if (m.cap) {
    before = std::min(before, *m.cap);
    after = std::min(after, *m.cap);
  }
  // dB: 20 log10 of an error amplitude (PSNR = 20 log10(1 / RMSE)), so a drop of d dB is 10^(d/20).
  if (m.db) return std::pow(10.0, (m.higher_is_better ? before - after : after - before) / 20.0);
  // Linear: the ratio of the errors (of the scores, for a higher-is-better metric).
  constexpr double kTiny = 1e-12;
  const double num = m.higher_is_better ? before : after, den = m.higher_is_better ? after : before;
  if (num <= kTiny) return 1.0;  // no error left (or no score before): nothing grew
  return num / std::max(den, kTiny);
}

std::string code_path_change(const json& base, const json& now) {
  const std::string a = text_of(base, "code_path"), b = text_of(now, "code_path");
  if (a.empty() || b.empty() || a == b || !text_of(now, "fallback").empty()) return "";
  return "'" + a + "' -> '" + b + "'";
}

std::string machine_difference(const json& baseline, const json& results) {
  const json& a = baseline.contains("machine") ? baseline["machine"] : json();
  const json& b = results.contains("machine") ? results["machine"] : json();
  if (!a.is_object() || !b.is_object()) return "";
  for (const char* k : {"cpu", "cpu_vendor", "cpu_family", "cpu_model", "vector_isa", "hardware_threads"})
    if (a.contains(k) && b.contains(k) && a[k] != b[k])
      return std::string("machine.") + k + ": " + a[k].dump() + " in the baseline, " + b[k].dump() + " in the results";
  return "";
}

Comparison compare_results(const json& baseline, const json& results, const CompareThresholds& t) {
  Comparison c;
  c.machine_difference = machine_difference(baseline, results);
  if (!c.machine_difference.empty() && !t.allow_cpu_change) throw InputError(machine_refusal(c.machine_difference));
  const bool same_machine = c.machine_difference.empty();
  std::map<Key, const json*> now_by_key;
  for (const auto& r : results.at("records")) now_by_key.emplace(key_of(r), &r);
  const auto base_refs = references_by_case(baseline), now_refs = references_by_case(results);
  auto ref_of = [](const auto& refs, const std::string& name) -> const json* {
    auto it = refs.find(name);
    return it == refs.end() ? nullptr : it->second;
  };
  const double machine = machine_factor(base_refs, now_refs);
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
    c.rows.push_back(compare_pair(base, *it->second, ref_of(base_refs, k.first), ref_of(now_refs, k.first), machine,
                                  same_machine, t));
  }
  for (const auto& r : results.at("records"))
    if (!seen.count(key_of(r))) {
      ComparisonRow row;
      std::tie(row.case_name, row.variant) = key_of(r);
      row.note = "new";
      if (const std::string why = nonfinite_error(json::object(), r); !failed(r) && !why.empty()) row.regressions.push_back(why);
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
    if (r.base_error && r.new_error) {
      const char* f = r.error_unit == "dB" ? "%.1f" : "%.3g";
      err = fmt(f, *r.base_error) + "->" + fmt(f, *r.new_error) + (r.error_unit.empty() ? "" : " " + r.error_unit);
    }
    std::string verdict = r.regressions.empty() ? (r.note.empty() ? "ok" : r.note) : "REGRESSION: ";
    for (std::size_t i = 0; i < r.regressions.size(); ++i) verdict += (i ? ", " : "") + r.regressions[i];
    cells.push_back({r.case_name, r.variant, opt(r.base_ms, "%.3g"), opt(r.new_ms, "%.3g"), opt(r.raw_slowdown, "%.2fx"),
                     opt(r.min_slowdown, "%.2fx"), opt(r.relative_slowdown, "%.2fx"), opt(r.work_growth, "%.2fx"), err,
                     opt(r.error_growth, "%.2fx"), verdict});
  }
  std::vector<std::size_t> width(header.size());
  for (std::size_t k = 0; k < header.size(); ++k) {
    width[k] = header[k].size();
    for (const auto& row : cells) width[k] = std::max(width[k], row[k].size());
  }
  std::string out;
  if (!c.machine_difference.empty())
    out += "WARNING: " + c.machine_difference + ": times and instruction counts are not judged (--allow-cpu-change)\n";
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
  out += std::to_string(c.rows.size()) + " pairs, " + std::to_string(n) + (n == 1 ? " regression" : " regressions") +
         " (thresholds: slowdown " + fmt("%.3gx", t.max_slowdown) + ", absolute slowdown " + fmt("%.3gx", t.max_abs_slowdown) +
         ", work growth " + fmt("%.3gx", t.max_work_growth) + ", error growth " + fmt("%.3gx", t.max_error_growth) + ")\n";
  return out;
}

}  // namespace fcv
