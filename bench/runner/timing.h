// Frame timing: one frame on the steady clock, and the statistics of a set of frames.
#pragma once
#include "core/registry.h"

#include <nlohmann/json.hpp>

#include <vector>

namespace fcv {

struct TimeStats {
  double median = 0, min = 0, max = 0;  // milliseconds
  int runs = 0;
};

// Renders one frame into `out` and returns its time in milliseconds.
double time_frame(Variant& variant, RenderOutput& out);
// Median (mean of the middle two for an even count), min, max. Empty samples give runs 0.
TimeStats time_stats(std::vector<double> samples_ms);
// {"median", "min", "max", "runs"} as in a result record.
nlohmann::json to_json(const TimeStats& t);

}  // namespace fcv
