// The netCDF classic header walk (netcdf_header.h). Section names below are those of the netCDF
// "File Format Specifications" (docs.unidata.ucar.edu/netcdf-c/current/file_format_specifications.html),
// grammar of "The NetCDF Classic Format Specification"; field sizes as netCDF 4.9 reads them
// (libsrc/v1hpg.c: v1h_get_size_t reads every NON_NEG and nelems as 8 bytes in CDF-5).
#include "datasets/src/netcdf_header.h"

#include "core/error.h"

#include <limits>
#include <string>
#include <vector>

namespace fcv {
namespace netcdf_walk {

// Tags of the header lists (grammar: NC_DIMENSION, NC_VARIABLE, NC_ATTRIBUTE; ABSENT is a zero tag).
constexpr std::uint32_t kTagDimension = 0x0A, kTagVariable = 0x0B, kTagAttribute = 0x0C;

// Bytes of one value of an nc_type (grammar: NC_BYTE = 1 .. NC_DOUBLE = 6; CDF-5 adds NC_UBYTE = 7,
// NC_USHORT, NC_UINT, NC_INT64, NC_UINT64 = 11); 0 for a type the format does not have.
int type_size(std::uint32_t type, bool cdf5) {
  switch (type) {
    case 1: case 2: return 1;  // NC_BYTE, NC_CHAR
    case 3: return 2;          // NC_SHORT
    case 4: case 5: return 4;  // NC_INT, NC_FLOAT
    case 6: return 8;          // NC_DOUBLE
    case 7: return cdf5 ? 1 : 0;       // NC_UBYTE
    case 8: return cdf5 ? 2 : 0;       // NC_USHORT
    case 9: return cdf5 ? 4 : 0;       // NC_UINT
    case 10: case 11: return cdf5 ? 8 : 0;  // NC_INT64, NC_UINT64
    default: return 0;
  }
}

std::uint64_t rounded_up_to_4(std::uint64_t n) { return n > std::numeric_limits<std::uint64_t>::max() - 3 ? n : (n + 3) / 4 * 4; }

std::uint64_t times(std::uint64_t a, std::uint64_t b) {
  std::uint64_t r = 0;
  return __builtin_mul_overflow(a, b, &r) ? std::numeric_limits<std::uint64_t>::max() : r;
}

class Walk {
 public:
  Walk(const std::filesystem::path& path, std::string_view bytes, NetcdfFormat format)
      : path_(path), bytes_(bytes), cdf5_(format == NetcdfFormat::Cdf5),
        size_bytes_(cdf5_ ? 8 : 4), offset_bytes_(format == NetcdfFormat::Cdf1 ? 4 : 8),
        label_(format == NetcdfFormat::Cdf1 ? "CDF-1" : format == NetcdfFormat::Cdf2 ? "CDF-2" : "CDF-5") {
    summary_.format = format;
  }

  NetcdfHeaderSummary run() {
    pos_ = 4;  // magic
    // numrecs = NON_NEG | STREAMING (all bits set)
    const std::uint64_t numrecs = integer(size_bytes_, "numrecs");
    if (numrecs != all_ones(size_bytes_)) non_negative(numrecs, "numrecs");
    // dim_list = ABSENT | NC_DIMENSION nelems [dim ...]; dim = name dim_length
    const std::uint64_t dims = list_header(kTagDimension, "dim_list", "dimensions", 2 * size_bytes_);
    for (std::uint64_t d = 0; d < dims; ++d) {
      const std::string what = "dimension " + std::to_string(d);
      const std::string name = read_name(what);
      dimension_lengths_.push_back(non_negative(integer(size_bytes_, what + " '" + name + "' dim_length"), what + " '" + name + "' dim_length"));
    }
    summary_.dimensions = dims;
    summary_.global_attributes = attributes("gatt_list", "global attribute");
    // var_list = ABSENT | NC_VARIABLE nelems [var ...];
    // var = name nelems [dimid ...] vatt_list nc_type vsize begin
    const std::uint64_t vars = list_header(kTagVariable, "var_list", "variables", 3 * size_bytes_ + 4 + 4 + size_bytes_ + offset_bytes_);
    for (std::uint64_t v = 0; v < vars; ++v) variable(v);
    summary_.variables = vars;
    summary_.header_bytes = pos_;
    return summary_;
  }

