// `fcv info` and `fcv convert` as a user runs them: exit statuses, messages on stderr that name
// the file and the field or line, and no output file left behind by a failed conversion.
#include "tests/common/test_files.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

struct FcvRun {
  int status = -1;
  std::string out, err;
};

using fcv::testing_files::slurp;
using fcv::testing_files::write_file;

fs::path temp_dir() { return fcv::testing_files::fresh_test_dir("cli_data"); }

// Runs fcv with `args` (each single-quoted), capturing stdout and stderr.
FcvRun fcv(const std::vector<std::string>& args, const fs::path& dir) {
  std::string command = std::string("'") + FCV_EXE + "'";
  for (const auto& a : args) command += " '" + a + "'";
  command += " >'" + (dir / "stdout.txt").string() + "' 2>'" + (dir / "stderr.txt").string() + "'";
  FcvRun r;
  const int raw = std::system(command.c_str());
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(dir / "stdout.txt");
  r.err = slurp(dir / "stderr.txt");
  return r;
}

// Files in `dir` other than the captured output.
std::vector<std::string> outputs_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& f : fs::directory_iterator(dir)) {
    const std::string n = f.path().filename().string();
    if (n != "stdout.txt" && n != "stderr.txt" && n.find("input") != 0) names.push_back(n);
  }
  return names;
}

// Converting `input` must fail with status 2, a message with every one of `expected`, and no output.
void expect_bad_input(const fs::path& dir, const std::string& input, const std::vector<std::string>& expected) {
  for (const char* ext : {".vti", ".nhdr"}) {
    const FcvRun r = fcv({"convert", input, "--out", (dir / (std::string("out") + ext)).string()}, dir);
    EXPECT_EQ(r.status, 2) << r.err;
    for (const auto& e : expected) EXPECT_THAT(r.err, HasSubstr(e));
    EXPECT_EQ(outputs_in(dir), std::vector<std::string>{}) << "a failed conversion left files behind";
  }
  const FcvRun info = fcv({"info", input}, dir);
  EXPECT_EQ(info.status, 2);
  for (const auto& e : expected) EXPECT_THAT(info.err, HasSubstr(e));
}

std::string nhdr(const std::string& type, const std::string& sizes, const std::string& data_file) {
  return "NRRD0004\ntype: " + type + "\ndimension: 3\nsizes: " + sizes + "\nspacings: 1 1 1\nendian: little\nencoding: raw\ndata file: " +
         data_file + "\n";
}

TEST(CliInfo, DescribesEveryKindOfData) {
  const fs::path dir = temp_dir();
  FcvRun r = fcv({"info", "neghip", "--json"}, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["kind"], "volume");
  EXPECT_EQ(j["format"], "nrrd");
  EXPECT_EQ(j["dimensions"], nlohmann::json({64, 64, 64}));
  EXPECT_EQ(j["value_type"], "uint8");
  EXPECT_EQ(j["range"], nlohmann::json({0, 255}));

  r = fcv({"info", "mri-t1-labels", "--json"}, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["kind"], "labels");
  ASSERT_EQ(j["labels"].size(), 7u);
  EXPECT_EQ(j["labels"][1]["voxels"], 729202);

  r = fcv({"info", "disk-out-ref", "--json"}, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["points"], 8499);
  EXPECT_EQ(j["cell_types"]["hexahedron"], 7472);
  bool has_v = false;
  for (const auto& a : j["point_attributes"])
    if (a["name"] == "V") has_v = a["components"] == 3 && a["range"].size() == 3;
  EXPECT_TRUE(has_v);

  r = fcv({"info", "cars"}, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, AllOf(HasSubstr("rows:"), HasSubstr("406"), HasSubstr("Origin (text)"), HasSubstr("8 missing")));

  r = fcv({"info", "bluntfin"}, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, AllOf(HasSubstr("curvilinear"), HasSubstr("40 x 32 x 32"), HasSubstr("momentum (3 components)")));
}

