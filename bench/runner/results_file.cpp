#include "bench/runner/results_file.h"

#include "core/error.h"
#include "core/json_fields.h"

namespace fcv {
namespace {

using Check = bool (*)(const nlohmann::json&);

bool is_string(const nlohmann::json& v) { return v.is_string(); }
bool is_number(const nlohmann::json& v) { return v.is_number(); }
bool is_count(const nlohmann::json& v) { return v.is_number_unsigned() || (v.is_number_integer() && v.get<long long>() >= 0); }
bool is_bool(const nlohmann::json& v) { return v.is_boolean(); }
bool is_object(const nlohmann::json& v) { return v.is_object(); }
bool is_array(const nlohmann::json& v) { return v.is_array(); }

void need(std::vector<std::string>& out, const nlohmann::json& obj, const std::string& prefix, const std::string& key,
          Check check, const char* expected) {
  if (!obj.is_object() || !obj.contains(key)) out.push_back(prefix + key + ": missing");
  else if (!check(obj.at(key))) out.push_back(prefix + key + ": expected " + expected + ", got " + obj.at(key).dump());
}

}  // namespace

std::vector<std::string> record_problems(const nlohmann::json& r) {
  std::vector<std::string> out;
  if (!r.is_object()) return {"expected an object"};
  need(out, r, "", "case", is_string, "a string");
  need(out, r, "", "variant", is_string, "a string");
  need(out, r, "", "technique", is_string, "a string");
  if (r.contains("failed") && !r.at("failed").is_boolean()) {  // r.value() below would throw nlohmann's type_error
    out.push_back("failed: expected true or false, got " + r.at("failed").dump());
    return out;
  }
  if (r.value("failed", false)) {
    need(out, r, "", "message", is_string, "a string");
    return out;
  }
  need(out, r, "", "dataset", is_string, "a string");
  need(out, r, "", "params", is_object, "an object");
  need(out, r, "", "time_ms", is_object, "an object");
  if (r.contains("time_ms") && r["time_ms"].is_object()) {
    for (const char* k : {"median", "min", "max"}) need(out, r["time_ms"], "time_ms.", k, is_number, "a number");
    need(out, r["time_ms"], "time_ms.", "runs", is_count, "a count");
  }
  if (!r.contains("error")) out.push_back("error: missing (null for the reference)");
  else if (!r["error"].is_null()) {
    if (!r["error"].is_object()) out.push_back("error: expected an object or null");
    else
      for (auto it = r["error"].begin(); it != r["error"].end(); ++it) {
        // A metric of a non-finite output is written as null; "nonfinite" says how many values and where.
        if (it.key() == "nonfinite") {
          if (!it.value().is_object()) out.push_back("error.nonfinite: expected an object {\"count\", \"first\"}");
        } else if (!it.value().is_number() && !it.value().is_null()) {
          out.push_back("error." + it.key() + ": expected a number (or null when not finite)");
        }
      }
  }
  // Fields of newer records, checked when present (older files lack them).
  for (const char* k : {"output", "primary_metric", "code_path", "fallback"})
    if (r.contains(k)) need(out, r, "", k, is_string, "a string");
  if (r.contains("metrics")) need(out, r, "", "metrics", is_object, "an object of metric descriptions");
  if (r.contains("threads")) need(out, r, "", "threads", is_count, "a count");
  need(out, r, "", "budget", is_object, "an object");
  need(out, r, "", "within_budget", is_bool, "true or false");
  need(out, r, "", "model_bytes", is_count, "a count");
  need(out, r, "", "counters", is_object, "an object");
  if (r.contains("counters") && r["counters"].is_object())
    for (auto it = r["counters"].begin(); it != r["counters"].end(); ++it)
      if (!it.value().is_number()) out.push_back("counters." + it.key() + ": expected a number");
  return out;
}

std::vector<std::string> results_problems(const nlohmann::json& results) {
  std::vector<std::string> out;
  if (!results.is_object()) return {"expected a JSON object with \"records\""};
  need(out, results, "", "fcv_version", is_string, "a string");
  need(out, results, "", "suite", is_string, "a string");
  need(out, results, "", "machine", is_object, "an object");
  if (results.contains("machine") && results["machine"].is_object()) {
    need(out, results["machine"], "machine.", "cpu", is_string, "a string");
    need(out, results["machine"], "machine.", "threads", is_count, "a count");
  }
  if (results.contains("shard")) {  // a shard of a run (bench/runner/shard.h)
    need(out, results, "", "shard", is_object, "an object");
    if (results["shard"].is_object()) {
      const auto& sh = results["shard"];
      need(out, sh, "shard.", "index", is_count, "a count");
      need(out, sh, "shard.", "count", is_count, "a count");
      need(out, sh, "shard.", "cases", is_array, "an array of case names");
      need(out, sh, "shard.", "case_indices", is_array, "an array of case indices");
      if (is_count(sh.value("index", nlohmann::json())) && is_count(sh.value("count", nlohmann::json())) &&
          (sh["index"].get<long long>() < 1 || sh["index"].get<long long>() > sh["count"].get<long long>()))
        out.push_back("shard.index: expected 1 to shard.count, got " + sh["index"].dump());
    }
  }
  need(out, results, "", "records", is_array, "an array");
  if (!results.contains("records") || !results["records"].is_array()) return out;
  for (std::size_t i = 0; i < results["records"].size(); ++i)
    for (const auto& p : record_problems(results["records"][i])) out.push_back("records[" + std::to_string(i) + "]." + p);
  return out;
}

nlohmann::json load_results(const std::filesystem::path& file) {
  nlohmann::json j = read_json_file(file);
  const auto problems = results_problems(j);
  if (!problems.empty()) {
    std::string msg = "not a result file: " + problems.front();
    if (problems.size() > 1) msg += " (and " + std::to_string(problems.size() - 1) + " more problems)";
    fail_input(file.string(), msg);
  }
  return j;
}

}  // namespace fcv
