// Suites that compose (issue 12): includes by name, "variants": "all" meaning the variants that
// render the case's mode, thread-count expansion, per-point budgets of a sweep. A test
// technique with two modes is registered here, from outside any technique folder.
#include "bench/runner/suite.h"
#include "core/error.h"
#include "core/registry.h"
#include "tests/harness/harness_test_util.h"

#include <gtest/gtest.h>

namespace fcv::test {
namespace {

class NothingVariant : public Variant {
 public:
  void prepare(const Scene&, const RenderSettings&) override {}
  RenderOutput render() override { return {}; }
  std::size_t model_bytes() const override { return 0; }
};

TechniqueInfo two_mode_technique() {
  TechniqueInfo t;
  t.name = "suite-test";
  t.description = "test only: two modes";
  t.modes = {{"draw", {"image"}, "reference"}, {"count", {"rows"}, "counter-reference"}};
  return t;
}

FCV_REGISTER_TECHNIQUE(suite_test, two_mode_technique());
FCV_REGISTER_VARIANT_FOR_MODES(suite_test_reference, "suite-test", "reference", "test only: draw", false, std::vector<std::string>{"draw"},
                               [] { return std::make_unique<NothingVariant>(); });
FCV_REGISTER_VARIANT_FOR_MODES(suite_test_fast, "suite-test", "fast", "test only: draw", false, std::vector<std::string>{"draw"},
                               [] { return std::make_unique<NothingVariant>(); });
FCV_REGISTER_VARIANT_FOR_MODES(suite_test_counter_ref, "suite-test", "counter-reference", "test only: count", false,
                               std::vector<std::string>{"count"}, [] { return std::make_unique<NothingVariant>(); });
FCV_REGISTER_VARIANT_FOR_MODES(suite_test_counter, "suite-test", "counter", "test only: count", false,
                               std::vector<std::string>{"count"}, [] { return std::make_unique<NothingVariant>(); });

nlohmann::json scene_of_mode(const std::string& mode) {
  return {{"technique", "suite-test"}, {"dataset", "gaussian-blob:size=8"}, {"mode", mode}, {"image", {8, 8}}};
}

TEST(SuiteCompose, AllMeansTheVariantsThatRenderTheMode) {
  const Suite s = parse_suite({{"cases", {{{"name", "d"}, {"scene", scene_of_mode("draw")}, {"budget", {{"psnr_db_min", 30}}}},
                                          {{"name", "c"}, {"scene", scene_of_mode("count")}, {"budget", {{"rmse_max", 0.1}}}}}}},
                              "compose.json");
  ASSERT_EQ(s.cases.size(), 2u);
  EXPECT_EQ(s.cases[0].variants, (std::vector<std::string>{"reference", "fast"}));
  // the count mode's reference is its descriptor's, and only the count variants run
  EXPECT_EQ(s.cases[1].reference, "counter-reference");
  EXPECT_EQ(s.cases[1].variants, (std::vector<std::string>{"counter-reference", "counter"}));
}

TEST(SuiteCompose, AnUnknownModeNamesTheModes) {
  try {
    parse_suite({{"cases", {{{"name", "x"}, {"scene", scene_of_mode("paint")}}}}}, "compose.json");
    FAIL() << "accepted an unknown mode";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("draw, count"), std::string::npos) << e.what();
  }
}

TEST(SuiteCompose, ThreadCountsExpandIntoNamedCases) {
  const Suite s = parse_suite({{"cases", {{{"name", "ramp"}, {"scene", test_scene()}, {"reference", "test-reference"},
                                           {"variants", {"test-exact"}}, {"threads", {1, 0}}}}}},
                              "threads.json");
  ASSERT_EQ(s.cases.size(), 2u);
  EXPECT_EQ(s.cases[0].name, "ramp@1t");
  EXPECT_EQ(*s.cases[0].threads, 1);
  EXPECT_EQ(s.cases[1].name, "ramp@all");
  EXPECT_EQ(*s.cases[1].threads, 0);
  EXPECT_THROW(parse_suite({{"cases", {{{"name", "r"}, {"scene", test_scene()}, {"threads", {-1}}}}}}, "t.json"), InputError);
}

TEST(SuiteCompose, SweepBudgetsPerPoint) {
  const nlohmann::json c = {{"name", "noise"}, {"scene", test_scene()}, {"reference", "test-reference"}, {"variants", {"test-noisy"}},
                            {"sweep", {{"field", "test_noise"}, {"values", {0.01, 0.1}},
                                       {"budgets", {{{"max_abs_max", 0.015}}, {{"max_abs_max", 0.15}}}}}},
                            {"budget", {{"psnr_db_min", 30}}}};
  const Suite s = parse_suite({{"cases", {c}}}, "s.json");
  ASSERT_EQ(s.cases.size(), 2u);
  EXPECT_DOUBLE_EQ(s.cases[0].budget["max_abs_max"].get<double>(), 0.015);
  EXPECT_DOUBLE_EQ(s.cases[1].budget["max_abs_max"].get<double>(), 0.15);
  EXPECT_FALSE(s.cases[1].budget.contains("psnr_db_min"));  // a point's budget replaces the case's
  nlohmann::json bad = c;
  bad["sweep"]["budgets"] = {{{"loudness_max", 1}}, {{"max_abs_max", 1}}};
  EXPECT_THROW(parse_suite({{"cases", {bad}}}, "s.json"), InputError);
  bad["sweep"]["budgets"] = {{{"max_abs_max", 1}}};  // one budget for two values
  EXPECT_THROW(parse_suite({{"cases", {bad}}}, "s.json"), InputError);
}

TEST(SuiteCompose, SweepsSetArrayElementsMorePathsAndFormattedStrings) {
  nlohmann::json c = {{"name", "size"}, {"scene", test_scene()}, {"reference", "test-reference"}, {"variants", {"test-exact"}},
                      {"budget", {{"psnr_db_min", 30}}},
                      {"sweep", {{"field", "image.0"}, {"also", {"image.1"}}, {"values", {20, 40}}, {"kind", "growth"}}}};
  Suite s = parse_suite({{"cases", {c}}}, "s.json");
  ASSERT_EQ(s.cases.size(), 2u);
  EXPECT_EQ(s.cases[1].scene.width, 40);
  EXPECT_EQ(s.cases[1].scene.height, 40);
  EXPECT_EQ(s.cases[1].sweep->kind, "growth");
  c["sweep"] = {{"field", "dataset"}, {"format", "gaussian-blob:size={}"}, {"values", {8, 16}}};
  s = parse_suite({{"cases", {c}}}, "s.json");
  EXPECT_EQ(s.cases[1].scene.dataset.name, "gaussian-blob:size=16");
  c["sweep"] = {{"field", "image.2"}, {"values", {8}}};  // [w, h] has no element 2
  EXPECT_THROW(parse_suite({{"cases", {c}}}, "s.json"), InputError);
}

TEST(SuiteCompose, IncludesCasesOfAnotherSuiteByName) {
  const auto dir = fresh_dir("suite_include");
  write_json(dir / "base.json", {{"name", "base"},
                                 {"cases", {{{"name", "one"}, {"scene", test_scene()}, {"reference", "test-reference"}, {"variants", {"test-exact"}}},
                                            {{"name", "two"}, {"scene", test_scene()}, {"reference", "test-reference"}, {"variants", {"test-noisy"}},
                                             {"sweep", {{"field", "test_noise"}, {"values", {0.01, 0.02}}}}}}}});
  write_json(dir / "all.json", {{"name", "all"}, {"cases", {{{"include", "base"}}}}});
  write_json(dir / "some.json", {{"name", "some"}, {"cases", {{{"include", "base"}, {"cases", {"two"}}}}}});
  write_json(dir / "missing.json", {{"name", "missing"}, {"cases", {{{"include", "base"}, {"cases", {"three"}}}}}});
  const Suite all = load_suite(dir / "all.json");
  ASSERT_EQ(all.cases.size(), 3u);
  EXPECT_EQ(all.cases[0].name, "one");
  const Suite some = load_suite(dir / "some.json");
  ASSERT_EQ(some.cases.size(), 2u);
  EXPECT_EQ(some.cases[1].name, "two@0.02");
  EXPECT_THROW(load_suite(dir / "missing.json"), InputError);
}

TEST(SuiteCompose, AnIncludeCycleIsAnInputError) {
  const auto dir = fresh_dir("suite_cycle");
  write_json(dir / "a.json", {{"name", "a"}, {"cases", {{{"include", "b"}}}}});
  write_json(dir / "b.json", {{"name", "b"}, {"cases", {{{"include", "a"}}}}});
  try {
    load_suite(dir / "a.json");
    FAIL() << "accepted a cycle";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("includes itself"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fcv::test
