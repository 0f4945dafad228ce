#include "bench/runner/record.h"

#include "bench/runner/dataset_summary.h"
#include "bench/runner/error_metrics.h"
#include "core/files.h"
#include "core/parallel.h"
#include "core/registry.h"

namespace fcv {

CaseContext case_context(const Case& c, int threads) {
  CaseContext k;
  k.name = c.name;
  k.technique = c.scene.technique;
  k.dataset = c.scene.dataset.display();
  if (c.scene.dataset.is_path()) {
    // Relative to the project root when inside it, so result files do not name a checkout.
    std::error_code ec;
    const auto rel = std::filesystem::relative(c.scene.dataset.path, fcv_root(), ec);
    if (!ec && !rel.empty() && *rel.begin() != "..") k.dataset = rel.string();
  }
  k.dataset_size = dataset_summary(c.scene.dataset);
  k.params = c.scene.json;
  k.budget = c.budget;
  k.sweep = c.sweep;
  if (const TechniqueInfo* t = TechniqueRegistry::find(c.scene.technique)) k.outputs = t->mode_of(c.scene.json, c.scene.file.string()).outputs;
  k.allow_fallback = c.scene.json.is_object() && c.scene.json.value("allow_fallback", false);
  k.threads = resolve_threads(threads);
  return k;
}

namespace {

nlohmann::json base_record(const CaseContext& c, const std::string& variant, bool peer) {
  nlohmann::json r = {
      {"case", c.name},         {"technique", c.technique}, {"variant", variant},
      {"peer", peer},           {"dataset", c.dataset},     {"dataset_size", c.dataset_size},
      {"params", c.params},     {"threads", c.threads},
  };
  if (c.sweep) {
    r["sweep"] = {{"group", c.sweep->group}, {"field", c.sweep->field}, {"value", c.sweep->value}};
    if (!c.sweep->kind.empty()) r["sweep"]["kind"] = c.sweep->kind;
  }
  return r;
}

}  // namespace

nlohmann::json measured_record(const CaseContext& c, const Measurement& m) {
  nlohmann::json r = base_record(c, m.variant, m.peer);
  r["time_ms"] = to_json(m.time);
  r["warmup_ms"] = m.warmup_ms;
  r["error"] = nullptr;
  if (m.error) m.error->write_to(r);
  std::vector<std::string> violations = budget_violations(r["error"], c.budget);
  if (!m.error && m.nonfinite.count) {  // the reference: no error object, its own values checked
    r["nonfinite"] = m.nonfinite.to_json();
    violations.push_back(nonfinite_violation(m.nonfinite.count, m.nonfinite.first));
  }
  if (!m.code_path.empty()) r["code_path"] = m.code_path;
  if (!m.fallback.empty()) {
    r["fallback"] = m.fallback;
    if (!c.allow_fallback) violations.push_back("fell back: " + m.fallback + " (the scene does not set \"allow_fallback\": true)");
  }
  r["budget"] = c.budget;
  r["within_budget"] = violations.empty();
  if (!violations.empty()) r["budget_violations"] = violations;
  r["model_bytes"] = m.model_bytes;
  r["counters"] = m.counters;
  if (!m.details.is_null()) r["details"] = m.details;
  r["failed"] = false;
  return r;
}

nlohmann::json failed_record(const CaseContext& c, const std::string& variant, bool peer, const std::string& message,
                             bool bad_input) {
  nlohmann::json r = base_record(c, variant, peer);
  r["time_ms"] = nullptr;
  r["error"] = nullptr;
  r["budget"] = c.budget;
  r["within_budget"] = false;
  r["model_bytes"] = nullptr;
  r["counters"] = nlohmann::json::object();
  r["failed"] = true;
  r["failure"] = bad_input ? "input" : "internal";
  r["message"] = message;
  return r;
}

}  // namespace fcv
