#include "bench/runner/runner.h"

#include "bench/runner/case_runner.h"
#include "bench/runner/machine.h"
#include "bench/runner/progress.h"
#include "core/registry.h"

#include <chrono>
#include <ctime>

namespace fcv {
namespace {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string case_summary(const std::string& name, const std::vector<nlohmann::json>& records) {
  std::string s = name + ":";
  for (const auto& r : records) {
    char buf[96];
    if (r["failed"].get<bool>()) {
      std::snprintf(buf, sizeof buf, " %s FAILED", r["variant"].get<std::string>().c_str());
    } else {
      std::snprintf(buf, sizeof buf, " %s %.3g ms%s", r["variant"].get<std::string>().c_str(),
                    r["time_ms"]["median"].get<double>(), r["within_budget"].get<bool>() ? "" : " (over budget)");
    }
    s += buf;
  }
  return s;
}

}  // namespace

nlohmann::json run_suite(const Suite& suite, const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CaseRunSettings settings;
  settings.threads = options.threads;
  settings.repeat = options.repeat.value_or(suite.repeat);
  settings.max_seconds = suite.max_seconds_per_case;
  settings.images_dir = options.images_dir;

  nlohmann::json results = {
      {"fcv_version", FCV_VERSION},
      {"suite", suite.name},
      {"suite_file", suite.file.filename().string()},
      {"started", utc_now()},
      {"machine", machine_description(options.threads)},
      {"settings", {{"repeat", settings.repeat}, {"max_seconds_per_case", settings.max_seconds}, {"threads", options.threads}}},
      {"records", nlohmann::json::array()},
  };
  if (!suite.kind.empty()) results["kind"] = suite.kind;
  // The descriptor of each technique in the suite (core/registry.h): modes, report counters and
  // report section, so the report needs no knowledge of its own about a technique.
  nlohmann::json techniques = nlohmann::json::object();
  for (const Case& c : suite.cases)
    if (const TechniqueInfo* t = TechniqueRegistry::find(c.scene.technique)) techniques[t->name] = t->to_json();
  results["techniques"] = techniques;
  Progress progress(options.progress, suite.cases.size());
  for (std::size_t i = 0; i < suite.cases.size(); ++i) {
    const Case& c = suite.cases[i];
    progress.start_case(i, c.name, c.variants.size());
    CaseResult r = run_case(c, settings);
    progress.end_case(i, case_summary(c.name, r.records));
    for (auto& rec : r.records) results["records"].push_back(std::move(rec));
  }
  results["wall_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return results;
}

std::vector<std::string> budget_failures(const nlohmann::json& results) {
  std::vector<std::string> out;
  for (const auto& r : results.at("records")) {
    if (r.value("within_budget", false)) continue;
    std::string why;
    if (r.value("failed", false)) {
      why = "failed: " + r.value("message", std::string("?"));
    } else if (r.contains("budget_violations")) {
      for (const auto& v : r["budget_violations"]) why += (why.empty() ? "" : "; ") + v.get<std::string>();
    }
    out.push_back(r.value("case", std::string("?")) + "/" + r.value("variant", std::string("?")) + ": " + why);
  }
  return out;
}

}  // namespace fcv
