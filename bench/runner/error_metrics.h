// Error of a variant's output against the reference's (CONTRACT.md "Result files"), on one of
// the output kinds of bench/runner/output_kinds.h, and the error budget check.
// Non-finite output values never pass: a record with any carries "nonfinite" and fails.
#pragma once
#include "bench/runner/output_kinds.h"
#include "core/registry.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace fcv {

// Every metric name an error object may hold, over all output kinds (budget keys are
// "<metric>_min" / "<metric>_max").
const std::vector<std::string>& error_metric_names();
std::string error_metric_list();

struct ErrorResult {
  const OutputKind* kind = nullptr;
  nlohmann::json values;           // metric name -> value; a NaN value is written as null
  NonFinite nonfinite;             // in the variant's output
  // The record's fields: "error" (values, plus "nonfinite" when there are any), "output",
  // "metrics" (each metric's unit and direction) and "primary_metric".
  void write_to(nlohmann::json& record) const;
};

// Compares on the first kind of `outputs` (the scene mode's list, core/registry.h ModeInfo;
// empty = output_kinds() order) that the reference's output holds. Throws InputError when the
// outputs cannot be compared (no output of that kind, sizes differ).
ErrorResult compare_outputs(const RenderOutput& reference, const RenderOutput& test, const std::vector<std::string>& outputs = {});
// compare_outputs(...).values
nlohmann::json error_between(const RenderOutput& reference, const RenderOutput& test);

// Budget entries whose metric is in `error` and is violated, as messages
// ("psnr_db 24.1 < psnr_db_min 30"). A metric that is null or not finite (NaN written as null)
// violates every bound on it; entries for metrics the error lacks are not checked. An error with
// "nonfinite" violates the budget whatever its entries.
std::vector<std::string> budget_violations(const nlohmann::json& error, const nlohmann::json& budget);

}  // namespace fcv
