// read_vtk_xml (datasets/readers.h) on the input as one .vti file, read as scalars and as labels.
#include "common/check_data.h"
#include "common/fuzz_io.h"
#include "datasets/readers.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  using namespace fcv;
  const auto path = fuzz::write_input("in.vti", {reinterpret_cast<const char*>(data), size});
  fuzz::run_contract([&] { fuzz::check_data(read_vtk_xml(path, VoxelKind::Scalars)); });
  fuzz::run_contract([&] { fuzz::check_data(read_vtk_xml(path, VoxelKind::Labels)); });
  return 0;
}
