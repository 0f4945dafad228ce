// NRRD reader and writer, written here rather than taken from teem: teem's errors are generic
// ("trouble reading"), and fcv's contract wants every error to name the file, the field and the
// line, with exact checks (raw data shorter *or longer* than sizes × type, NaN/Inf samples).
// Supported: 3-D, the NRRD numeric types fcv holds, detached (.nhdr) or attached (.nrrd) data,
// encoding raw (gzip only when built with zlib: FCV_WITH_ZLIB), line skip, byte skip (-1 too).
#include "core/error.h"
#include "core/files.h"
#include "core/text.h"
#include "datasets/readers.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#if defined(FCV_WITH_ZLIB)
#include <zlib.h>
#endif

namespace fcv {
namespace {

namespace fs = std::filesystem;

// One "field: value" line of the header.
struct Field {
  std::string value;
  int line = 0;
};

// The header as read: fields by name, plus where the header ended in the file.
struct Header {
  fs::path file;
  std::map<std::string, Field> fields;
  std::uint64_t data_offset = 0;  // attached data: first byte after the blank line

  const Field* get(const std::string& name) const {
    auto it = fields.find(name);
    return it == fields.end() ? nullptr : &it->second;
  }
  [[noreturn]] void fail(const Field& f, const std::string& name, const std::string& what) const {
    fail_input(file.string(), "field '" + name + "' (line " + std::to_string(f.line) + "): " + what);
  }
  [[noreturn]] void fail_missing(const std::string& name, const std::string& what) const {
    fail_input(file.string(), "field '" + name + "' is missing: " + what);
  }
};

// Fields that carry no information fcv uses; accepted and ignored.
const char* const kIgnoredFields[] = {
    "content", "kinds", "space", "space dimension", "space units", "units", "labels", "centers", "centerings",
    "thicknesses", "axis mins", "axismins", "axis maxs", "axismaxs", "min", "max", "old min", "oldmin",
    "old max", "oldmax", "sample units", "sampleunits", "measurement frame", "block size", "blocksize", "number"};

Header parse_header(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::error_code exists_error;  // non-throwing: an over-long path is "no such file", not a filesystem_error
  if (!in) fail_input(path.string(), fs::exists(path, exists_error) ? "cannot read file" : "no such file");
  Header h;
  h.file = path;
  std::string line;
  int line_no = 0;
  if (!std::getline(in, line)) fail_input(path.string(), "empty file, expected an NRRD header starting with 'NRRD000x'");
  ++line_no;
  line = trim(line);
  if (line.size() != 8 || line.rfind("NRRD000", 0) != 0 || line[7] < '1' || line[7] > '5')
    fail_input(path.string(), "line 1: expected the magic 'NRRD0001' .. 'NRRD0005', found '" + line.substr(0, 40) + "'");
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) break;  // end of header; attached data follows
    if (line[0] == '#') continue;
    if (line.find(":=") != std::string::npos) continue;  // key/value pairs: free-form metadata
    const auto colon = line.find(": ");
    if (colon == std::string::npos)
      fail_input(path.string(), "line " + std::to_string(line_no) + ": expected 'field: value', found '" + line + "'");
    const std::string name = lower(trim(line.substr(0, colon)));
    const std::string value = trim(line.substr(colon + 2));
    if (h.fields.count(name))
      fail_input(path.string(), "field '" + name + "' (line " + std::to_string(line_no) + "): given twice (first on line " +
                                    std::to_string(h.fields[name].line) + ")");
    h.fields[name] = Field{value, line_no};
  }
  h.data_offset = in.eof() ? std::uint64_t(fs::file_size(path)) : std::uint64_t(in.tellg());
  return h;
}