 private:
  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    fail_input(path_.string(), "netCDF header (" + label_ + "), " + field + " (byte " + std::to_string(field_at_) + "): " + what);
  }
  std::uint64_t left() const { return bytes_.size() - pos_; }
  static std::uint64_t all_ones(int n) { return n == 8 ? std::numeric_limits<std::uint64_t>::max() : 0xFFFFFFFFu; }

  // A big-endian integer of `n` bytes.
  std::uint64_t integer(int n, const std::string& field) {
    field_at_ = pos_;
    if (left() < std::uint64_t(n))
      fail(field, "the file ends; expected a " + std::to_string(8 * n) + "-bit integer");
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v = v << 8 | static_cast<unsigned char>(bytes_[pos_ + std::size_t(i)]);
    pos_ += std::size_t(n);
    return v;
  }
  // NON_NEG: a non-negative INT (CDF-1, CDF-2) or INT64 (CDF-5).
  std::uint64_t non_negative(std::uint64_t v, const std::string& field) const {
    const std::uint64_t max = cdf5_ ? std::uint64_t(std::numeric_limits<std::int64_t>::max()) : std::uint64_t(std::numeric_limits<std::int32_t>::max());
    if (v > max) fail(field, std::to_string(v) + " is negative as the format's signed integer; expected NON_NEG");
    return v;
  }
  // `count` items of at least `each` bytes must fit in what is left.
  void fits(std::uint64_t count, std::uint64_t each, const std::string& field, const std::string& items) const {
    if (times(count, each) > left())
      fail(field, std::to_string(count) + " " + items + " need at least " + std::to_string(times(count, each)) + " bytes, the file has " +
                      std::to_string(left()) + " left");
  }
  // A list's tag and nelems; 0 for ABSENT (netCDF takes any tag with nelems 0).
  std::uint64_t list_header(std::uint32_t tag, const std::string& field, const std::string& items, std::uint64_t least_each) {
    const std::uint64_t found = integer(4, field + " tag");
    const std::uint64_t n = non_negative(integer(size_bytes_, field + " nelems"), field + " nelems");
    if (n == 0) return 0;
    if (found != tag)
      fail(field + " tag", "tag " + std::to_string(found) + " with " + std::to_string(n) + " elements, expected " + std::to_string(tag) +
                               " (" + (tag == kTagDimension ? "NC_DIMENSION" : tag == kTagVariable ? "NC_VARIABLE" : "NC_ATTRIBUTE") + ")");
    fits(n, least_each, field + " nelems", items);
    return n;
  }
  // name = nelems namestring (padded to 4 bytes)
  std::string read_name(const std::string& what) {
    const std::string field = what + " name";
    const std::uint64_t n = non_negative(integer(size_bytes_, field + " length"), field + " length");
    if (rounded_up_to_4(n) > left())
      fail(field, "a name of " + std::to_string(n) + " characters, the file has " + std::to_string(left()) + " bytes left");
    std::string name(bytes_.substr(pos_, std::size_t(n)));
    pos_ += std::size_t(rounded_up_to_4(n));
    return name.size() > 64 ? name.substr(0, 64) + "..." : name;
  }
  std::uint32_t nc_type(const std::string& field) {
    const std::uint64_t type = integer(4, field);
    if (type_size(std::uint32_t(type), cdf5_) == 0 || type > 0xFFFFFFFFu)
      fail(field, "nc_type " + std::to_string(type) + ", expected " +
                      (cdf5_ ? "1 to 11 (NC_BYTE .. NC_UINT64)" : "1 to 6 (NC_BYTE, NC_CHAR, NC_SHORT, NC_INT, NC_FLOAT, NC_DOUBLE)"));
    return std::uint32_t(type);
  }
  // att_list = ABSENT | NC_ATTRIBUTE nelems [attr ...]; attr = name nc_type nelems [values ...]
  std::uint64_t attributes(const std::string& list, const std::string& what) {
    const std::uint64_t n = list_header(kTagAttribute, list, "attributes", 2 * size_bytes_ + 4);
    for (std::uint64_t a = 0; a < n; ++a) {
      const std::string item = what + " " + std::to_string(a);
      const std::string name = read_name(item);
      const std::string field = item + " '" + name + "'";
      const std::uint32_t type = nc_type(field + " nc_type");
      const std::uint64_t values = non_negative(integer(size_bytes_, field + " nelems"), field + " nelems");
      const std::uint64_t value_bytes = rounded_up_to_4(times(values, std::uint64_t(type_size(type, cdf5_))));
      field_at_ = pos_;
      if (value_bytes > left())
        fail(field + " values", std::to_string(values) + " values of " + std::to_string(type_size(type, cdf5_)) + " bytes, the file has " +
                                    std::to_string(left()) + " bytes left");
      pos_ += std::size_t(value_bytes);
    }
    return n;
  }
  void variable(std::uint64_t v) {
    const std::string item = "variable " + std::to_string(v);
    const std::string name = read_name(item);
    const std::string field = item + " '" + name + "'";
    const std::uint64_t rank = non_negative(integer(size_bytes_, field + " nelems (rank)"), field + " nelems (rank)");
    fits(rank, std::uint64_t(size_bytes_), field + " nelems (rank)", "dimension ids");
    std::uint64_t values = 1;
    bool record = false;
    for (std::uint64_t i = 0; i < rank; ++i) {
      const std::uint64_t id = integer(size_bytes_, field + " dimid");
      if (id >= dimension_lengths_.size())
        fail(field + " dimid", "dimension id " + std::to_string(id) + ", expected one of the " + std::to_string(dimension_lengths_.size()) + " dimensions");
      const std::uint64_t length = dimension_lengths_[std::size_t(id)];
      if (length == 0 && i == 0) record = true;  // the record dimension: one slab per record, after the fixed data
      else values = times(values, length);
    }
    attributes(field + " vatt_list", field + " attribute");
    const std::uint32_t type = nc_type(field + " nc_type");
    non_negative(integer(size_bytes_, field + " vsize"), field + " vsize");
    const std::uint64_t begin = integer(offset_bytes_, field + " begin");
    if (offset_bytes_ == 8 && begin > std::uint64_t(std::numeric_limits<std::int64_t>::max()))
      fail(field + " begin", std::to_string(begin) + " is a negative OFFSET");
    if (begin > bytes_.size())
      fail(field + " begin", "the data start at byte " + std::to_string(begin) + ", beyond the end of the " + std::to_string(bytes_.size()) + "-byte file");
    // a fixed-size variable's data lie within the file (a record variable's slabs: not checked)
    const std::uint64_t data = times(values, std::uint64_t(type_size(type, cdf5_)));
    if (!record && data > bytes_.size() - begin)
      fail(field, "its data (" + std::to_string(values) + " values of " + std::to_string(type_size(type, cdf5_)) + " bytes from byte " +
                      std::to_string(begin) + ") run past the end of the " + std::to_string(bytes_.size()) + "-byte file");
  }

