#include "bench/runner/timing.h"

#include "bench/runner/instructions.h"

#include <algorithm>
#include <chrono>

namespace fcv {

double time_frame(Variant& variant, RenderOutput& out) {
  const auto t0 = std::chrono::steady_clock::now();
  {
    const CountedFrame counted;  // instructions of this frame, when asked (bench/runner/instructions.h)
    out = variant.render();
  }
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

TimeStats time_stats(std::vector<double> samples_ms) {
  TimeStats t;
  t.runs = int(samples_ms.size());
  if (samples_ms.empty()) return t;
  std::sort(samples_ms.begin(), samples_ms.end());
  const std::size_t n = samples_ms.size();
  t.median = n % 2 ? samples_ms[n / 2] : 0.5 * (samples_ms[n / 2 - 1] + samples_ms[n / 2]);
  t.min = samples_ms.front();
  t.max = samples_ms.back();
  return t;
}

nlohmann::json to_json(const TimeStats& t) {
  return {{"median", t.median}, {"min", t.min}, {"max", t.max}, {"runs", t.runs}};
}

}  // namespace fcv
