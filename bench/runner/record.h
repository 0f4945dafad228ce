// Result records (CONTRACT.md "Result files"): the one place that builds them, used by
// `fcv run` (every case x variant) and `fcv render --metrics` (one record).
#pragma once
#include "bench/runner/error_metrics.h"
#include "bench/runner/suite.h"
#include "bench/runner/timing.h"

#include <nlohmann/json.hpp>

#include <map>
#include <string>

namespace fcv {

// What a case contributes to each of its records.
struct CaseContext {
  std::string name;
  std::string technique;
  std::string dataset;                          // as written in the scene (name or path)
  nlohmann::json dataset_size;                  // dataset_summary(), null when unknown
  nlohmann::json params;                        // the scene document the case renders
  nlohmann::json budget = nlohmann::json::object();
  std::optional<SweepPoint> sweep;
  std::vector<std::string> outputs;             // the output kinds the scene's mode compares (ModeInfo::outputs)
  bool allow_fallback = false;                  // the scene's "allow_fallback": a variant may run another path
  int threads = 0;                              // the resolved thread count the case runs with
};

// `threads`: the thread count the case runs with (0 = all cores).
CaseContext case_context(const Case& c, int threads);

struct Measurement {
  std::string variant;
  bool peer = false;
  TimeStats time;
  double warmup_ms = 0;                         // the first frame, not in `time`
  std::optional<ErrorResult> error;             // against the reference; none for the reference itself
  NonFinite nonfinite;                          // in the variant's own output (the error's count, or the reference's own)
  std::size_t model_bytes = 0;
  std::map<std::string, double> counters;
  nlohmann::json details;                       // RenderOutput::details; written only when not null
  std::string code_path, fallback;              // RenderOutput::code_path / fallback
};

// A measured record; within_budget from the error and the case's budget, non-finite output
// values and fallbacks (unless the case allows them).
nlohmann::json measured_record(const CaseContext& c, const Measurement& m);
// A variant that threw (or whose reference threw): "failed": true, "message", "failure": "input"
// (InputError: bad scene or data) or "internal", not within budget.
nlohmann::json failed_record(const CaseContext& c, const std::string& variant, bool peer, const std::string& message,
                             bool bad_input = false);

}  // namespace fcv
