#include "bench/runner/runner.h"

#include "bench/runner/case_runner.h"
#include "bench/runner/isolated_case.h"
#include "bench/runner/record.h"
#include "bench/runner/machine.h"
#include "bench/runner/progress.h"
#include "core/registry.h"

#include <chrono>
#include <ctime>
#include <fstream>
#include <unistd.h>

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

// Case `index` of `suite` in a child process with a hard time limit: its records, or one failed
// record per variant ("failure": "timeout" or "crash") when the child did not finish.
std::vector<nlohmann::json> run_case_isolated(const Suite& suite, std::size_t index, const RunOptions& options) {
  const Case& c = suite.cases[index];
  const std::filesystem::path out = std::filesystem::temp_directory_path() /
                                    ("fcv-case-" + std::to_string(getpid()) + "-" + std::to_string(index) + ".json");
  std::vector<std::string> argv = options.child_command;
  for (const std::string& a : {std::string("--only-case"), std::to_string(index), std::string("--out"), out.string()}) argv.push_back(a);
  const ChildOutcome outcome = run_child_with_timeout(argv, options.case_timeout_s);
  std::vector<nlohmann::json> records;
  // Exit 0 (within budget) and 1 (some record over budget) both leave a complete result file.
  if (outcome.kind == ChildOutcome::Kind::Exited && outcome.exit_status <= 1 && std::filesystem::exists(out)) {
    std::ifstream in(out);
    const nlohmann::json doc = nlohmann::json::parse(in, nullptr, false);
    if (!doc.is_discarded() && doc.contains("records"))
      for (const auto& r : doc["records"]) records.push_back(r);
  }
  std::filesystem::remove(out);
  if (!records.empty()) return records;
  const std::string failure = outcome.kind == ChildOutcome::Kind::TimedOut ? "timeout"
                              : outcome.kind == ChildOutcome::Kind::Killed ? "crash" : "internal";
  const CaseContext context = case_context(c, c.threads.value_or(options.threads));
  for (const std::string& v : c.variants) {
    const VariantInfo* info = nullptr;
    for (const auto* candidate : VariantRegistry::of(c.scene.technique))
      if (candidate->name == v) info = candidate;
    nlohmann::json r = failed_record(context, v, info && info->peer, outcome.describe(options.case_timeout_s));
    r["failure"] = failure;
    r["wall_seconds"] = outcome.seconds;
    records.push_back(std::move(r));
  }
  return records;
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
      {"settings", {{"repeat", settings.repeat}, {"max_seconds_per_case", settings.max_seconds}, {"threads", options.threads},
                    {"case_timeout_s", options.case_timeout_s}}},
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
    std::vector<nlohmann::json> records =
        options.case_timeout_s > 0 ? run_case_isolated(suite, i, options) : run_case(c, settings).records;
    progress.end_case(i, case_summary(c.name, records));
    for (auto& rec : records) results["records"].push_back(std::move(rec));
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
