// Error of a variant's output against the reference's (CONTRACT.md "Result files"), as the
// JSON object of a result record, and the error budget check.
//  - images: rmse, psnr_db (999 for identical images), ssim, max_abs (core/metrics.h);
//  - fields (RBF, RenderOutput::field): rms_rel, max_rel and mean_rel (mean |error|), relative
//    to the value range of the reference field, plus rmse and max_abs in the field's units.
#pragma once
#include "core/registry.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace fcv {

// Every metric name an error object may hold (budget keys are "<metric>_min" / "<metric>_max").
const std::vector<std::string>& error_metric_names();
std::string error_metric_list();

// Throws InputError when the outputs cannot be compared (no image, sizes differ).
nlohmann::json error_between(const RenderOutput& reference, const RenderOutput& test);

// Budget entries whose metric is in `error` and is violated, as messages
// ("psnr_db 24.1 < psnr_db_min 30"); entries for metrics the error lacks are not checked.
std::vector<std::string> budget_violations(const nlohmann::json& error, const nlohmann::json& budget);

// PSNR as written to JSON: 999 stands for identical images (+inf).
constexpr double kPsnrIdentical = 999;

}  // namespace fcv
