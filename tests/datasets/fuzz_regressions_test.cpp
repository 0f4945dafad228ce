// Regressions of the faults the fuzz targets found (fuzz/README.md, reports/reliability.md):
// each input named here is also in the corpus (fuzz/corpus/<target>/reg-*), and every reg-*
// input of the reader targets is read back here under the targets' contract (a valid object or
// an InputError, nothing else).
#include "core/error.h"
#include "core/json_fields.h"
#include "datasets/readers.h"
#include "datasets/registry.h"
#include "datasets/src/netcdf_header.h"
#include "tests/common/input_error.h"
#include "tests/common/test_files.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <zlib.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

namespace fcv::fuzz_regressions {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing_files::fresh_test_dir;
using testing_files::write_file;

// A JSON number beyond double's range is nlohmann's out_of_range, not parse_error: it escaped
// read_json_file as a non-InputError (every JSON reader: scenes, suites, results, models, brushes).
TEST(FuzzRegressions, JsonNumberOverflowIsAnInputError) {
  const fs::path dir = fresh_test_dir("datasets");
  write_file(dir / "big.json", "{\"bias\": 1e400}");
  EXPECT_THAT(input_error([&] { read_json_file(dir / "big.json"); }), HasSubstr("number overflow"));
  EXPECT_THAT(input_error([&] { parse_json("[-1e999]", "x.json"); }), HasSubstr("x.json"));
}

// An NRRD header claiming gigabytes (but less than the machine's memory) over a few bytes of
// data: the buffer was allocated (and zeroed) before the data file's size was checked.
TEST(FuzzRegressions, NrrdShortDataIsRejectedBeforeAllocating) {
  const fs::path dir = fresh_test_dir("datasets");
  write_file(dir / "a.nrrd", "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1024 1024 1000\nencoding: raw\n\n\1\2\3");
  EXPECT_THAT(input_error([&] { read_nrrd(dir / "a.nrrd"); }), HasSubstr("is too short"));
  // gzip: no valid stream of 3 bytes decompresses to a gigabyte
  write_file(dir / "g.nhdr", "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1024 1024 1000\nencoding: gzip\ndata file: g.raw.gz\n");
  write_file(dir / "g.raw.gz", "\x1f\x8b\x08");
  EXPECT_THAT(input_error([&] { read_nrrd(dir / "g.nhdr"); }), HasSubstr("cannot decompress to"));
}

// "data file: ." (a folder) reached fs::file_size, whose filesystem_error is no InputError.
TEST(FuzzRegressions, NrrdDataFileThatIsNoRegularFile) {
  const fs::path dir = fresh_test_dir("datasets");
  write_file(dir / "d.nhdr", "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1 1 1\nencoding: raw\ndata file: .\n");
  EXPECT_THAT(input_error([&] { read_nrrd(dir / "d.nhdr"); }), HasSubstr("is not a regular file"));
  write_file(dir / "z.nhdr", "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1 1 1\nencoding: raw\ndata file: /dev/zero\n");
  EXPECT_THAT(input_error([&] { read_nrrd(dir / "z.nhdr"); }), HasSubstr("is not a regular file"));
}

// Header counts checked before VTK allocates (issue 14, "resource limits").
TEST(FuzzRegressions, VtkLegacyCountsBeyondTheFileAreRejected) {
  const fs::path dir = fresh_test_dir("datasets");
  write_file(dir / "p.vtk", "# vtk DataFile Version 3.0\nx\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 4000000000 double\n");
  EXPECT_THAT(input_error([&] { read_vtk_legacy(dir / "p.vtk"); }), HasSubstr("line 5: POINTS claims 12000000000 values"));
  write_file(dir / "d.vtk", "# vtk DataFile Version 3.0\nx\nBINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS 100000 100000 100000\n"
                            "POINT_DATA 1000000000000000\nSCALARS v double 1\nLOOKUP_TABLE default\n");
  EXPECT_THAT(input_error([&] { read_vtk_legacy(dir / "d.vtk"); }), HasSubstr("DIMENSIONS claims"));
  write_file(dir / "f.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\nPOINTS 1 float\n0 0 0\nPOINT_DATA 1\nFIELD f 1\n"
                            "t 1000 1000000 float\n1\n");
  EXPECT_THAT(input_error([&] { read_vtk_legacy(dir / "f.vtk"); }), HasSubstr("field array 't' claims"));
}

TEST(FuzzRegressions, VtkXmlCountsBeyondTheFileAreRejected) {
  const fs::path dir = fresh_test_dir("datasets");
  write_file(dir / "u.vtu", "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
                            "<UnstructuredGrid>\n<Piece NumberOfPoints=\"4000000000000\" NumberOfCells=\"0\">\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
  EXPECT_THAT(input_error([&] { read_vtk_xml(dir / "u.vtu"); }), HasSubstr("NumberOfPoints claims"));
  write_file(dir / "i.vti", "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\">\n<ImageData WholeExtent=\"0 99999 0 99999 0 99999\" "
                            "Origin=\"0 0 0\" Spacing=\"1 1 1\">\n</ImageData>\n</VTKFile>\n");
  EXPECT_THAT(input_error([&] { read_vtk_xml(dir / "i.vti"); }), HasSubstr("WholeExtent claims"));
}

TEST(FuzzRegressions, Plot3dSizesAreCheckedAgainstTheFiles) {
  const fs::path dir = fresh_test_dir("datasets");
  write_file(dir / "axyz.bin", std::string("\0\0\x01\0\0\0\x01\0\0\0\x01\0", 12) + std::string(16, '\0'));
  EXPECT_THAT(input_error([&] { read_plot3d(dir / "axyz.bin", {}); }), HasSubstr("needs 201326604"));
  write_file(dir / "bxyz.bin", std::string("\xff\xff\xff\xff\0\0\0\x01\0\0\0\x01", 12));
  EXPECT_THAT(input_error([&] { read_plot3d(dir / "bxyz.bin", {}); }), HasSubstr("grid size 0 is -1"));
}

// "ElementDataFile =" (empty: the header's folder) reached fs::file_size, whose filesystem_error
// is no InputError (fuzz/corpus/metaimage/reg-datafile-folder).
TEST(FuzzRegressions, MetaImageDataFileThatIsNoRegularFile) {
  const fs::path dir = fresh_test_dir("datasets");
  write_file(dir / "m.mhd", "NDims = 3\nDimSize = 1 1 1\nElementType = MET_FLOAT\nElementDataFile =\n");
  EXPECT_THAT(input_error([&] { read_metaimage(dir / "m.mhd"); }), HasSubstr("is not a regular file"));
}

// PLOT3D sizes whose product saturates: 12 + 12 n wrapped to a few bytes and let a 29-byte file
// through to VTK, whose ReadVector then wrote through a wild pointer (fuzz/corpus/plot3d/reg-dims-overflow-wrap).
TEST(FuzzRegressions, Plot3dSizesWhoseProductOverflows) {
  const fs::path dir = fresh_test_dir("datasets");
  write_file(dir / "wxyz.bin", std::string("\x00\x01\x86\xa0\x00\x01\x76\x74\x6b\x4d\x75\x6c", 12) + std::string(17, '\0'));
  EXPECT_THAT(input_error([&] { read_plot3d(dir / "wxyz.bin", {}); }), HasSubstr("bytes, a single-precision grid of"));
}

// A data set name that is no registered name and longer than a path component may be: fs::exists
// threw filesystem_error ("File name too long") instead of the unknown-name InputError
// (fuzz/corpus/scene/reg-dataset-name-too-long); likewise an over-long NRRD "data file".
TEST(FuzzRegressions, OverlongNamesAreInputErrors) {
  const std::string name(300, 'J');
  EXPECT_THAT(input_error([&] { load_dataset(name); }), HasSubstr(name.substr(0, 20)));
  EXPECT_THAT(input_error([&] { load_dataset_cached(DatasetRef{name, {}}); }), HasSubstr(name.substr(0, 20)));
  const fs::path dir = fresh_test_dir("datasets");
  write_file(dir / "l.nhdr", "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1 1 1\nencoding: raw\ndata file: " + name + "\n");
  EXPECT_THAT(input_error([&] { read_nrrd(dir / "l.nhdr"); }), HasSubstr("does not exist"));
}

// ---- issue 14's four open findings inside VTK 9.1 / netCDF, closed on fcv's side

const std::string kLegacyAscii = "# vtk DataFile Version 3.0\nfcv regression\nASCII\n";
const std::string kTriangle = "POINTS 3 float\n0 0 0 1 0 0 0 1 0\n";

// vtk_legacy SEGV in vtkDataReader::ReadString from vtkPolyDataReader::ReadMeshSimple: a cell
// list before version 5 whose ints are not all there; VTK 9.1 closes the file and reads on from
// the null stream (fuzz/corpus/vtk_legacy/reg-polydata-cells-short).
TEST(FuzzRegressions, VtkLegacyPolyDataCellListThatEndsEarly) {
  const fs::path dir = fresh_test_dir("datasets");
  write_file(dir / "short.vtk", kLegacyAscii + "DATASET POLYDATA\n" + kTriangle + "POLYGONS 1 4\n3 0 1\n");
  EXPECT_THAT(input_error([&] { read_vtk_legacy(dir / "short.vtk"); }),
              HasSubstr("line 7: POLYGONS 1 4: the cell list has 3 of its 4 integers"));
  // the keyword in the middle of a line is found too (VTK reads words, not lines)
  write_file(dir / "mid.vtk", kLegacyAscii + "DATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0 POLYGONS 1 4\n3 0#\n");
  EXPECT_THAT(input_error([&] { read_vtk_legacy(dir / "mid.vtk"); }), HasSubstr("POLYGONS 1 4: the cell list has 2 of its 4 integers"));
  // binary: 16 bytes needed after the line, 8 there
  write_file(dir / "bin.vtk", "# vtk DataFile Version 3.0\nx\nBINARY\nDATASET POLYDATA\nPOINTS 0 float\nLINES 1 4\n" + std::string(8, '\0'));
  EXPECT_THAT(input_error([&] { read_vtk_legacy(dir / "bin.vtk"); }), HasSubstr("LINES 1 4: the cell list needs 16 bytes"));
  // control: the whole list reads
  write_file(dir / "ok.vtk", kLegacyAscii + "DATASET POLYDATA\n" + kTriangle + "POLYGONS 1 4\n3 0 1 2\n");
  const auto mesh = std::get<Mesh>(read_vtk_legacy(dir / "ok.vtk"));
  EXPECT_EQ(mesh.points.size(), 3u);
  EXPECT_EQ(mesh.connectivity, (std::vector<std::int64_t>{0, 1, 2}));
}

// Every VTK 9.1 dataset reader calls Delete() on what ReadFieldData returned, null when a FIELD
// section cannot be read; the structured-grid reader's information pass takes any word starting
// with "field" for one (fuzz/corpus/vtk_legacy/reg-field-*).
TEST(FuzzRegressions, VtkLegacyFieldSectionsVtkCannotRead) {
  const fs::path dir = fresh_test_dir("datasets");
  write_file(dir / "end.vtk", kLegacyAscii + "DATASET POLYDATA\nFIELD\n");
  EXPECT_THAT(input_error([&] { read_vtk_legacy(dir / "end.vtk"); }), HasSubstr("line 5: FIELD: expected the field's name and its number of arrays"));
  write_file(dir / "type.vtk", kLegacyAscii + "DATASET POLYDATA\n" + kTriangle + "FIELD f 1\nt 1 1 foo\n1\n");
  EXPECT_THAT(input_error([&] { read_vtk_legacy(dir / "type.vtk"); }), HasSubstr("FIELD 'f' array 1 of 1 ('t'): type 'foo' is not one VTK reads"));
  write_file(dir / "word.vtk", kLegacyAscii + "DATASET STRUCTURED_GRID\nDIMENSIONS 1 1 1\nPOINTS 1 float\n0 0 0\nPOINT_DATA 1\n"
                                              "SCALARS fieldstrength float 1\nLOOKUP_TABLE default\n1\n");
  EXPECT_THAT(input_error([&] { read_vtk_legacy(dir / "word.vtk"); }), HasSubstr("'fieldstrength' (a FIELD section to VTK 9.1)"));
  // control: a readable FIELD section before the cells, and the scalars named otherwise
  write_file(dir / "ok.vtk", kLegacyAscii + "DATASET POLYDATA\nFIELD f 1\nt 1 2 float\n1 2\n" + kTriangle + "POLYGONS 1 4\n3 0 1 2\n");
  EXPECT_EQ(std::get<Mesh>(read_vtk_legacy(dir / "ok.vtk")).cell_types.size(), 1u);
  write_file(dir / "sok.vtk", kLegacyAscii + "DATASET STRUCTURED_GRID\nDIMENSIONS 1 1 1\nPOINTS 1 float\n0 0 0\nPOINT_DATA 1\n"
                                             "SCALARS strength float 1\nLOOKUP_TABLE default\n1\n");
  EXPECT_EQ(std::get<Mesh>(read_vtk_legacy(dir / "sok.vtk")).points.size(), 1u);
}

// vtkCellArray::ImportLegacyFormat walks a legacy cell list by its counts, past its end for a
// count beyond it; the unstructured-grid reader's ASCII ReadCellsLegacy writes past its buffer.
TEST(FuzzRegressions, VtkLegacyCellCountsBeyondTheirList) {
  const fs::path dir = fresh_test_dir("datasets");
  write_file(dir / "p.vtk", kLegacyAscii + "DATASET POLYDATA\n" + kTriangle + "POLYGONS 1 4\n900000 0 1 2\n");
  EXPECT_THAT(input_error([&] { read_vtk_legacy(dir / "p.vtk"); }), HasSubstr("cell 0 has 900000 points, more than the 3 values left"));
  write_file(dir / "n.vtk", kLegacyAscii + "DATASET POLYDATA\n" + kTriangle + "LINES 2 5\n-1 2 0 1 0\n");
  EXPECT_THAT(input_error([&] { read_vtk_legacy(dir / "n.vtk"); }), HasSubstr("cell 0 has a point count of -1"));
  write_file(dir / "u.vtk", kLegacyAscii + "DATASET UNSTRUCTURED_GRID\n" + kTriangle + "CELLS 2 4\n3 0 1 2\n6 0 1 2 0 1 2\nCELL_TYPES 2\n5 5\n");
  EXPECT_THAT(input_error([&] { read_vtk_legacy(dir / "u.vtk"); }), HasSubstr("CELLS 2 4: cell 1 of 2 lies beyond the list's 4 values"));
  write_file(dir / "ok.vtk", kLegacyAscii + "DATASET UNSTRUCTURED_GRID\n" + kTriangle + "CELLS 1 4\n3 0 1 2\nCELL_TYPES 1\n5\n");
  EXPECT_EQ(std::get<Mesh>(read_vtk_legacy(dir / "ok.vtk")).cell_types.size(), 1u);
}

// vtkUnstructuredGridReader leaks its cells and cell types on every error after it read them (the
// fuzz target's leak check; fuzz/corpus/vtk_legacy/reg-vtk-leaks-cells).
TEST(FuzzRegressions, VtkLegacyErrorsAfterUnstructuredCells) {
  const fs::path dir = fresh_test_dir("datasets");
  const std::string cells = kLegacyAscii + "DATASET UNSTRUCTURED_GRID\n" + kTriangle + "CELLS 1 4\n3 0 1 2\n";
  write_file(dir / "k.vtk", cells + "CELL_TYPOS 1\n5\n");
  EXPECT_THAT(input_error([&] { read_vtk_legacy(dir / "k.vtk"); }), HasSubstr("'CELL_TYPOS': an unrecognized keyword"));
  write_file(dir / "c.vtk", cells + "CELL_TYPES 1\n5\nCELL_DATA 2\nSCALARS s float 1\nLOOKUP_TABLE default\n1 2\n");
  EXPECT_THAT(input_error([&] { read_vtk_legacy(dir / "c.vtk"); }), HasSubstr("CELL_DATA 2: expected 1 cells"));
  write_file(dir / "twice.vtk", cells + "CELLS 1 4\n3 0 1 2\nCELL_TYPES 1\n5\n");
  EXPECT_THAT(input_error([&] { read_vtk_legacy(dir / "twice.vtk"); }), HasSubstr("a second CELLS section"));
  write_file(dir / "ok.vtk", cells + "CELL_TYPES 1\n5\nCELL_DATA 1\nSCALARS s float 1\nLOOKUP_TABLE default\n7\n");
  const auto mesh = std::get<Mesh>(read_vtk_legacy(dir / "ok.vtk"));
  ASSERT_EQ(mesh.cell_data.size(), 1u);
  EXPECT_EQ(mesh.cell_data[0].values, std::vector<double>{7});
}

// A .vti of 2x2x2 Float32 voxels (0..7) whose array is zlib-compressed under `header`
// (UInt32 words, little-endian: blocks, block size, last block size, compressed sizes; empty:
// the right one), appended raw or inline base64.
std::string compressed_vti(std::vector<std::uint32_t> header, bool inline_base64) {
  std::string raw;
  for (int i = 0; i < 8; ++i) {
    const float v = float(i);
    raw.append(reinterpret_cast<const char*>(&v), 4);
  }
  uLongf size = compressBound(uLong(raw.size()));
  std::string block(size, '\0');
  compress(reinterpret_cast<Bytef*>(block.data()), &size, reinterpret_cast<const Bytef*>(raw.data()), uLong(raw.size()));
  block.resize(size);
  if (header.empty()) header = {1, 32, 0, std::uint32_t(block.size())};
  std::string head;
  for (std::uint32_t w : header)
    for (int b = 0; b < 4; ++b) head += char(w >> (8 * b) & 0xff);
  auto base64 = [](const std::string& in) {
    static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < in.size(); i += 3) {
      const std::uint32_t n = std::uint32_t(static_cast<unsigned char>(in[i])) << 16 |
                              (i + 1 < in.size() ? std::uint32_t(static_cast<unsigned char>(in[i + 1])) << 8 : 0) |
                              (i + 2 < in.size() ? std::uint32_t(static_cast<unsigned char>(in[i + 2])) : 0);
      out += digits[n >> 18 & 63];
      out += digits[n >> 12 & 63];
      out += i + 1 < in.size() ? digits[n >> 6 & 63] : '=';
      out += i + 2 < in.size() ? digits[n & 63] : '=';
    }
    return out;
  };
  std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt32\" "
                    "compressor=\"vtkZLibDataCompressor\">\n<ImageData WholeExtent=\"0 1 0 1 0 1\" Origin=\"0 0 0\" Spacing=\"1 1 1\">\n"
                    "<Piece Extent=\"0 1 0 1 0 1\">\n<PointData Scalars=\"v\">\n";
  if (inline_base64) return xml + "<DataArray type=\"Float32\" Name=\"v\" format=\"binary\">\n" + base64(head) + base64(block) +
                            "\n</DataArray>\n</PointData>\n</Piece>\n</ImageData>\n</VTKFile>\n";
  return xml + "<DataArray type=\"Float32\" Name=\"v\" format=\"appended\" offset=\"0\"/>\n</PointData>\n</Piece>\n</ImageData>\n"
               "<AppendedData encoding=\"raw\">\n_" + head + block + "\n</AppendedData>\n</VTKFile>\n";
}

// vtk_xml SIGFPE in vtkXMLDataParser::ReadCompressedData: a compressed block header with block
// size 0 (fuzz/corpus/vtk_xml/reg-zero-block-size); the other header fields VTK 9.1 trusts too.
TEST(FuzzRegressions, VtkXmlCompressedBlockHeaders) {
  const fs::path dir = fresh_test_dir("datasets");
  auto rejects = [&](const std::vector<std::uint32_t>& header, bool inline_base64) {
    write_file(dir / "h.vti", compressed_vti(header, inline_base64));
    return input_error([&] { read_vtk_xml(dir / "h.vti"); });
  };
  for (bool inline_base64 : {false, true}) {
    SCOPED_TRACE(inline_base64 ? "inline base64" : "appended raw");
    EXPECT_THAT(rejects({1, 0, 32, 20}, inline_base64), HasSubstr("1 blocks of 0 bytes, the last of 32 (expected a block size > 0"));
    EXPECT_THAT(rejects({2, 16, 32, 10, 10}, inline_base64), HasSubstr("(expected the last block no larger than the block size)"));
    EXPECT_THAT(rejects({0, 32768, 32}, inline_base64), HasSubstr("or no blocks and a last block of 0"));
    EXPECT_THAT(rejects({0x40000000, 32, 0}, inline_base64), HasSubstr("1073741824 blocks, whose 4294967308-byte header is longer than"));
    EXPECT_THAT(rejects({1, 32, 0, 100000}, inline_base64), HasSubstr("1 blocks of 100000 compressed bytes in all, more than the"));
    // control: the right header reads, values and all
    write_file(dir / "ok.vti", compressed_vti({}, inline_base64));
    const auto volume = std::get<Volume>(read_vtk_xml(dir / "ok.vti"));
    EXPECT_EQ(volume.values, (std::vector<float>{0, 1, 2, 3, 4, 5, 6, 7}));
  }
  // and fcv's own writer's files (appended raw zlib blocks) read back
  Volume v;
  v.grid.dims = {2, 3, 4};
  v.values.resize(24);
  for (std::size_t i = 0; i < v.values.size(); ++i) v.values[i] = float(i) / 3;
  v.source_type = ValueType::Float32;
  write_vti(v, dir / "w.vti");
  EXPECT_EQ(std::get<Volume>(read_vtk_xml(dir / "w.vti")).values, v.values);
}

std::string zlib_of(const std::string& raw) {
  uLongf size = compressBound(uLong(raw.size()));
  std::string out(size, '\0');
  compress(reinterpret_cast<Bytef*>(out.data()), &size, reinterpret_cast<const Bytef*>(raw.data()), uLong(raw.size()));
  out.resize(size);
  return out;
}

// metaimage 1-s timeout in vtkmetaio::MET_PerformUncompression: MetaIO inflated a fuzzed
// CompressedData stream; now VTK reads only the header and fcv decompresses
// (fuzz/corpus/metaimage/reg-compressed-stream).
TEST(FuzzRegressions, MetaImageCompressedDataAreNotInflatedByVtk) {
  const fs::path dir = fresh_test_dir("datasets");
  const std::string header = "NDims = 3\nDimSize = 4 4 4\nElementType = MET_UCHAR\nElementSpacing = 1 1 1.5\nOffset = 1 2 3\nCompressedData = True\n"
                             "CompressedDataSize = 23\n";
  const std::string stream = testing_files::slurp(fs::path(FCV_SOURCE_ROOT) / "fuzz/corpus/metaimage/reg-compressed-stream");
  const auto split = stream.find("\n--fcv-fuzz-next-file--\n");
  ASSERT_NE(split, std::string::npos);
  write_file(dir / "bad.mhd", header + "ElementDataFile = bad.raw\n");
  write_file(dir / "bad.raw", stream.substr(split + 24));
  EXPECT_THAT(input_error([&] { read_metaimage(dir / "bad.mhd"); }), HasSubstr("zlib data do not decompress to exactly the 64 bytes"));
  // control: a right stream, as a data file and LOCAL in an .mha, "T" as MetaIO's true
  std::string raw(64, '\0');
  for (int i = 0; i < 64; ++i) raw[std::size_t(i)] = char(i);
  write_file(dir / "ok.mhd", header + "ElementDataFile = ok.raw\n");
  write_file(dir / "ok.raw", zlib_of(raw));
  write_file(dir / "ok.mha", "NDims = 3\nDimSize = 4 4 4\nElementType = MET_UCHAR\nElementSpacing = 1 1 1.5\nOffset = 1 2 3\nCompressedData = T\n"
                             "ElementDataFile = LOCAL\n" + zlib_of(raw));
  for (const char* name : {"ok.mhd", "ok.mha"}) {
    SCOPED_TRACE(name);
    const auto volume = std::get<Volume>(read_metaimage(dir / name));
    ASSERT_EQ(volume.values.size(), 64u);
    EXPECT_EQ(volume.values[63], 63.0f);
    EXPECT_EQ(volume.grid.spacing.z(), 1.5);
    EXPECT_EQ(volume.grid.origin.y(), 2.0);
  }
  write_file(dir / "list.mhd", header + "ElementDataFile = LIST\nok.raw\n");
  EXPECT_THAT(input_error([&] { read_metaimage(dir / "list.mhd"); }), HasSubstr("compressed data in a list or pattern of files is not supported"));
}

// Found by the 60-s runs after the fixes above: a structured grid whose WholeExtent ends before it
// starts gave a negative point count that reached std::vector::resize (std::length_error, no
// InputError; fuzz/corpus/vtk_xml/reg-inverted-extent); an "offset" attribute makes VTK read
// appended data whatever the format says (fuzz/corpus/vtk_xml/reg-offset-without-appended-format).
TEST(FuzzRegressions, VtkXmlInvertedExtentAndOffsetWithoutFormat) {
  const fs::path dir = fresh_test_dir("datasets");
  write_file(dir / "e.vts", testing_files::slurp(fs::path(FCV_SOURCE_ROOT) / "fuzz/corpus/vtk_xml/reg-inverted-extent"));
  EXPECT_THAT(input_error([&] { read_vtk_xml(dir / "e.vts"); }), HasSubstr("the grid's extent gives dimensions -3x2x1"));
  std::string offset = compressed_vti({1, 0, 32, 20}, false);
  offset.replace(offset.find("format=\"appended\""), 17, "format=\"appeAded\"");
  write_file(dir / "o.vti", offset);
  EXPECT_THAT(input_error([&] { read_vtk_xml(dir / "o.vti"); }), HasSubstr("DataArray 'v' (appended data at byte"));
}

// MetaIO 9.1's other ElementDataFile forms (found by the 60-s runs): an empty line in a LIST
// (reg-list-empty-line), a pattern that is a printf format of anything but one int
// (reg-pattern-format), NDims = -3 (reg-ndims-negative, a 1-s timeout in MetaIO's header parser).
TEST(FuzzRegressions, MetaImageListsPatternsAndNDims) {
  const fs::path dir = fresh_test_dir("datasets");
  const std::string header = "NDims = 3\nDimSize = 1 1 2\nElementType = MET_UCHAR\n";
  write_file(dir / "s.raw", "\x01");
  write_file(dir / "empty.mhd", header + "ElementDataFile = LIST\n\ns.raw\n");
  EXPECT_THAT(input_error([&] { read_metaimage(dir / "empty.mhd"); }), HasSubstr("slice 0 of 2 has an empty file name"));
  write_file(dir / "few.mhd", header + "ElementDataFile = LIST\ns.raw\n");
  EXPECT_THAT(input_error([&] { read_metaimage(dir / "few.mhd"); }), HasSubstr("names 1 slice files, DimSize needs 2"));
  write_file(dir / "missing.mhd", header + "ElementDataFile = LIST\ns.raw\nt.raw\n");
  EXPECT_THAT(input_error([&] { read_metaimage(dir / "missing.mhd"); }), HasSubstr("slice 1 of 2: '"));
  write_file(dir / "pattern.mhd", header + "ElementDataFile = s%n.raw 1 2 1\n");
  EXPECT_THAT(input_error([&] { read_metaimage(dir / "pattern.mhd"); }), HasSubstr("must hold exactly one integer conversion"));
  write_file(dir / "ndims.mhd", "NDims = -3\nDimSize = 1 1 2\nElementType = MET_UCHAR\nElementDataFile = LIST\ns.raw\ns.raw\n");
  EXPECT_THAT(input_error([&] { read_metaimage(dir / "ndims.mhd"); }), HasSubstr("field 'NDims' (line 1): '-3', expected 3"));
  // control: the same list, complete
  write_file(dir / "ok.mhd", header + "ElementDataFile = LIST\ns.raw\ns.raw\n");
  EXPECT_EQ(std::get<Volume>(read_metaimage(dir / "ok.mhd")).values, (std::vector<float>{1, 1}));
}

// netCDF classic headers (netcdf_header.h), big-endian: magic, numrecs, dim_list, gatt_list, var_list.
std::string be32(std::uint32_t v) { return {char(v >> 24), char(v >> 16 & 0xff), char(v >> 8 & 0xff), char(v & 0xff)}; }
std::string nc_name(const std::string& name) { return be32(std::uint32_t(name.size())) + name + std::string((4 - name.size() % 4) % 4, '\0'); }

// exodus: netCDF's nc_get_NC allocated what a fuzzed header's counts said (over 2 GiB from 37 KB;
// fuzz/corpus/exodus/reg-netcdf-name-length).
TEST(FuzzRegressions, NetcdfClassicHeaderCountsBeyondTheFile) {
  const fs::path dir = fresh_test_dir("datasets");
  const std::string magic = std::string("CDF\x01", 4) + be32(0);
  const std::string absent = be32(0) + be32(0);
  const std::string one_dim = be32(0x0A) + be32(1) + nc_name("n") + be32(3);
  // a variable "x" of doubles over dimension 0, data at `begin`
  auto var = [&](std::uint32_t begin) { return be32(0x0B) + be32(1) + nc_name("x") + be32(1) + be32(0) + absent + be32(6) + be32(24) + be32(begin); };
  auto rejects = [&](const std::string& bytes) {
    write_file(dir / "h.exo", bytes);
    return input_error([&] { read_exodus(dir / "h.exo"); });
  };
  EXPECT_THAT(rejects(magic + be32(0x0A) + be32(0x7fffffff)), HasSubstr("dim_list nelems (byte 12): 2147483647 dimensions need at least 17179869176 bytes"));
  EXPECT_THAT(rejects(magic + be32(0x0A) + be32(1) + be32(1853189471) + "abcd"), HasSubstr("dimension 0 name (byte 16): a name of 1853189471 characters"));
  EXPECT_THAT(rejects(magic + one_dim + be32(0x0C) + be32(1) + nc_name("a") + be32(6) + be32(1000000) + absent),
              HasSubstr("global attribute 0 'a' values (byte 52): 1000000 values of 8 bytes"));
  EXPECT_THAT(rejects(magic + one_dim + be32(0x0C) + be32(1) + nc_name("a") + be32(13) + be32(0) + absent), HasSubstr("nc_type 13, expected 1 to 6"));
  EXPECT_THAT(rejects(magic + one_dim + absent + var(4000)), HasSubstr("variable 0 'x' begin (byte 76): the data start at byte 4000, beyond the end of the 80-byte file"));
  EXPECT_THAT(rejects(magic + one_dim + absent + var(70)), HasSubstr("its data (3 values of 8 bytes from byte 70) run past the end of the 80-byte file"));
  // control: the same header with its data walks (VTK then finds no ExodusII file in it)
  const std::string file = magic + one_dim + absent + var(80) + std::string(24, '\0');
  const NetcdfHeaderSummary summary = check_netcdf_classic_header(dir / "ok.nc", file);
  EXPECT_EQ(summary.format, NetcdfFormat::Cdf1);
  EXPECT_EQ(summary.dimensions, 1u);
  EXPECT_EQ(summary.variables, 1u);
  EXPECT_EQ(summary.header_bytes, 80u);
  // CDF-5: 64-bit counts
  auto be64 = [&](std::uint64_t v) { return be32(std::uint32_t(v >> 32)) + be32(std::uint32_t(v)); };
  const std::string cdf5 = std::string("CDF\x05", 4) + be64(0) + be32(0x0A) + be64(1) + be64(1) + std::string("n\0\0\0", 4) + be64(3) + be32(0) + be64(0) + be32(0) + be64(0);
  EXPECT_EQ(check_netcdf_classic_header(dir / "c5.nc", cdf5).dimensions, 1u);
  // netCDF-4 (HDF5) is not walked
  EXPECT_EQ(check_netcdf_classic_header(dir / "h5.nc", std::string("\x89HDF\r\n\x1a\n", 8) + std::string(64, '\0')).format, NetcdfFormat::Hdf5);
  // the bundled ExodusII file walks and reads
  const fs::path bundled = fs::path(FCV_SOURCE_ROOT) / "datasets/disk_out_ref/disk_out_ref.ex2";
  const NetcdfHeaderSummary disk = check_netcdf_classic_header(bundled, testing_files::slurp(bundled));
  EXPECT_EQ(disk.dimensions, 25u);
  EXPECT_GT(disk.variables, 0u);
  EXPECT_GT(read_exodus(bundled).points.size(), 0u);
}

// Every committed regression input of the reader targets, under the fuzz contract (among them
// vtk_xml/reg-length-error: a compressed header claiming 2^56 blocks, VTK's std::vector threw
// std::length_error through Update(); now an InputError).
TEST(FuzzRegressions, CorpusRegressionInputsKeepTheContract) {
  const fs::path dir = fresh_test_dir("datasets");
  const std::string split = "\n--fcv-fuzz-next-file--\n";
  int inputs = 0;
  for (const char* target : {"nrrd", "nrrd_detached", "metaimage", "vtk_legacy", "vtk_xml", "plot3d", "csv", "exodus"}) {
    for (const fs::path& input : testing_files::fuzz_regression_inputs(target)) {
      SCOPED_TRACE(input.string());
      const std::string bytes = testing_files::slurp(input);
      const auto p = bytes.find(split);
      const std::string first = bytes.substr(0, p), second = p == std::string::npos ? "" : bytes.substr(p + split.size());
      const std::string t = target;
      fs::path main;
      if (t == "nrrd") write_file(main = dir / "in.nrrd", bytes);
      if (t == "nrrd_detached") write_file(main = dir / "in.nhdr", first), write_file(dir / "in.raw", second);
      if (t == "metaimage") {
        if (p == std::string::npos) write_file(main = dir / "in.mha", bytes);
        else write_file(main = dir / "in.mhd", first), write_file(dir / "in.raw", second);
      }
      if (t == "vtk_legacy") write_file(main = dir / "in.vtk", bytes);
      if (t == "vtk_xml") write_file(main = dir / "in.vti", bytes);
      if (t == "plot3d") {
        write_file(main = dir / "inxyz.bin", first);
        if (p != std::string::npos) write_file(dir / "inq.bin", second);
      }
      if (t == "csv") write_file(main = dir / "in.csv", bytes);
      if (t == "exodus") write_file(main = dir / "in.exo", bytes);
      try {
        if (t == "plot3d") (void)read_plot3d(main, p == std::string::npos ? fs::path() : dir / "inq.bin");
        else if (t == "csv") (void)read_csv(main);
        else if (t == "exodus") (void)read_exodus(main);
        else (void)read_file_as(main, VoxelKind::Scalars);
      } catch (const InputError&) {
      }  // anything else fails the test
      ++inputs;
      fs::remove_all(dir);
      fs::create_directories(dir);
    }
  }
  RecordProperty("inputs", inputs);
}

// Found by the third round's long vtk_xml run: VTK 9.1's structured readers copy a piece's points
// assuming 3 components (reg-points-one-component: a read past the array in ReadSubExtent), and
// vtkPolyData::GetCellType crashes on offsets that do not match the connectivity
// (reg-polys-offsets-short) or point ids beyond the points (reg-polys-ids-beyond-points).
TEST(FuzzRegressions, VtkXmlPointsComponentsAndCellLists) {
  const fs::path dir = fresh_test_dir("datasets");
  const fs::path corpus = fs::path(FCV_SOURCE_ROOT) / "fuzz/corpus/vtk_xml";
  write_file(dir / "p.vts", testing_files::slurp(corpus / "reg-points-one-component"));
  EXPECT_THAT(input_error([&] { read_vtk_xml(dir / "p.vts"); }),
              HasSubstr("Points DataArray NumberOfComponents: expected \"3\" (x, y, z), got \"1\""));
  write_file(dir / "o.vtp", testing_files::slurp(corpus / "reg-polys-offsets-short"));
  EXPECT_THAT(input_error([&] { read_vtk_xml(dir / "o.vtp"); }), HasSubstr("Polys: cell 0 has 1 points, expected at least 3"));
  write_file(dir / "i.vtp", testing_files::slurp(corpus / "reg-polys-ids-beyond-points"));
  EXPECT_THAT(input_error([&] { read_vtk_xml(dir / "i.vtp"); }), HasSubstr("Polys: cell 0 has 2 points, expected at least 3"));
  // control: the triangle with its three points and a matching offset reads; a point id beyond them does not
  std::string ok = testing_files::slurp(corpus / "reg-polys-offsets-short");
  ok.replace(ok.find("format=\"ascii\">1<"), 17, "format=\"ascii\">3<");
  std::string beyond = ok;
  beyond.replace(beyond.find(">0 1 2<"), 7, ">0 1 5<");
  write_file(dir / "beyond.vtp", beyond);
  EXPECT_THAT(input_error([&] { read_vtk_xml(dir / "beyond.vtp"); }), HasSubstr("point 5"));
  write_file(dir / "ok.vtp", ok);
  const Mesh mesh = std::get<Mesh>(read_vtk_xml(dir / "ok.vtp"));
  EXPECT_EQ(mesh.points.size(), 3u);
  EXPECT_EQ(mesh.cell_types.size(), 1u);
}

}  // namespace fcv::fuzz_regressions
