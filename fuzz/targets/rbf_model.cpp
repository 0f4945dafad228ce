// RBF model JSON (reference/rbf/rbf_model.h read_model; CONTRACT.md "RBF model files"). A model
// read must validate and evaluate to a finite value or an InputError-free answer at its first centre.
#include "common/fuzz_io.h"
#include "reference/rbf/rbf_model.h"

#include <cmath>

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  using namespace fcv;
  const auto path = fuzz::write_input("in.model.json", {reinterpret_cast<const char*>(data), size});
  fuzz::run_contract([&] {
    const rbf::Model m = rbf::read_model(path);
    try {
      m.validate("fuzz");
    } catch (const InputError& e) {
      std::fprintf(stderr, "fcv-fuzz: read_model returned a model that validate() rejects: %s\n", e.what());
      std::abort();
    }
    if (m.size() && m.size() <= 4096) (void)m.evaluate(m.centers.front());  // UBSan/ASan watch the evaluation
    (void)rbf::to_json(m).dump();
  });
  return 0;
}
