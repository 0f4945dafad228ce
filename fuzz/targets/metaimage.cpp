// MetaImage. With kSplit the input is "<.mhd header>" kSplit "<data>" (in.mhd + in.raw; the
// seeds say "ElementDataFile = in.raw", and a CompressedData header gets the data as they are);
// without, an .mha file (ElementDataFile = LOCAL, data after the header).
#include "common/check_data.h"
#include "common/fuzz_io.h"
#include "datasets/readers.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  using namespace fcv;
  fuzz::clear_scratch();
  bool two = false;
  const auto [header, raw] = fuzz::split_input({reinterpret_cast<const char*>(data), size}, two);
  std::filesystem::path path;
  if (two) {
    path = fuzz::write_input("in.mhd", header);
    fuzz::write_input("in.raw", raw);
  } else {
    path = fuzz::write_input("in.mha", header);
  }
  fuzz::run_contract([&] { fuzz::check_data(read_metaimage(path, VoxelKind::Scalars)); });
  return 0;
}
