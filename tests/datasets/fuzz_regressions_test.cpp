// Regressions of the faults the fuzz targets found (fuzz/README.md, reports/reliability.md):
// each input named here is also in the corpus (fuzz/corpus/<target>/reg-*), and every reg-*
// input of the reader targets is read back here under the targets' contract (a valid object or
// an InputError, nothing else).
#include "core/error.h"
#include "core/json_fields.h"
#include "datasets/readers.h"
#include "datasets/registry.h"
#include "tests/common/input_error.h"
#include "tests/common/test_files.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <zlib.h>

#include <filesystem>
#include <string>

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

// Every committed regression input of the reader targets, under the fuzz contract (among them
// vtk_xml/reg-length-error: a compressed header claiming 2^56 blocks, VTK's std::vector threw
// std::length_error through Update(); now an InputError).
TEST(FuzzRegressions, CorpusRegressionInputsKeepTheContract) {
  const fs::path dir = fresh_test_dir("datasets");
  const std::string split = "\n--fcv-fuzz-next-file--\n";
  int inputs = 0;
  for (const char* target : {"nrrd", "nrrd_detached", "metaimage", "vtk_legacy", "vtk_xml", "plot3d", "csv"}) {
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
      try {
        if (t == "plot3d") (void)read_plot3d(main, p == std::string::npos ? fs::path() : dir / "inq.bin");
        else if (t == "csv") (void)read_csv(main);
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

}  // namespace fcv::fuzz_regressions
