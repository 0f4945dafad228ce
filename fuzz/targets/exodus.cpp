// ExodusII through fcv's reader (read_exodus: VTK's vtkExodusIIReader, netCDF/HDF5 underneath).
#include "common/check_data.h"
#include "common/fuzz_io.h"
#include "datasets/readers.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  using namespace fcv;
  const auto path = fuzz::write_input("in.exo", {reinterpret_cast<const char*>(data), size});
  fuzz::run_contract([&] { fuzz::check_data(Data(read_exodus(path))); });
  return 0;
}
