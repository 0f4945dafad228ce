// PLOT3D (binary, big-endian, single grid): "<xyz>" kSplit "<q>" as inxyz.bin + inq.bin, or the
// input alone as the xyz file (geometry only).
#include "common/check_data.h"
#include "common/fuzz_io.h"
#include "datasets/readers.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  using namespace fcv;
  fuzz::clear_scratch();
  bool two = false;
  const auto [xyz, q] = fuzz::split_input({reinterpret_cast<const char*>(data), size}, two);
  const auto xyz_path = fuzz::write_input("inxyz.bin", xyz);
  const std::filesystem::path q_path = two ? fuzz::write_input("inq.bin", q) : std::filesystem::path();
  fuzz::run_contract([&] { fuzz::check_data(Data(read_plot3d(xyz_path, q_path))); });
  return 0;
}