  const std::filesystem::path& path_;
  std::string_view bytes_;
  const bool cdf5_;
  const int size_bytes_;    // NON_NEG and nelems: 4 bytes, 8 in CDF-5
  const int offset_bytes_;  // OFFSET: 4 bytes in CDF-1, 8 in CDF-2 and CDF-5
  const std::string label_;
  std::size_t pos_ = 0;
  std::size_t field_at_ = 0;  // where the field being read starts (for messages)
  std::vector<std::uint64_t> dimension_lengths_;
  NetcdfHeaderSummary summary_;
};

}  // namespace netcdf_walk

NetcdfFormat netcdf_format(std::string_view bytes) {
  if (bytes.substr(0, 8) == std::string_view("\x89HDF\r\n\x1a\n", 8)) return NetcdfFormat::Hdf5;
  if (bytes.size() < 4 || bytes.substr(0, 3) != "CDF") return NetcdfFormat::Unknown;
  switch (bytes[3]) {
    case '\x01': return NetcdfFormat::Cdf1;
    case '\x02': return NetcdfFormat::Cdf2;
    case '\x05': return NetcdfFormat::Cdf5;
    default: return NetcdfFormat::Unknown;
  }
}

NetcdfHeaderSummary check_netcdf_classic_header(const std::filesystem::path& path, std::string_view bytes) {
  const NetcdfFormat format = netcdf_format(bytes);
  if (format == NetcdfFormat::Hdf5 || format == NetcdfFormat::Unknown) {
    NetcdfHeaderSummary unwalked;
    unwalked.format = format;
    return unwalked;
  }
  return netcdf_walk::Walk(path, bytes, format).run();
}

}  // namespace fcv
