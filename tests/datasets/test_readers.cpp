// Readers and writers: bad input is an InputError naming the file and field or line; what is
// written reads back identical, also through VTK's own reader.
#include "core/error.h"
#include "tests/common/input_error.h"
#include "datasets/readers.h"
#include "datasets/registry.h"
#include "tests/common/test_files.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLImageDataReader.h>
#include <vtkZLibDataCompressor.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <limits>

namespace fcv {
namespace {

using testing_files::write_file;

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;


std::string nhdr(const std::string& type, const std::string& sizes, const std::string& data_file, const std::string& extra = "") {
  return "NRRD0004\ntype: " + type + "\ndimension: 3\nsizes: " + sizes + "\nspacings: 1 1 1\nendian: little\nencoding: raw\n" + extra +
         "data file: " + data_file + "\n";
}

TEST(NrrdReader, ReadsSizesSpacingOriginAndValues) {
  const fs::path dir = testing_files::fresh_test_dir("readers");
  std::string raw;
  for (int i = 0; i < 24; ++i) {
    const std::int16_t v = std::int16_t(i * 100 - 1000);
    raw.append(reinterpret_cast<const char*>(&v), 2);
  }
  write_file(dir / "a.raw", raw);
  write_file(dir / "a.nhdr", "NRRD0004\n# comment\ntype: short\ndimension: 3\nsizes: 2 3 4\nspace dimension: 3\n"
                             "space directions: (0.5,0,0) (0,2,0) (0,0,3)\nspace origin: (1,2,3)\nendian: little\nencoding: raw\n"
                             "data file: a.raw\n");
  const Data data = read_nrrd(dir / "a.nhdr");
  const Volume& v = std::get<Volume>(data);
  EXPECT_EQ(v.grid.dims, (std::array<int, 3>{2, 3, 4}));
  EXPECT_EQ(v.grid.spacing, Eigen::Vector3d(0.5, 2, 3));
  EXPECT_EQ(v.grid.origin, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(v.source_type, ValueType::Int16);
  EXPECT_EQ(v.at(1, 2, 3), 2300 - 1000);
  EXPECT_EQ(v.range[0], -1000);
  EXPECT_EQ(v.range[1], 1300);
}

// gzip-encoded data (the file compressed by the system's gzip, as unu would write it): the
// values come back, and a truncated stream is an error naming the file.
TEST(NrrdReader, GzipEncodingAndTruncatedStream) {
  const fs::path dir = testing_files::fresh_test_dir("readers");
  std::string raw;
  for (int i = 0; i < 60; ++i) raw.push_back(char(i * 3));
  write_file(dir / "g.raw", raw);
  ASSERT_EQ(std::system(("gzip -n -c '" + (dir / "g.raw").string() + "' > '" + (dir / "g.raw.gz").string() + "'").c_str()), 0);
  std::string header = nhdr("uint8", "3 4 5", "g.raw.gz");
  header.replace(header.find("encoding: raw"), 13, "encoding: gzip");
  write_file(dir / "g.nhdr", header);
  const Data data = read_nrrd(dir / "g.nhdr");
  const Volume& v = std::get<Volume>(data);
  EXPECT_EQ(v.at(2, 3, 4), float((2 + 3 * 3 + 4 * 12) * 3));

  std::ifstream in(dir / "g.raw.gz", std::ios::binary);
  std::string gz((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  write_file(dir / "g.raw.gz", gz.substr(0, gz.size() / 2));
  EXPECT_THAT(input_error([&] { read_nrrd(dir / "g.nhdr"); }), HasSubstr("g.nhdr"));
}

TEST(NrrdReader, BigEndianAndByteSkip) {
  const fs::path dir = testing_files::fresh_test_dir("readers");
  std::string raw = "HEAD";
  for (int i = 0; i < 8; ++i) raw += std::string{char(0), char(i)};  // big-endian uint16 i
  write_file(dir / "b.raw", raw);
  write_file(dir / "b.nhdr", "NRRD0004\ntype: uint16\ndimension: 3\nsizes: 2 2 2\nendian: big\nencoding: raw\nbyte skip: 4\ndata file: b.raw\n");
  const Volume v = std::get<Volume>(read_nrrd(dir / "b.nhdr"));
  for (int i = 0; i < 8; ++i) EXPECT_EQ(v.values[std::size_t(i)], float(i));
}

TEST(NrrdReader, AttachedData) {
  const fs::path dir = testing_files::fresh_test_dir("readers");
  write_file(dir / "a.nrrd", "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n" + std::string("\1\2\3\4\5\6\7\10"));
  const Volume v = std::get<Volume>(read_nrrd(dir / "a.nrrd"));
  EXPECT_EQ(v.values, (std::vector<float>{1, 2, 3, 4, 5, 6, 7, 8}));
}

TEST(NrrdReader, ErrorsNameTheFileAndField) {
  const fs::path dir = testing_files::fresh_test_dir("readers");
  write_file(dir / "d.raw", std::string(8, '\1'));
  auto error_for = [&](const std::string& header) {
    write_file(dir / "h.nhdr", header);
    return input_error([&] { read_nrrd(dir / "h.nhdr"); });
  };
  const std::string file = (dir / "h.nhdr").string();
  EXPECT_THAT(error_for(nhdr("uint8", "2 2 0", "d.raw")), AllOf(HasSubstr(file), HasSubstr("sizes"), HasSubstr("line 4"), HasSubstr("positive")));
  EXPECT_THAT(error_for(nhdr("uint8", "2 -2 2", "d.raw")), AllOf(HasSubstr(file), HasSubstr("sizes"), HasSubstr("-2")));
  EXPECT_THAT(error_for(nhdr("uint8", "2 2", "d.raw")), AllOf(HasSubstr("sizes"), HasSubstr("expected 3")));
  EXPECT_THAT(error_for(nhdr("complex", "2 2 2", "d.raw")), AllOf(HasSubstr(file), HasSubstr("type"), HasSubstr("complex")));
  EXPECT_THAT(error_for(nhdr("int64", "2 2 2", "d.raw")), AllOf(HasSubstr("type"), HasSubstr("64-bit")));
  EXPECT_THAT(error_for(nhdr("uint8", "2000000000 2000000000 2000000000", "d.raw")), AllOf(HasSubstr("sizes"), HasSubstr("overflow")));
  EXPECT_THAT(error_for(nhdr("uint8", "100000 100000 1000", "d.raw")), AllOf(HasSubstr("sizes"), HasSubstr("memory")));
  EXPECT_THAT(error_for(nhdr("uint8", "2 2 2", "missing.raw")), AllOf(HasSubstr(file), HasSubstr("missing.raw"), HasSubstr("does not exist")));
  EXPECT_THAT(error_for(nhdr("uint8", "2 2 2", "d.raw", "bogus field: 1\n")), AllOf(HasSubstr("bogus field"), HasSubstr("unknown")));
  EXPECT_THAT(error_for("NRRD0004\ntype: uint8\ndimension: 2\nsizes: 2 2\nencoding: raw\ndata file: d.raw\n"),
              AllOf(HasSubstr("dimension"), HasSubstr("line 3")));
  EXPECT_THAT(error_for("NRRD0004\ntype: uint16\ndimension: 3\nsizes: 2 2 1\nencoding: raw\ndata file: d.raw\n"),
              AllOf(HasSubstr("endian"), HasSubstr("missing")));
  EXPECT_THAT(error_for(nhdr("uint8", "2 2 2", "d.raw", "encoding: raw\n")), HasSubstr("given twice"));
  EXPECT_THAT(error_for("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nspace directions: (1,0.5,0) (0,1,0) (0,0,1)\nencoding: raw\ndata file: d.raw\n"),
              AllOf(HasSubstr("space directions"), HasSubstr("axis-aligned")));
  EXPECT_THAT(error_for("P5 not nrrd\n"), HasSubstr("magic"));
}

TEST(NrrdReader, RawSizeMustMatchExactly) {
  const fs::path dir = testing_files::fresh_test_dir("readers");
  write_file(dir / "v.nhdr", nhdr("uint16", "4 4 4", "v.raw"));
  write_file(dir / "v.raw", std::string(127, '\0'));
  EXPECT_THAT(input_error([&] { read_nrrd(dir / "v.nhdr"); }),
              AllOf(HasSubstr((dir / "v.raw").string()), HasSubstr((dir / "v.nhdr").string()), HasSubstr("too short"), HasSubstr("127"),
                    HasSubstr("128")));
  write_file(dir / "v.raw", std::string(129, '\0'));
  EXPECT_THAT(input_error([&] { read_nrrd(dir / "v.nhdr"); }), AllOf(HasSubstr("too long"), HasSubstr("129"), HasSubstr("128")));
}

TEST(NrrdReader, NanAndInfAreCountedAndLocated) {
  const fs::path dir = testing_files::fresh_test_dir("readers");
  std::vector<float> values(2 * 3 * 4, 1.0f);
  values[7] = std::numeric_limits<float>::quiet_NaN();  // (1, 0, 1)
  values[20] = std::numeric_limits<float>::infinity();
  write_file(dir / "f.raw", std::string(reinterpret_cast<const char*>(values.data()), values.size() * 4));
  write_file(dir / "f.nhdr", nhdr("float", "2 3 4", "f.raw"));
  EXPECT_THAT(input_error([&] { read_nrrd(dir / "f.nhdr"); }),
              AllOf(HasSubstr("f.raw"), HasSubstr("2 of 24"), HasSubstr("NaN"), HasSubstr("index 7"), HasSubstr("(1, 0, 1)")));
}

TEST(NrrdReader, LabelsMustBeIntegers) {
  const fs::path dir = testing_files::fresh_test_dir("readers");
  const std::vector<float> values = {0, 1, 2, 3, 4, 5, 6, 2.5f};
  write_file(dir / "l.raw", std::string(reinterpret_cast<const char*>(values.data()), values.size() * 4));
  write_file(dir / "l.nhdr", nhdr("float", "2 2 2", "l.raw"));
  EXPECT_THAT(input_error([&] { read_nrrd(dir / "l.nhdr", VoxelKind::Labels); }), AllOf(HasSubstr("l.nhdr"), HasSubstr("voxel 7")));
}

TEST(MetaImageReader, TruncatedRawIsAnError) {
  const fs::path dir = testing_files::fresh_test_dir("readers");
  write_file(dir / "m.mhd", "ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\nElementType = MET_USHORT\nElementDataFile = m.raw\n");
  write_file(dir / "m.raw", std::string(100, '\0'));
  EXPECT_THAT(input_error([&] { read_metaimage(dir / "m.mhd"); }),
              AllOf(HasSubstr((dir / "m.raw").string()), HasSubstr("too short"), HasSubstr("100"), HasSubstr("128")));
  write_file(dir / "m.raw", std::string(128, '\0'));
  const Volume v = std::get<Volume>(read_metaimage(dir / "m.mhd"));
  EXPECT_EQ(v.grid.dims, (std::array<int, 3>{4, 4, 4}));
  EXPECT_EQ(v.source_type, ValueType::UInt16);
}

TEST(MetaImageReader, ZlibDataAreDecompressedWholeAndChecked) {
  const fs::path dir = testing_files::fresh_test_dir("readers");
  std::vector<std::uint16_t> samples(64);
  for (std::size_t i = 0; i < samples.size(); ++i) samples[i] = std::uint16_t(1000 + i);
  vtkNew<vtkZLibDataCompressor> zlib;
  auto compress = [&](std::size_t n_bytes) {
    vtkSmartPointer<vtkUnsignedCharArray> c =
        vtkSmartPointer<vtkUnsignedCharArray>::Take(zlib->Compress(reinterpret_cast<const unsigned char*>(samples.data()), n_bytes));
    return std::string(reinterpret_cast<const char*>(c->GetPointer(0)), std::size_t(c->GetNumberOfValues()));
  };
  // CompressedDataSize understated, as in the bundled frog: the whole stream still counts.
  write_file(dir / "z.mhd", "ObjectType = Image\nNDims = 3\nCompressedData = True\nCompressedDataSize = 10\nDimSize = 4 4 4\n"
                            "ElementType = MET_USHORT\nElementDataFile = z.zraw\n");
  write_file(dir / "z.zraw", compress(128));
  const Volume v = std::get<Volume>(read_metaimage(dir / "z.mhd"));
  for (std::size_t i = 0; i < samples.size(); ++i) ASSERT_EQ(v.values[i], float(samples[i])) << i;
  write_file(dir / "z.zraw", compress(100));
  EXPECT_THAT(input_error([&] { read_metaimage(dir / "z.mhd"); }), AllOf(HasSubstr((dir / "z.zraw").string()), HasSubstr("128")));
}

TEST(VtkLegacyReader, OutOfRangePointIndexIsAnError) {
  const fs::path dir = testing_files::fresh_test_dir("readers");
  write_file(dir / "bad.vtk",
             "# vtk DataFile Version 2.0\nbad tetra\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
             "CELLS 1 5\n4 0 1 2 7\nCELL_TYPES 1\n10\n");
  EXPECT_THAT(input_error([&] { read_vtk_legacy(dir / "bad.vtk"); }),
              AllOf(HasSubstr((dir / "bad.vtk").string()), HasSubstr("cell 0"), HasSubstr("point 7"), HasSubstr("[0, 4)")));
}

TEST(VtkLegacyReader, GarbageIsAnErrorNamingTheFile) {
  const fs::path dir = testing_files::fresh_test_dir("readers");
  write_file(dir / "junk.vtk", "this is not vtk\n");
  EXPECT_THAT(input_error([&] { read_vtk_legacy(dir / "junk.vtk"); }), AllOf(HasSubstr((dir / "junk.vtk").string()), HasSubstr("line 1")));
  write_file(dir / "cut.vtk", "# vtk DataFile Version 2.0\ncut\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n0 0 0\n1 0\n");
  EXPECT_THAT(input_error([&] { read_vtk_legacy(dir / "cut.vtk"); }), HasSubstr((dir / "cut.vtk").string()));
}

TEST(CsvReader, TypesQuotesAndMissing) {
  const fs::path dir = testing_files::fresh_test_dir("readers");
  write_file(dir / "t.csv", "name,x,y\r\n\"a, b\",1,2.5\r\n\"say \"\"hi\"\"\",-3,\r\nc,1e3,4\r\n");
  EXPECT_THAT(input_error([&] { read_csv(dir / "t.csv"); }), AllOf(HasSubstr("line 3"), HasSubstr("'y'"), HasSubstr("empty")));
  const Table t = read_csv(dir / "t.csv", {"x"}, EmptyField::Missing);
  ASSERT_EQ(t.columns.size(), 3u);
  EXPECT_FALSE(t.columns[0].numeric);
  EXPECT_EQ(t.columns[0].text[0], "a, b");
  EXPECT_EQ(t.columns[0].text[1], "say \"hi\"");
  EXPECT_TRUE(t.columns[1].numeric);
  EXPECT_EQ(t.columns[1].values, (std::vector<double>{1, -3, 1000}));
  EXPECT_TRUE(std::isnan(t.columns[2].values[1]));
}

TEST(CsvReader, RaggedRowNamesTheLine) {
  const fs::path dir = testing_files::fresh_test_dir("readers");
  write_file(dir / "r.csv", "a,b,c\n1,2,3\n4,5\n6,7,8\n");
  EXPECT_THAT(input_error([&] { read_csv(dir / "r.csv"); }),
              AllOf(HasSubstr((dir / "r.csv").string()), HasSubstr("line 3"), HasSubstr("2 fields"), HasSubstr("3")));
}

TEST(CsvReader, NonNumericValueInDeclaredNumericColumn) {
  const fs::path dir = testing_files::fresh_test_dir("readers");
  write_file(dir / "n.csv", "a,b\n1,2\n3,oops\n");
  EXPECT_FALSE(read_csv(dir / "n.csv").columns[1].numeric);  // undeclared: a text column
  EXPECT_THAT(input_error([&] { read_csv(dir / "n.csv", {"b"}); }),
              AllOf(HasSubstr((dir / "n.csv").string()), HasSubstr("line 3"), HasSubstr("'b'"), HasSubstr("oops")));
  EXPECT_THAT(input_error([&] { read_csv(dir / "n.csv", {"zz"}); }), HasSubstr("zz"));
}

TEST(Writers, VolumeRoundTripsThroughVtiAndNhdr) {
  const fs::path dir = testing_files::fresh_test_dir("readers");
  const Dataset headsq = load_dataset("headsq");
  const Volume& v = *headsq.volume();
  write_vti(v, dir / "headsq.vti");
  write_nhdr(v, dir / "headsq.nhdr");
  EXPECT_EQ(fs::file_size(dir / "headsq.raw"), v.values.size() * 2);  // int16, as on disk
  for (const char* file : {"headsq.vti", "headsq.nhdr"}) {
    const Dataset back = read_data_file(dir / file);
    ASSERT_TRUE(back.volume()) << file;
    EXPECT_EQ(back.volume()->grid.dims, v.grid.dims) << file;
    EXPECT_EQ(back.volume()->grid.spacing, v.grid.spacing) << file;
    EXPECT_EQ(back.volume()->source_type, ValueType::Int16) << file;
    EXPECT_EQ(back.volume()->values, v.values) << file;
  }
  // VTK's own reader sees the same array, named after the data set, with spacing and origin.
  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName((dir / "headsq.vti").c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  vtkDataArray* array = image->GetPointData()->GetArray("headsq");
  ASSERT_NE(array, nullptr);
  EXPECT_EQ(array->GetDataType(), VTK_SHORT);
  ASSERT_EQ(std::size_t(array->GetNumberOfTuples()), v.values.size());
  for (std::size_t i = 0; i < v.values.size(); i += 97) ASSERT_EQ(array->GetComponent(vtkIdType(i), 0), v.values[i]);
  EXPECT_DOUBLE_EQ(image->GetSpacing()[0], 3.2);
  EXPECT_DOUBLE_EQ(image->GetSpacing()[2], 1.5);
}

TEST(Writers, NonZeroOriginIsKept) {
  const fs::path dir = testing_files::fresh_test_dir("readers");
  Volume v;
  v.name = "small";
  v.grid.dims = {2, 2, 2};
  v.grid.spacing = {0.5, 1, 2};
  v.grid.origin = {-1, 2.5, 3};
  v.source_type = ValueType::Float32;
  v.values = {0, 1.5f, -2, 3, 4, 5, 6, 7.25f};
  write_nhdr(v, dir / "s.nhdr");
  write_vti(v, dir / "s.vti");
  for (const char* f : {"s.nhdr", "s.vti"}) {
    const Volume back = std::get<Volume>(read_file_as(dir / f, VoxelKind::Scalars));
    EXPECT_EQ(back.grid.origin, v.grid.origin) << f;
    EXPECT_EQ(back.grid.spacing, v.grid.spacing) << f;
    EXPECT_EQ(back.values, v.values) << f;
  }
}

TEST(Writers, LabelsRoundTrip) {
  const fs::path dir = testing_files::fresh_test_dir("readers");
  const Dataset labels = load_dataset("mri-t1-labels");
  write_vti(*labels.label_volume(), dir / "l.vti");
  write_nhdr(*labels.label_volume(), dir / "l.nhdr");
  for (const char* f : {"l.vti", "l.nhdr"}) {
    const LabelVolume back = std::get<LabelVolume>(read_file_as(dir / f, VoxelKind::Labels));
    EXPECT_EQ(back.source_type, ValueType::UInt8) << f;
    EXPECT_EQ(back.labels, labels.label_volume()->labels) << f;
  }
}

TEST(Writers, MeshesRoundTrip) {
  const fs::path dir = testing_files::fresh_test_dir("readers");
  const Dataset bluntfin = load_dataset("bluntfin");
  write_vts(*bluntfin.mesh(), dir / "b.vts");
  write_vtu(*bluntfin.mesh(), dir / "b.vtu");
  const Mesh vts = std::get<Mesh>(read_vtk_xml(dir / "b.vts"));
  EXPECT_EQ(vts.structured_dims, bluntfin.mesh()->structured_dims);
  EXPECT_EQ(vts.points, bluntfin.mesh()->points);
  ASSERT_NE(vts.find_point_attribute("momentum"), nullptr);
  EXPECT_EQ(vts.find_point_attribute("momentum")->values, bluntfin.mesh()->find_point_attribute("momentum")->values);
  const Mesh vtu = std::get<Mesh>(read_vtk_xml(dir / "b.vtu"));
  EXPECT_EQ(vtu.cell_count(), 39u * 31 * 31);
  EXPECT_EQ(vtu.point_data.size(), bluntfin.mesh()->point_data.size());

  const Dataset disk = load_dataset("disk-out-ref-tet");
  write_vtu(*disk.mesh(), dir / "d.vtu");
  const Mesh back = std::get<Mesh>(read_vtk_xml(dir / "d.vtu"));
  EXPECT_EQ(back.connectivity, disk.mesh()->connectivity);
  EXPECT_EQ(back.cell_types, disk.mesh()->cell_types);
  EXPECT_EQ(back.find_point_attribute("Temp")->values, disk.mesh()->find_point_attribute("Temp")->values);
  EXPECT_THAT(input_error([&] { write_vts(*disk.mesh(), dir / "d.vts"); }), HasSubstr(".vtu"));
  EXPECT_FALSE(fs::exists(dir / "d.vts"));
}

TEST(Writers, TableRoundTrip) {
  const fs::path dir = testing_files::fresh_test_dir("readers");
  const Dataset cars = load_dataset("cars");
  write_csv(*cars.table(), dir / "c.csv");
  const Table back = read_csv(dir / "c.csv", {}, EmptyField::Missing);
  ASSERT_EQ(back.columns.size(), cars.table()->columns.size());
  for (std::size_t c = 0; c < back.columns.size(); ++c) {
    const Column& a = cars.table()->columns[c];
    const Column& b = back.columns[c];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.numeric, b.numeric) << a.name;
    EXPECT_EQ(a.text, b.text) << a.name;
    ASSERT_EQ(a.values.size(), b.values.size());
    for (std::size_t r = 0; r < a.values.size(); ++r)
      EXPECT_TRUE(a.values[r] == b.values[r] || (std::isnan(a.values[r]) && std::isnan(b.values[r]))) << a.name << " row " << r;
  }
}

TEST(Writers, WrongExtensionForTheKindOfData) {
  const fs::path dir = testing_files::fresh_test_dir("readers");
  const Dataset cars = load_dataset("cars");
  EXPECT_THAT(input_error([&] { write_data_file(cars, dir / "c.vti"); }), AllOf(HasSubstr("table"), HasSubstr(".csv")));
  const Dataset neghip = load_dataset("neghip");
  EXPECT_THAT(input_error([&] { write_data_file(neghip, dir / "n.vtu"); }), AllOf(HasSubstr("volume"), HasSubstr(".vti or .nhdr")));
  EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace
}  // namespace fcv
