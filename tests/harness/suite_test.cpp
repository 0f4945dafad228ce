// Suite files: sweeps, overrides, variant lists, budgets, suite lookup.
#include "bench/runner/suite.h"
#include "core/error.h"
#include "tests/harness/harness_test_util.h"

#include <gtest/gtest.h>

namespace fcv::test {
namespace {

nlohmann::json sweep_case(const nlohmann::json& sweep) {
  return {{"name", "az"}, {"scene", test_scene()}, {"reference", "test-reference"}, {"variants", {"test-exact"}}, {"sweep", sweep}};
}

TEST(Suite, AzimuthSweepExpandsToOneCasePerStep) {
  const nlohmann::json j = {{"cases", {sweep_case({{"field", "camera.azimuth"}, {"from", 0}, {"to", 90}, {"step", 1}})}}};
  const Suite s = parse_suite(j, "sweep.json");
  ASSERT_EQ(s.cases.size(), 91u);
  EXPECT_EQ(s.cases.front().name, "az@0");
  EXPECT_EQ(s.cases[30].name, "az@30");
  EXPECT_EQ(s.cases.back().name, "az@90");
  EXPECT_DOUBLE_EQ(s.cases[30].scene.camera.azimuth_deg, 30);
  EXPECT_EQ(s.cases[30].scene.json["camera"]["azimuth"], 30);
  ASSERT_TRUE(s.cases[30].sweep.has_value());
  EXPECT_EQ(s.cases[30].sweep->group, "az");
  EXPECT_EQ(s.cases[30].sweep->field, "camera.azimuth");
  EXPECT_DOUBLE_EQ(s.cases[30].sweep->value, 30);
  EXPECT_EQ(s.name, "sweep");  // from the file name when the suite has none
}

TEST(Suite, FractionalStepsAndValueListsExpand) {
  EXPECT_EQ(parse_suite({{"cases", {sweep_case({{"field", "camera.zoom"}, {"from", 0.5}, {"to", 2}, {"step", 0.25}})}}}, "s.json").cases.size(), 7u);
  EXPECT_EQ(parse_suite({{"cases", {sweep_case({{"field", "camera.azimuth"}, {"from", 90}, {"to", 0}, {"step", -30}})}}}, "s.json").cases.size(), 4u);
  const Suite v = parse_suite({{"cases", {sweep_case({{"field", "test_noise"}, {"values", {0.001, 0.01, 0.1}}})}}}, "s.json");
  ASSERT_EQ(v.cases.size(), 3u);
  EXPECT_EQ(v.cases[1].name, "az@0.01");
  EXPECT_DOUBLE_EQ(v.cases[1].scene.json["test_noise"].get<double>(), 0.01);
}

TEST(Suite, BadSweepIsAnInputError) {
  EXPECT_THROW(parse_suite({{"cases", {sweep_case({{"field", "camera.azimuth"}, {"from", 0}, {"to", 90}, {"step", -1}})}}}, "s.json"), InputError);
  EXPECT_THROW(parse_suite({{"cases", {sweep_case({{"field", "camera.azimuth"}, {"from", 0}, {"to", 90}})}}}, "s.json"), InputError);
}

TEST(Suite, OverridesMergeAndSetDottedPaths) {
  nlohmann::json scene = test_scene();
  apply_override(scene, {{"image", {64, 64}}, {"camera.zoom", 2}, {"camera", {{"elevation", 5}}}});
  EXPECT_EQ(scene["image"], nlohmann::json({64, 64}));
  EXPECT_EQ(scene["camera"]["zoom"], 2);
  EXPECT_EQ(scene["camera"]["elevation"], 5);
  EXPECT_EQ(scene["camera"]["azimuth"], 30);  // merged, not replaced
}

TEST(Suite, ReferenceComesFirstAndDuplicatesCollapse) {
  const Suite s = parse_suite(test_suite_json({"test-exact", "test-reference", "test-noisy"}), "s.json");
  ASSERT_EQ(s.cases.size(), 1u);
  EXPECT_EQ(s.cases[0].variants, (std::vector<std::string>{"test-reference", "test-exact", "test-noisy"}));
  EXPECT_EQ(s.repeat, 3);
}

TEST(Suite, AllVariantsOfTheTechnique) {
  nlohmann::json j = test_suite_json("all");
  const Suite s = parse_suite(j, "s.json");
  const auto& v = s.cases[0].variants;
  EXPECT_EQ(v.front(), "test-reference");
  EXPECT_NE(std::find(v.begin(), v.end(), "test-throws"), v.end());
}

TEST(Suite, CaseBudgetReplacesTheScenes) {
  nlohmann::json j = test_suite_json({"test-exact"});
  j["cases"][0]["budget"] = {{"ssim_min", 0.9}};
  const Suite s = parse_suite(j, "s.json");
  EXPECT_EQ(s.cases[0].budget, nlohmann::json({{"ssim_min", 0.9}}));
  j["cases"][0]["budget"] = {{"psnr_min", 30}};  // no such metric
  EXPECT_THROW(parse_suite(j, "s.json"), InputError);
  EXPECT_TRUE(is_budget_key("rms_rel_max"));
  EXPECT_FALSE(is_budget_key("psnr_db"));
}

TEST(Suite, SceneFilesAreRelativeToTheSuite) {
  const auto dir = fresh_dir("suite_paths");
  std::filesystem::create_directories(dir / "scenes");
  std::filesystem::create_directories(dir / "suites");
  write_json(dir / "scenes" / "ramp.json", test_scene());
  write_json(dir / "suites" / "s.json",
             {{"cases", {{{"name", "ramp"}, {"scene", "../scenes/ramp.json"}, {"override", {{"image", {8, 8}}}},
                          {"reference", "test-reference"}, {"variants", {"test-exact"}}}}}});
  const Suite s = load_suite(find_suite_file((dir / "suites" / "s.json").string()));
  ASSERT_EQ(s.cases.size(), 1u);
  EXPECT_EQ(s.cases[0].scene.width, 8);
  EXPECT_EQ(s.cases[0].scene.file, dir / "suites" / "../scenes/ramp.json");
}

TEST(Suite, UnknownSuiteNameIsAnInputError) {
  EXPECT_THROW(find_suite_file("no-such-suite-anywhere"), InputError);
}

TEST(Suite, DuplicateCaseNamesAreAnInputError) {
  nlohmann::json j = test_suite_json({"test-exact"});
  j["cases"].push_back(j["cases"][0]);
  EXPECT_THROW(parse_suite(j, "s.json"), InputError);
}

}  // namespace
}  // namespace fcv::test
