// Suite files (bench/runner/suite.h load_suite): cases, overrides, sweeps, scenes inline or by
// path (relative paths resolve in the scratch folder; the seeds carry their scenes inline).
#include "bench/runner/suite.h"
#include "common/fuzz_io.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  using namespace fcv;
  const auto path = fuzz::write_input("in.suite.json", {reinterpret_cast<const char*>(data), size});
  fuzz::run_contract([&] { (void)load_suite(path); });
  return 0;
}
