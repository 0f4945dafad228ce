// A check of a netCDF classic-format header (CDF-1, CDF-2, CDF-5) before netCDF reads it:
// netCDF 4.9's nc_get_NC (libsrc/v1hpg.c) allocates what the header's counts say before it
// reads the elements they count (a 37-KB fuzzed ExodusII file claimed more than 2 GiB), so fcv
// walks the header first and rejects every count the file cannot hold (issue 14,
// fuzz/targets/exodus). Format: "The NetCDF Classic Format Specification" and "The 64-bit Offset
// Format" of https://docs.unidata.ucar.edu/netcdf-c/current/file_format_specifications.html, and
// the CDF-5 extension (every NON_NEG and nelems a 64-bit integer, types NC_UBYTE..NC_UINT64).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string_view>

namespace fcv {

// The variant a netCDF file's first bytes name.
enum class NetcdfFormat {
  Cdf1,     // "CDF\x01": classic
  Cdf2,     // "CDF\x02": 64-bit offset
  Cdf5,     // "CDF\x05": 64-bit data
  Hdf5,     // "\x89HDF\r\n\x1a\n": netCDF-4; its header is HDF5's and is not walked here
  Unknown,  // no netCDF file
};

NetcdfFormat netcdf_format(std::string_view bytes);

// What a walked header holds (for tests and messages).
struct NetcdfHeaderSummary {
  NetcdfFormat format = NetcdfFormat::Unknown;
  std::uint64_t dimensions = 0, global_attributes = 0, variables = 0;
  std::uint64_t header_bytes = 0;  // where the data part starts
};

// Walks the header of a classic-format file (`bytes` is the whole file) and throws an InputError
// naming `path`, the header field and what was expected where a count (dimensions, attributes,
// variables, a name's length, an attribute's values, a variable's rank) needs more bytes than
// the file has left, a value is outside the format (an nc_type, a dimension id, a negative
// NON_NEG), or a variable's data (begin, then the product of its fixed dimensions times its
// type's size) lie beyond the end of the file. HDF5 and unknown files are returned unwalked
// (summary.format says which).
NetcdfHeaderSummary check_netcdf_classic_header(const std::filesystem::path& path, std::string_view bytes);

}  // namespace fcv