struct TypeName {
  const char* name;
  ValueType type;
};
const TypeName kTypes[] = {
    {"signed char", ValueType::Int8}, {"int8", ValueType::Int8}, {"int8_t", ValueType::Int8},
    {"uchar", ValueType::UInt8}, {"unsigned char", ValueType::UInt8}, {"uint8", ValueType::UInt8},
    {"uint8_t", ValueType::UInt8}, {"short", ValueType::Int16}, {"short int", ValueType::Int16},
    {"signed short", ValueType::Int16}, {"signed short int", ValueType::Int16}, {"int16", ValueType::Int16},
    {"int16_t", ValueType::Int16}, {"ushort", ValueType::UInt16}, {"unsigned short", ValueType::UInt16},
    {"unsigned short int", ValueType::UInt16}, {"uint16", ValueType::UInt16}, {"uint16_t", ValueType::UInt16},
    {"int", ValueType::Int32}, {"signed int", ValueType::Int32}, {"int32", ValueType::Int32},
    {"int32_t", ValueType::Int32}, {"uint", ValueType::UInt32}, {"unsigned int", ValueType::UInt32},
    {"uint32", ValueType::UInt32}, {"uint32_t", ValueType::UInt32}, {"float", ValueType::Float32},
    {"double", ValueType::Float64}};

ValueType parse_type(const Header& h) {
  const Field* f = h.get("type");
  if (!f) h.fail_missing("type", "expected one of uint8, int8, uint16, int16, uint32, int32, float, double");
  const std::string v = lower(f->value);
  for (const auto& t : kTypes)
    if (v == t.name) return t.type;
  if (v.find("long") != std::string::npos || v.find("64") != std::string::npos)
    h.fail(*f, "type", "64-bit integer type '" + f->value + "' is not supported (fcv holds up to 32-bit integers)");
  h.fail(*f, "type", "unknown type '" + f->value + "', expected one of uint8, int8, uint16, int16, uint32, int32, float, double");
}

std::vector<std::string> split_words(const std::string& s) {
  std::istringstream ss(s);
  std::vector<std::string> out;
  for (std::string w; ss >> w;) out.push_back(w);
  return out;
}

