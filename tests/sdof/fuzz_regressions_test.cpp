// Regressions of the faults the fuzz targets found in sdof's readers (fuzz/README.md,
// reports/reliability.md): each input is also in the corpus (fuzz/corpus/<target>/reg-*), and
// every reg-* input of the fen, listing and geojson targets is read back here under the
// targets' contract (an object or an InputError, nothing else).
#include "core/error.h"
#include "reference/sdof/applications.h"
#include "reference/sdof/chess.h"
#include "tests/common/input_error.h"
#include "tests/common/test_files.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace fcv::sdof_fuzz_regressions {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using nlohmann::json;
using testing_files::fresh_test_dir;
using testing_files::slurp;
using testing_files::write_file;

const fs::path kCorpus = fs::path(FCV_SOURCE_ROOT) / "fuzz" / "corpus";

sdof::Frame build(json scene, const fs::path& file) {
  scene["technique"] = "sdof";
  scene["dataset"] = "none";
  return sdof::build_application(Scene::parse(scene, file), 1);
}

// Two positions more than DBL_MAX apart: the map's fit scaled by 0 and placed every shape at
// NaN, which pixel_box converted to int (UBSan: inf is outside the range of int; reg-extent-overflow).
TEST(SdofFuzzRegressions, MapExtentBeyondDoubleIsAnInputError) {
  const fs::path dir = fresh_test_dir("sdof");
  write_file(dir / "far.geojson", slurp(kCorpus / "geojson" / "reg-extent-overflow"));
  const json scene = {{"application", "map"}, {"image", {64, 48}}, {"geojson", "far.geojson"}};
  EXPECT_THAT(input_error([&] { build(scene, dir / "s.json"); }), HasSubstr("far.geojson: the features' extent is too large"));
  // the control: the same line within range draws
  write_file(dir / "near.geojson", R"({"type": "FeatureCollection", "features": [{"type": "Feature", "properties": {"layer": "roads"},
    "geometry": {"type": "LineString", "coordinates": [[-1e307, 0], [1e307, 1]]}}]})");
  json near = scene;
  near["geojson"] = "near.geojson";
  EXPECT_EQ(build(near, dir / "s.json").objects.size(), 2u);  // the land and the roads
}

// Every reg-* input of the sdof targets under their contract (as fuzz/targets/{fen,listing,geojson}.cpp run them).
TEST(SdofFuzzRegressions, RegressionInputsAreObjectsOrInputErrors) {
  const fs::path dir = fresh_test_dir("sdof");
  int inputs = 0;
  for (const char* target : {"fen", "listing", "geojson"}) {
    for (const fs::path& input : testing_files::fuzz_regression_inputs(target)) {
      ++inputs;
      const std::string bytes = slurp(input);
      try {
        if (std::string(target) == "fen") {
          (void)sdof::chess::parse_fen(bytes, "in.fen");
        } else if (std::string(target) == "listing") {
          write_file(dir / "in.csv", bytes);
          (void)build({{"application", "files"}, {"image", {256, 160}}, {"listing", "in.csv"}, {"row_height", 8}}, dir / "s.json");
        } else {
          write_file(dir / "in.geojson", bytes);
          (void)build({{"application", "map"}, {"image", {128, 96}}, {"geojson", "in.geojson"}}, dir / "s.json");
        }
      } catch (const InputError&) {
      } catch (const std::exception& x) {
        ADD_FAILURE() << input << ": not an InputError: " << x.what();
      }
    }
  }
  EXPECT_GE(inputs, 1);
}

}  // namespace fcv::sdof_fuzz_regressions