TEST(CliConvert, VolumeRoundTripThroughVtiAndNhdr) {
  const fs::path dir = temp_dir();
  for (const char* file : {"neghip.vti", "neghip.nhdr"}) {
    FcvRun r = fcv({"convert", "neghip", "--out", (dir / file).string()}, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    r = fcv({"info", (dir / file).string(), "--json"}, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["dimensions"], nlohmann::json({64, 64, 64})) << file;
    EXPECT_EQ(j["value_type"], "uint8") << file;
    EXPECT_EQ(j["range"], nlohmann::json({0, 255})) << file;
  }
  EXPECT_EQ(slurp(dir / "neghip.raw"), slurp(fs::path(FCV_SOURCE_ROOT) / "datasets/neghip/neghip_64x64x64_uint8.raw"));
}

TEST(CliConvert, MeshesAndTables) {
  const fs::path dir = temp_dir();
  EXPECT_EQ(fcv({"convert", "office", "--out", (dir / "office.vts").string()}, dir).status, 0);
  EXPECT_EQ(fcv({"convert", "tetramesh", "--out", (dir / "tetra.vtu").string()}, dir).status, 0);
  EXPECT_EQ(fcv({"convert", "flights-200k", "--out", (dir / "flights.csv").string()}, dir).status, 0);
  const FcvRun r = fcv({"info", (dir / "tetra.vtu").string(), "--json"}, dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["cells"], 160);
  EXPECT_EQ(slurp(dir / "flights.csv").substr(0, 19), "delay,distance,time");
}

TEST(CliConvert, WrongExtensionForTheData) {
  const fs::path dir = temp_dir();
  FcvRun r = fcv({"convert", "cars", "--out", (dir / "cars.vti").string()}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, AllOf(HasSubstr("cars.vti"), HasSubstr("table")));
  r = fcv({"convert", "tetramesh", "--out", (dir / "t.vts").string()}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr(".vtu"));
  r = fcv({"convert", "neghip", "--out", (dir / "n.png").string()}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr(".png"));
  EXPECT_EQ(outputs_in(dir), std::vector<std::string>{});
}

TEST(CliBadInput, RawShorterThanHeaderSays) {
  const fs::path dir = temp_dir();
  write_file(dir / "input.nhdr", nhdr("uint16", "4 4 4", "input.raw"));
  write_file(dir / "input.raw", std::string(100, '\0'));
  expect_bad_input(dir, (dir / "input.nhdr").string(), {(dir / "input.raw").string(), "too short", "100", "128"});
}

TEST(CliBadInput, RawLongerThanHeaderSays) {
  const fs::path dir = temp_dir();
  write_file(dir / "input.nhdr", nhdr("uint8", "4 4 4", "input.raw"));
  write_file(dir / "input.raw", std::string(65, '\0'));
  expect_bad_input(dir, (dir / "input.nhdr").string(), {(dir / "input.raw").string(), "too long", "65", "64"});
}

TEST(CliBadInput, ZeroAndNegativeSizes) {
  const fs::path dir = temp_dir();
  write_file(dir / "input.raw", std::string(64, '\0'));
  write_file(dir / "input.nhdr", nhdr("uint8", "4 0 4", "input.raw"));
  expect_bad_input(dir, (dir / "input.nhdr").string(), {(dir / "input.nhdr").string(), "sizes", "line 4", "positive"});
  write_file(dir / "input.nhdr", nhdr("uint8", "4 4 -4", "input.raw"));
  expect_bad_input(dir, (dir / "input.nhdr").string(), {(dir / "input.nhdr").string(), "sizes", "-4"});
}

TEST(CliBadInput, UnknownType) {
  const fs::path dir = temp_dir();
  write_file(dir / "input.raw", std::string(64, '\0'));
  write_file(dir / "input.nhdr", nhdr("quaternion", "4 4 4", "input.raw"));
  expect_bad_input(dir, (dir / "input.nhdr").string(), {(dir / "input.nhdr").string(), "field 'type'", "line 2", "quaternion"});
}

TEST(CliBadInput, SizesWhoseProductOverflows) {
  const fs::path dir = temp_dir();
  write_file(dir / "input.raw", std::string(64, '\0'));
  write_file(dir / "input.nhdr", nhdr("uint8", "2000000000 2000000000 2000000000", "input.raw"));
  expect_bad_input(dir, (dir / "input.nhdr").string(), {(dir / "input.nhdr").string(), "sizes", "overflow"});
  write_file(dir / "input.nhdr", nhdr("float", "100000 100000 1000", "input.raw"));
  expect_bad_input(dir, (dir / "input.nhdr").string(), {(dir / "input.nhdr").string(), "sizes", "memory"});
}

TEST(CliBadInput, NanAndInfInFloatRaw) {
  const fs::path dir = temp_dir();
  std::vector<float> values(4 * 4 * 4, 0.5f);
  values[21] = std::numeric_limits<float>::infinity();  // (1, 1, 1)
  values[40] = std::numeric_limits<float>::quiet_NaN();
  values[63] = -std::numeric_limits<float>::infinity();
  write_file(dir / "input.raw", std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float)));
  write_file(dir / "input.nhdr", nhdr("float", "4 4 4", "input.raw"));
  expect_bad_input(dir, (dir / "input.nhdr").string(), {"input.raw", "3 of 64", "Inf", "index 21", "(1, 1, 1)"});
}

