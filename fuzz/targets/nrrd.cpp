// NRRD with attached data (.nrrd): header, blank line, raw samples. Read as scalars and as labels.
#include "common/check_data.h"
#include "common/fuzz_io.h"
#include "datasets/readers.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  using namespace fcv;
  const auto path = fuzz::write_input("in.nrrd", {reinterpret_cast<const char*>(data), size});
  fuzz::run_contract([&] { fuzz::check_data(read_nrrd(path, VoxelKind::Scalars)); });
  fuzz::run_contract([&] { fuzz::check_data(read_nrrd(path, VoxelKind::Labels)); });
  return 0;
}
