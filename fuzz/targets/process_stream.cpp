// Processvis process streams (reference/processvis/process_model.h read_process_stream: a CSV
// time series, a time column and a column per sensor). The input is the CSV; the description is
// the bundled scenes/processvis/plant_process.json (12 sensors, two of them with a "column" of
// their own), parsed once. What comes back must be a valid object: finite, non-decreasing
// sample times, one series per sensor of one value per sample, and sample_at(t) an index whose
// time is the last at or before t (the first sample before the stream starts).
#include "common/fuzz_io.h"
#include "reference/processvis/process_model.h"

#include <cmath>

namespace {

using namespace fcv::processvis;

[[noreturn]] void bad(const char* what) {
  std::fprintf(stderr, "fcv-fuzz: read_process_stream returned an invalid object: %s\n", what);
  std::abort();
}

void check_stream(const ProcessStream& s, const ProcessDescription& d) {
  const std::size_t n = s.times.size();
  if (n == 0) bad("no samples");
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(s.times[i]) || (i > 0 && s.times[i] < s.times[i - 1])) bad("sample times not finite and non-decreasing");
  if (s.values.size() != d.sensors.size()) bad("not one series per sensor");
  for (const auto& v : s.values)
    if (v.size() != n) bad("a series has not one value per sample");
  for (const double t : {s.times.front() - 1, s.times.front(), 0.5 * (s.times.front() + s.times.back()), s.times.back(), s.times.back() + 1}) {
    const std::size_t i = s.sample_at(t);
    if (i >= n) bad("sample_at out of range");
    if (s.times[i] > t && i != 0) bad("sample_at: a sample after t");
    if (i + 1 < n && s.times[i + 1] <= t) bad("sample_at: not the last sample at or before t");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  using namespace fcv;
  static const ProcessDescription plant = read_process_description(std::filesystem::path(FCV_SOURCE_ROOT) / "scenes/processvis/plant_process.json");
  const auto path = fuzz::write_input("in.csv", {reinterpret_cast<const char*>(data), size});
  fuzz::run_contract([&] { check_stream(read_process_stream(path, plant), plant); });
  return 0;
}
