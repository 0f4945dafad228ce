// gzip-encoded NRRD. The input is "<header>" kSplit "<payload>"; the payload's first byte picks
// what the data file holds: even, the rest of the payload gzip-compressed here (so that the
// reader sees a valid stream of fuzzed length and content); odd, the rest verbatim (a corrupt
// or truncated stream). Written as in.nhdr + in.raw.gz; without kSplit the input is an
// attached .nrrd whose data follow the header verbatim.
#include "common/check_data.h"
#include "common/fuzz_io.h"
#include "datasets/readers.h"

#include <zlib.h>

#include <string>

namespace {

std::string gzip(std::string_view bytes) {
  z_stream z{};
  if (deflateInit2(&z, 1, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) std::abort();
  std::string out(deflateBound(&z, uLong(bytes.size())) + 32, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  z.avail_in = uInt(bytes.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = uInt(out.size());
  if (deflate(&z, Z_FINISH) != Z_STREAM_END) std::abort();
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  using namespace fcv;
  fuzz::clear_scratch();
  bool two = false;
  const auto [header, payload] = fuzz::split_input({reinterpret_cast<const char*>(data), size}, two);
  std::filesystem::path path;
  if (two) {
    path = fuzz::write_input("in.nhdr", header);
    const bool verbatim = !payload.empty() && (payload[0] & 1);
    const std::string_view rest = payload.empty() ? payload : payload.substr(1);
    fuzz::write_input("in.raw.gz", verbatim ? std::string(rest) : gzip(rest));
  } else {
    path = fuzz::write_input("in.nrrd", header);
  }
  fuzz::run_contract([&] { fuzz::check_data(read_nrrd(path, VoxelKind::Scalars)); });
  return 0;
}
