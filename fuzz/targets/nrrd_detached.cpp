// NRRD with a detached header: the input is "<header>" kSplit "<data>", written as in.nhdr and
// in.raw (the seeds' headers say "data file: in.raw"; any other name is fuzzed as well).
#include "common/check_data.h"
#include "common/fuzz_io.h"
#include "datasets/readers.h"

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  using namespace fcv;
  fuzz::clear_scratch();
  bool two = false;
  const auto [header, raw] = fuzz::split_input({reinterpret_cast<const char*>(data), size}, two);
  const auto path = fuzz::write_input("in.nhdr", header);
  if (two) fuzz::write_input("in.raw", raw);
  fuzz::run_contract([&] { fuzz::check_data(read_nrrd(path, VoxelKind::Scalars)); });
  return 0;
}
