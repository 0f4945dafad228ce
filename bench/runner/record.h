// Result records (CONTRACT.md "Result files"): the one place that builds them, used by
// `fcv run` (every case x variant) and `fcv render --metrics` (one record).
#pragma once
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
};

CaseContext case_context(const Case& c);

struct Measurement {
  std::string variant;
  bool peer = false;
  TimeStats time;
  double warmup_ms = 0;                         // the first frame, not in `time`
  nlohmann::json error;                         // error_between(), null for the reference
  std::size_t model_bytes = 0;
  std::map<std::string, double> counters;
  nlohmann::json details;                       // RenderOutput::details; written only when not null
};

// A measured record; within_budget from the error and the case's budget.
nlohmann::json measured_record(const CaseContext& c, const Measurement& m);
// A variant that threw (or whose reference threw): "failed": true, "message", not within budget.
nlohmann::json failed_record(const CaseContext& c, const std::string& variant, bool peer, const std::string& message);

}  // namespace fcv
