// Result files (bench/runner/results_file.h load_results: what `fcv compare` and the C++ side of
// `fcv report` read), then compared with themselves (compare_results, format_comparison).
#include "bench/runner/compare.h"
#include "bench/runner/results_file.h"
#include "common/fuzz_io.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  using namespace fcv;
  const auto path = fuzz::write_input("in.results.json", {reinterpret_cast<const char*>(data), size});
  fuzz::run_contract([&] {
    const nlohmann::json j = load_results(path);
    CompareThresholds t;
    const Comparison c = compare_results(j, j, t);
    (void)format_comparison(c, t);
    t.allow_cpu_change = true;
    (void)format_comparison(compare_results(j, j, t), t);
  });
  return 0;
}