std::optional<double> parse_double(const std::string& s) {
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

std::optional<long long> parse_integer(const std::string& s) {
  long long v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

std::array<int, 3> parse_sizes(const Header& h) {
  const Field* f = h.get("sizes");
  if (!f) h.fail_missing("sizes", "expected three positive integers");
  const auto words = split_words(f->value);
  if (words.size() != 3) h.fail(*f, "sizes", "expected 3 sizes (dimension 3), found " + std::to_string(words.size()));
  std::array<int, 3> dims{};
  for (int a = 0; a < 3; ++a) {
    const auto v = parse_integer(words[a]);
    if (!v) h.fail(*f, "sizes", "size " + std::to_string(a) + " '" + words[a] + "' is not an integer");
    if (*v <= 0) h.fail(*f, "sizes", "size " + std::to_string(a) + " is " + words[a] + ", expected a positive integer");
    if (*v > std::numeric_limits<int>::max())
      h.fail(*f, "sizes", "size " + std::to_string(a) + " is " + words[a] + ", more than " +
                              std::to_string(std::numeric_limits<int>::max()));
    dims[a] = int(*v);
  }
  return dims;
}

// "(1,0,0)" -> {1, 0, 0}
std::optional<Eigen::Vector3d> parse_vector(const std::string& s) {
  if (s.size() < 2 || s.front() != '(' || s.back() != ')') return std::nullopt;
  std::string inner = s.substr(1, s.size() - 2);
  Eigen::Vector3d v;
  int n = 0;
  std::size_t start = 0;
  while (true) {
    const auto comma = inner.find(',', start);
    const std::string part = trim(inner.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    const auto d = parse_double(part);
    if (!d || n >= 3) return std::nullopt;
    v[n++] = *d;
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (n != 3) return std::nullopt;
  return v;
}

// Splits "(a,b,c) (d,e,f)" into its parenthesised groups (spaces inside groups allowed).
std::vector<std::string> split_vectors(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  for (char c : s) {
    if (c == '(') ++depth;
    if (depth > 0) cur += c;
    else if (!std::isspace(static_cast<unsigned char>(c))) cur += c;  // e.g. "none"
    else if (!cur.empty()) {
      out.push_back(cur);
      cur.clear();
    }
    if (c == ')') {
      --depth;
      if (depth == 0) {
        out.push_back(cur);
        cur.clear();
      }
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

Eigen::Vector3d parse_spacing(const Header& h) {
  const Field* spacings = h.get("spacings");
  const Field* directions = h.get("space directions");
  if (spacings && directions)
    h.fail(*directions, "space directions", "both 'spacings' (line " + std::to_string(spacings->line) +
                                                ") and 'space directions' are given; NRRD allows only one");
  Eigen::Vector3d spacing(1, 1, 1);
  if (spacings) {
    const auto words = split_words(spacings->value);
    if (words.size() != 3) h.fail(*spacings, "spacings", "expected 3 spacings, found " + std::to_string(words.size()));
    for (int a = 0; a < 3; ++a) {
      const auto v = parse_double(words[a]);
      if (!v || !std::isfinite(*v) || *v <= 0)
        h.fail(*spacings, "spacings", "spacing " + std::to_string(a) + " is '" + words[a] + "', expected a positive number");
      spacing[a] = *v;
    }
  } else if (directions) {
    const auto groups = split_vectors(directions->value);
    if (groups.size() != 3)
      h.fail(*directions, "space directions", "expected 3 vectors like (1,0,0), found " + std::to_string(groups.size()));
    for (int a = 0; a < 3; ++a) {
      const auto v = parse_vector(groups[a]);
      if (!v || !v->allFinite())
        h.fail(*directions, "space directions", "vector " + std::to_string(a) + " '" + groups[a] + "' is not (x,y,z)");
      for (int b = 0; b < 3; ++b) {
        if (b != a && (*v)[b] != 0)
          h.fail(*directions, "space directions", "vector " + std::to_string(a) + " " + groups[a] +
                                                      " is not axis-aligned; fcv needs a diagonal (axis-aligned, unrotated) grid");
      }
      if ((*v)[a] <= 0)
        h.fail(*directions, "space directions", "vector " + std::to_string(a) + " " + groups[a] +
                                                    " has a non-positive length along its axis; expected a positive spacing");
      spacing[a] = (*v)[a];
    }
  }
  return spacing;
}

Eigen::Vector3d parse_origin(const Header& h) {
  const Field* f = h.get("space origin");
  if (!f) return Eigen::Vector3d::Zero();
  const auto v = parse_vector(f->value);
  if (!v || !v->allFinite()) h.fail(*f, "space origin", "expected (x,y,z) with finite numbers, found '" + f->value + "'");
  return *v;
}

enum class Encoding { Raw, Gzip };

// Deflate's largest expansion is about 1032:1 (zlib's technical notes); 1100 leaves room for gzip framing.
constexpr std::uint64_t kMaxDeflateRatio = 1100;

struct Layout {
  ValueType type = ValueType::UInt8;
  std::array<int, 3> dims{};
  Grid grid;
  bool big_endian = false;
  Encoding encoding = Encoding::Raw;
  fs::path data_file;
  bool attached = false;
  long long line_skip = 0;
  long long byte_skip = 0;  // -1: the data are the last bytes of the file (raw only)
  std::uint64_t data_bytes = 0;
};

Layout parse_layout(const Header& h) {
  for (const auto& entry : h.fields) {
    // (no structured binding: clang 14, the fuzz preset's compiler, cannot capture one in the lambdas below)
    const std::string& name = entry.first;
    const Field& field = entry.second;
    static const char* const known[] = {"type", "dimension", "sizes", "spacings", "space directions", "space origin",
                                        "endian", "encoding", "data file", "datafile", "line skip", "lineskip",
                                        "byte skip", "byteskip"};
    if (std::find_if(std::begin(known), std::end(known), [&](const char* k) { return name == k; }) != std::end(known)) continue;
    if (std::find_if(std::begin(kIgnoredFields), std::end(kIgnoredFields), [&](const char* k) { return name == k; }) !=
        std::end(kIgnoredFields))
      continue;
    h.fail(field, name, "unknown NRRD field");
  }
  Layout l;
  l.type = parse_type(h);
  const Field* dim = h.get("dimension");
  if (!dim) h.fail_missing("dimension", "expected 3");
  if (dim->value != "3") h.fail(*dim, "dimension", "is " + dim->value + ", fcv reads 3-D volumes only (expected 3)");
  l.dims = parse_sizes(h);
  l.grid.dims = l.dims;
  l.grid.spacing = parse_spacing(h);
  l.grid.origin = parse_origin(h);

  const Field* enc = h.get("encoding");
  if (!enc) h.fail_missing("encoding", "expected raw or gzip");
  const std::string e = lower(enc->value);
  if (e == "raw") l.encoding = Encoding::Raw;
  else if (e == "gzip" || e == "gz") l.encoding = Encoding::Gzip;
  else h.fail(*enc, "encoding", "'" + enc->value + "' is not supported, expected raw or gzip");
#if !defined(FCV_WITH_ZLIB)
  if (l.encoding == Encoding::Gzip)
    h.fail(*enc, "encoding", "gzip data need a build with zlib (FCV_WITH_ZLIB); decompress first, e.g. "
                             "'unu save -e raw -f nrrd -i FILE -o OUT.nhdr'");
#endif

  const Field* endian = h.get("endian");
  if (endian) {
    const std::string v = lower(endian->value);
    if (v == "big") l.big_endian = true;
    else if (v != "little") h.fail(*endian, "endian", "'" + endian->value + "', expected little or big");
  } else if (byte_size(l.type) > 1) {
    h.fail_missing("endian", std::string("type ") + to_string(l.type) + " has more than one byte per sample, expected 'little' or 'big'");
  }

  const Field* df = h.get("data file");
  if (!df) df = h.get("datafile");
  if (df) {
    if (df->value.rfind("LIST", 0) == 0 || df->value.find('%') != std::string::npos)
      h.fail(*df, "data file", "lists of data files are not supported, expected one file name");
    fs::path p = df->value;
    l.data_file = p.is_absolute() ? p : h.file.parent_path() / p;
  } else {
    l.attached = true;
    l.data_file = h.file;
  }
  for (const char* name : {"line skip", "lineskip", "byte skip", "byteskip"}) {
    const Field* f = h.get(name);
    if (!f) continue;
    const auto v = parse_integer(f->value);
    const bool bytes = std::string(name).find("byte") != std::string::npos;
    if (!v || *v < (bytes ? -1 : 0))
      h.fail(*f, name, "'" + f->value + "', expected a non-negative integer" + (bytes ? " or -1" : ""));
    if (bytes && *v == -1 && l.encoding != Encoding::Raw) h.fail(*f, name, "-1 is allowed with raw encoding only");
    (bytes ? l.byte_skip : l.line_skip) = *v;
  }

  // sizes × type, checked for overflow and against the machine's memory (the data are held as
  // float, so the larger of the two sizes counts).
  const Field* sizes = h.get("sizes");
  std::uint64_t voxels = 1;
  for (int d : l.dims)
    if (__builtin_mul_overflow(voxels, std::uint64_t(d), &voxels))
      h.fail(*sizes, "sizes", "the product of the sizes overflows 64 bits");
  std::uint64_t held = 0;
  if (__builtin_mul_overflow(voxels, std::uint64_t(std::max<std::size_t>(byte_size(l.type), sizeof(float))), &held) ||
      __builtin_mul_overflow(voxels, std::uint64_t(byte_size(l.type)), &l.data_bytes))
    h.fail(*sizes, "sizes", "sizes × type size overflows 64 bits");
  const std::uint64_t memory = physical_memory_bytes();
  if (held > memory)
    h.fail(*sizes, "sizes", std::to_string(voxels) + " voxels need " + std::to_string(held) + " bytes (" + human_bytes(double(held)) +
                                "), more than this machine's memory of " + std::to_string(memory) + " bytes");
  return l;
}

// The raw sample bytes, exactly l.data_bytes of them, or an InputError saying what is wrong.
std::vector<char> read_data_bytes(const Header& h, const Layout& l) {
  const std::string where = l.data_file.string() + " (data file of " + h.file.string() + ")";
  std::error_code exists_error;  // non-throwing: an over-long "data file" name is a missing file, not a filesystem_error
  if (!fs::exists(l.data_file, exists_error)) fail_input(h.file.string(), "data file '" + l.data_file.string() + "' does not exist");
  if (!fs::is_regular_file(l.data_file))  // a folder or a device: fs::file_size below would throw filesystem_error
    fail_input(h.file.string(), "data file '" + l.data_file.string() + "' is not a regular file");
  std::ifstream in(l.data_file, std::ios::binary);
  if (!in) fail_input(where, "cannot read file");
  std::uint64_t start = l.attached ? h.data_offset : 0;
  if (l.line_skip > 0) {
    in.seekg(std::streamoff(start));
    std::string skipped;
    for (long long i = 0; i < l.line_skip; ++i)
      if (!std::getline(in, skipped)) fail_input(where, "has fewer lines than 'line skip' " + std::to_string(l.line_skip));
    start = std::uint64_t(in.tellg());
  }
  const std::uint64_t file_bytes = fs::file_size(l.data_file);
  if (l.encoding == Encoding::Gzip && l.data_bytes / kMaxDeflateRatio > (file_bytes > start ? file_bytes - start : 0) + 64)
    // Checked before allocating: deflate expands at most ~1032:1, so a header claiming more than
    // that of its stream (a few bytes claiming gigabytes) is short, whatever the stream holds.
    fail_input(where, "is too short: " + std::to_string(file_bytes > start ? file_bytes - start : 0) +
                          " bytes of gzip data cannot decompress to the " + std::to_string(l.data_bytes) + " bytes sizes × type need");
  std::vector<char> data;
  if (l.encoding == Encoding::Raw) {
    if (l.byte_skip == -1) {
      if (file_bytes < start + l.data_bytes)
        fail_input(where, "has " + std::to_string(file_bytes - start) + " data bytes, sizes × type need " + std::to_string(l.data_bytes));
      start = file_bytes - l.data_bytes;
    } else {
      start += std::uint64_t(l.byte_skip);
      const std::uint64_t have = file_bytes > start ? file_bytes - start : 0;
      if (have != l.data_bytes)
        fail_input(where, std::string(have < l.data_bytes ? "is too short" : "is too long") + ": it has " + std::to_string(have) +
                              " data bytes" + (start ? " after skipping " + std::to_string(start) : std::string()) +
                              ", sizes × type = " + std::to_string(l.dims[0]) + "×" + std::to_string(l.dims[1]) + "×" +
                              std::to_string(l.dims[2]) + "×" + std::to_string(byte_size(l.type)) + " need exactly " +
                              std::to_string(l.data_bytes) + " bytes");
    }
    data.resize(l.data_bytes);  // only now: the file holds exactly that many bytes
    in.seekg(std::streamoff(start));
    in.read(data.data(), std::streamsize(data.size()));
    if (!in) fail_input(where, "read failed after " + std::to_string(in.gcount()) + " bytes");
    return data;
  }
#if defined(FCV_WITH_ZLIB)
  in.close();
  gzFile gz = gzopen(l.data_file.c_str(), "rb");
  if (!gz) fail_input(where, "cannot open gzip data");
  if (start && gzseek(gz, z_off_t(start), SEEK_SET) < 0) {
    gzclose(gz);
    fail_input(where, "cannot skip to the gzip data");
  }
  data.resize(l.data_bytes);
  std::uint64_t got = 0;
  while (got < l.data_bytes) {
    const unsigned chunk = unsigned(std::min<std::uint64_t>(l.data_bytes - got, 1u << 30));
    const int n = gzread(gz, data.data() + got, chunk);
    if (n <= 0) break;
    got += std::uint64_t(n);
  }
  char extra;
  const bool longer = got == l.data_bytes && gzread(gz, &extra, 1) > 0;
  gzclose(gz);
  if (l.byte_skip > 0) {
    // byte skip applies to the decompressed stream
    fail_input(where, "'byte skip' with gzip encoding is not supported");
  }
  if (got < l.data_bytes)
    fail_input(where, "is too short: it decompresses to " + std::to_string(got) + " bytes, sizes × type need " + std::to_string(l.data_bytes));
  if (longer) fail_input(where, "is too long: it decompresses to more than the " + std::to_string(l.data_bytes) + " bytes sizes × type need");
  return data;
#else
  fail_input(where, "gzip encoding is not supported by this build");
#endif
}

template <typename T>
T load_sample(const char* p, bool swap) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  if (swap) {
    if constexpr (sizeof(T) == 2) {
      std::uint16_t u;
      std::memcpy(&u, &v, 2);
      u = __builtin_bswap16(u);
      std::memcpy(&v, &u, 2);
    } else if constexpr (sizeof(T) == 4) {
      std::uint32_t u;
      std::memcpy(&u, &v, 4);
      u = __builtin_bswap32(u);
      std::memcpy(&v, &u, 4);
    } else if constexpr (sizeof(T) == 8) {
      std::uint64_t u;
      std::memcpy(&u, &v, 8);
      u = __builtin_bswap64(u);
      std::memcpy(&v, &u, 8);
    }
  }
  return v;
}

template <typename T>
void decode_as(const std::vector<char>& bytes, bool swap, std::vector<float>& out) {
  const std::size_t n = bytes.size() / sizeof(T);
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = float(load_sample<T>(bytes.data() + i * sizeof(T), swap));
}

std::vector<float> decode_samples(const std::vector<char>& bytes, ValueType type, bool big_endian) {
  const bool swap = big_endian != (std::endian::native == std::endian::big);
  std::vector<float> out;
  switch (type) {
    case ValueType::UInt8: decode_as<std::uint8_t>(bytes, swap, out); break;
    case ValueType::Int8: decode_as<std::int8_t>(bytes, swap, out); break;
    case ValueType::UInt16: decode_as<std::uint16_t>(bytes, swap, out); break;
    case ValueType::Int16: decode_as<std::int16_t>(bytes, swap, out); break;
    case ValueType::UInt32: decode_as<std::uint32_t>(bytes, swap, out); break;
    case ValueType::Int32: decode_as<std::int32_t>(bytes, swap, out); break;
    case ValueType::Float32: decode_as<float>(bytes, swap, out); break;
    case ValueType::Float64: decode_as<double>(bytes, swap, out); break;
  }
  return out;
}

// NRRD's name for a value type, as written by write_nhdr.
const char* nrrd_type_name(ValueType t) {
  switch (t) {
    case ValueType::UInt8: return "uint8";
    case ValueType::Int8: return "int8";
    case ValueType::UInt16: return "uint16";
    case ValueType::Int16: return "int16";
    case ValueType::UInt32: return "uint32";
    case ValueType::Int32: return "int32";
    case ValueType::Float32: return "float";
    case ValueType::Float64: return "double";
  }
  return "?";
}

template <typename T>
void append_samples(const std::vector<float>& values, std::string& out) {
  out.resize(values.size() * sizeof(T));
  for (std::size_t i = 0; i < values.size(); ++i) {
    const T v = T(values[i]);
    std::memcpy(out.data() + i * sizeof(T), &v, sizeof(T));
  }
}

// The samples in `type`, little-endian (fcv runs on little-endian machines only).
std::string encode_samples(const std::vector<float>& values, ValueType type) {
  static_assert(std::endian::native == std::endian::little, "write_nhdr assumes a little-endian machine");
  std::string out;
  switch (type) {
    case ValueType::UInt8: append_samples<std::uint8_t>(values, out); break;
    case ValueType::Int8: append_samples<std::int8_t>(values, out); break;
    case ValueType::UInt16: append_samples<std::uint16_t>(values, out); break;
    case ValueType::Int16: append_samples<std::int16_t>(values, out); break;
    case ValueType::UInt32: append_samples<std::uint32_t>(values, out); break;
    case ValueType::Int32: append_samples<std::int32_t>(values, out); break;
    case ValueType::Float32: append_samples<float>(values, out); break;
    case ValueType::Float64: append_samples<double>(values, out); break;
  }
  return out;
}

std::string format_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

void write_nhdr_samples(const std::string& name, const Grid& grid, ValueType type, const std::vector<float>& values,
                        const fs::path& path) {
  if (path.extension() != ".nhdr") fail_input(path.string(), "expected a .nhdr file name");
  const fs::path raw = fs::path(path).replace_extension(".raw");
  const std::string bytes = encode_samples(values, type);
  std::ostringstream header;
  header << "NRRD0004\n# written by fcv " << FCV_VERSION << (name.empty() ? "" : " from " + name) << "\n"
         << "type: " << nrrd_type_name(type) << "\n"
         << "dimension: 3\n"
         << "sizes: " << grid.dims[0] << " " << grid.dims[1] << " " << grid.dims[2] << "\n"
         << "spacings: " << format_number(grid.spacing.x()) << " " << format_number(grid.spacing.y()) << " "
         << format_number(grid.spacing.z()) << "\n";
  // 'space origin' needs a 'space' field and 'space directions' instead of 'spacings';
  // a non-zero origin is kept in that form.
  if (!grid.origin.isZero()) {
    header.str("");
    header << "NRRD0004\n# written by fcv " << FCV_VERSION << (name.empty() ? "" : " from " + name) << "\n"
           << "type: " << nrrd_type_name(type) << "\n"
           << "dimension: 3\n"
           << "space dimension: 3\n"
           << "sizes: " << grid.dims[0] << " " << grid.dims[1] << " " << grid.dims[2] << "\n"
           << "space directions: (" << format_number(grid.spacing.x()) << ",0,0) (0," << format_number(grid.spacing.y())
           << ",0) (0,0," << format_number(grid.spacing.z()) << ")\n"
           << "space origin: (" << format_number(grid.origin.x()) << "," << format_number(grid.origin.y()) << ","
           << format_number(grid.origin.z()) << ")\n";
  }
  header << "endian: little\n"
         << "encoding: raw\n"
         << "data file: " << raw.filename().string() << "\n";
  // The raw file first, then the header; if the header fails the raw file is removed again.
  write_atomically(raw, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    out.close();
    if (!out) fail_input(raw.string(), "cannot write file");
  });
  try {
    write_text_atomically(path, header.str());
  } catch (...) {
    std::error_code ec;
    fs::remove(raw, ec);
    throw;
  }
}

}  // namespace

Data read_nrrd(const fs::path& path, VoxelKind kind) {
  const Header header = parse_header(path);
  const Layout layout = parse_layout(header);
  const std::vector<char> bytes = read_data_bytes(header, layout);
  Volume volume;
  volume.name = path.stem().string();
  volume.grid = layout.grid;
  volume.source_type = layout.type;
  volume.values = decode_samples(bytes, layout.type, layout.big_endian);
  if (is_floating(layout.type)) check_finite_samples(volume.values, layout.dims, layout.data_file.string() + " (data file of " + path.string() + ")");
  if (kind == VoxelKind::Labels) return to_labels(volume, path.string());
  volume.update_range();
  return volume;
}

void write_nhdr(const Volume& volume, const fs::path& path) {
  write_nhdr_samples(volume.name, volume.grid, volume.source_type, volume.values, path);
}

void write_nhdr(const LabelVolume& labels, const fs::path& path) {
  std::vector<float> values(labels.labels.begin(), labels.labels.end());
  std::uint16_t max_label = 0;
  for (auto l : labels.labels) max_label = std::max(max_label, l);
  // Keep the source type unless the labels no longer fit it.
  ValueType type = labels.source_type;
  if (is_floating(type) || (byte_size(type) == 1 && max_label > 127 && type == ValueType::Int8) ||
      (byte_size(type) == 1 && max_label > 255) || (type == ValueType::Int16 && max_label > 32767))
    type = max_label > 255 ? ValueType::UInt16 : ValueType::UInt8;
  write_nhdr_samples(labels.name, labels.grid, type, values, path);
}

}  // namespace fcv