TEST(CliBadInput, TruncatedRawBehindMetaImage) {
  const fs::path dir = temp_dir();
  write_file(dir / "input.mhd", "ObjectType = Image\nNDims = 3\nDimSize = 8 8 8\nElementType = MET_SHORT\nElementDataFile = input.raw\n");
  write_file(dir / "input.raw", std::string(1000, '\0'));
  expect_bad_input(dir, (dir / "input.mhd").string(), {(dir / "input.raw").string(), "too short", "1000", "1024"});
}

TEST(CliBadInput, UnknownDatasetNameListsCloseMatches) {
  const fs::path dir = temp_dir();
  expect_bad_input(dir, "neghp", {"neghp", "neghip"});
  const FcvRun r = fcv({"info", "mri-t2"}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("mri-t1"));
}

TEST(CliBadInput, CsvRaggedRow) {
  const fs::path dir = temp_dir();
  write_file(dir / "input.csv", "a,b,c\n1,2,3\n4,5,6\n7,8\n9,10,11\n");
  const FcvRun r = fcv({"convert", (dir / "input.csv").string(), "--out", (dir / "out.csv").string()}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, AllOf(HasSubstr((dir / "input.csv").string()), HasSubstr("line 4"), HasSubstr("2 fields")));
  EXPECT_EQ(outputs_in(dir), std::vector<std::string>{});
}

TEST(CliBadInput, CsvEmptyValueInNumericColumn) {
  const fs::path dir = temp_dir();
  write_file(dir / "input.csv", "name,x\nfirst,1\nsecond,\nthird,3\n");
  const FcvRun r = fcv({"convert", (dir / "input.csv").string(), "--out", (dir / "out.csv").string()}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, AllOf(HasSubstr((dir / "input.csv").string()), HasSubstr("line 3"), HasSubstr("'x'"), HasSubstr("empty")));
  EXPECT_EQ(outputs_in(dir), std::vector<std::string>{});
}

TEST(CliBadInput, MeshWithOutOfRangePointIndex) {
  const fs::path dir = temp_dir();
  write_file(dir / "input.vtk",
             "# vtk DataFile Version 2.0\nbad\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 5 float\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 1\n"
             "CELLS 2 10\n4 0 1 2 3\n4 1 2 3 9\nCELL_TYPES 2\n10\n10\n");
  const FcvRun r = fcv({"convert", (dir / "input.vtk").string(), "--out", (dir / "out.vtu").string()}, dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, AllOf(HasSubstr((dir / "input.vtk").string()), HasSubstr("cell 1"), HasSubstr("point 9"), HasSubstr("[0, 5)")));
  EXPECT_EQ(outputs_in(dir), std::vector<std::string>{});
}

}  // namespace
