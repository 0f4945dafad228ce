// Regressions of the faults the fuzz targets found in the harness's readers (fuzz/README.md,
// reports/reliability.md); each input here is also in fuzz/corpus/suite/ as a reg-* file.
#include "bench/runner/results_file.h"
#include "bench/runner/suite.h"
#include "core/error.h"
#include "tests/common/input_error.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace fcv::fuzz_regressions {

using ::testing::HasSubstr;

// A case without "scene" reached nlohmann's at("scene"), whose out_of_range is no InputError
// (fuzz/corpus/suite/reg-case-without-scene).
TEST(FuzzRegressions, SuiteCaseWithoutSceneIsAnInputError) {
  const nlohmann::json suite = nlohmann::json::parse(R"({"name": "s", "cases": [{"name": "c", "variants": ["reference"]}]})");
  EXPECT_THAT(input_error([&] { parse_suite(suite, "s.json"); }), HasSubstr("scene: missing required field"));
}

// A number beyond double's range in a suite file is malformed JSON, an InputError (core/json_fields.cpp).
TEST(FuzzRegressions, SuiteWithAnOverflowingNumberIsAnInputError) {
  const std::filesystem::path file = std::filesystem::path(FCV_TEST_TMP) / "fuzz_regressions_overflow.json";
  std::filesystem::create_directories(file.parent_path());
  {
    std::ofstream(file) << R"({"name": "s", "repeat": 1e400, "cases": []})";
  }
  EXPECT_THAT(input_error([&] { load_suite(file); }), HasSubstr("number overflow"));
}

// A record whose "failed" is not a boolean reached r.value("failed", false), whose type_error is
// no InputError (fuzz/corpus/results/reg-failed-not-boolean).
TEST(FuzzRegressions, ResultRecordWithANonBooleanFailed) {
  const nlohmann::json record = nlohmann::json::parse(R"({"case": "c", "variant": "v", "technique": "t", "failed": "row"})");
  const auto problems = record_problems(record);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_THAT(problems.front(), HasSubstr("failed: expected true or false"));
}

}  // namespace fcv::fuzz_regressions
