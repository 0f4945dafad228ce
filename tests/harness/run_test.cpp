// fcv run's result document: every contract field present and typed, failures recorded,
// budgets checked, interleaved timing, images written.
#include "bench/runner/error_metrics.h"
#include "bench/runner/results_file.h"
#include "bench/runner/runner.h"
#include "core/error.h"
#include "tests/harness/harness_test_util.h"

#include <gtest/gtest.h>

#include <sstream>

namespace fcv::test {
namespace {


TEST(Run, EveryContractFieldIsPresentAndTyped) {
  const auto results = run_suite_json(test_suite_json({"test-exact", "test-noisy"}));
  EXPECT_TRUE(results_problems(results).empty()) << results_problems(results).front();
  EXPECT_TRUE(results["fcv_version"].is_string());
  EXPECT_EQ(results["suite"], "harness-test");
  for (const char* k : {"cpu", "os", "compiler", "fcv_version"}) EXPECT_TRUE(results["machine"][k].is_string()) << k;
  EXPECT_GE(results["machine"]["threads"].get<int>(), 1);
  EXPECT_TRUE(results["machine"].contains("git_commit"));
  ASSERT_EQ(results["records"].size(), 3u);
  for (const auto& r : results["records"]) {
    for (const char* k : {"case", "technique", "variant", "dataset"}) EXPECT_TRUE(r[k].is_string()) << k;
    EXPECT_TRUE(r["params"].is_object());
    for (const char* k : {"median", "min", "max"}) EXPECT_TRUE(r["time_ms"][k].is_number()) << k;
    EXPECT_EQ(r["time_ms"]["runs"], 3);
    EXPECT_LE(r["time_ms"]["min"].get<double>(), r["time_ms"]["median"].get<double>());
    EXPECT_LE(r["time_ms"]["median"].get<double>(), r["time_ms"]["max"].get<double>());
    EXPECT_TRUE(r["budget"].is_object());
    EXPECT_TRUE(r["within_budget"].is_boolean());
    EXPECT_TRUE(r["model_bytes"].is_number_unsigned());
    EXPECT_TRUE(r["counters"]["voxels_processed"].is_number());
    EXPECT_TRUE(r["peer"].is_boolean());
    EXPECT_EQ(r["failed"], false);
  }
  const auto& ref = record_of(results, "test-reference");
  EXPECT_TRUE(ref["error"].is_null());
  EXPECT_EQ(ref["params"]["image"], nlohmann::json({16, 12}));
  EXPECT_EQ(ref["model_bytes"], 16 * 12 * 4);
  const auto& exact = record_of(results, "test-exact");
  for (const char* k : {"rmse", "psnr_db", "ssim", "max_abs"}) EXPECT_TRUE(exact["error"][k].is_number()) << k;
  EXPECT_EQ(exact["error"]["psnr_db"], 999.0);
  EXPECT_EQ(exact["error"]["rmse"], 0.0);
  EXPECT_TRUE(exact["within_budget"].get<bool>());
}

TEST(Run, NoiseBeyondTheBudgetIsReported) {
  nlohmann::json suite = test_suite_json({"test-noisy"});
  suite["cases"][0]["scene"]["test_noise"] = 0.1;
  const auto results = run_suite_json(suite);
  const auto& noisy = record_of(results, "test-noisy");
  // RMSE 0.1 in R, 0.05 in G, 0 in B: sqrt(1.25 / 3) * 0.1 -> 23.80 dB < 30 dB
  EXPECT_NEAR(noisy["error"]["psnr_db"].get<double>(), 23.80, 0.01);
  EXPECT_FALSE(noisy["within_budget"].get<bool>());
  ASSERT_TRUE(noisy["budget_violations"].is_array());
  EXPECT_NE(noisy["budget_violations"][0].get<std::string>().find("psnr_db_min"), std::string::npos);
  const auto failures = budget_failures(results);
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_NE(failures[0].find("ramp/test-noisy"), std::string::npos);
}

TEST(Run, AVariantThatThrowsIsRecordedAsFailedNotFatal) {
  const auto results = run_suite_json(test_suite_json({"test-throws", "test-exact"}));
  ASSERT_EQ(results["records"].size(), 3u);
  const auto& thrown = record_of(results, "test-throws");
  EXPECT_EQ(thrown["failed"], true);
  EXPECT_NE(thrown["message"].get<std::string>().find("planted failure"), std::string::npos);
  EXPECT_FALSE(thrown["within_budget"].get<bool>());
  EXPECT_TRUE(thrown["time_ms"].is_null());
  EXPECT_EQ(record_of(results, "test-exact")["failed"], false);
  EXPECT_TRUE(results_problems(results).empty());
  EXPECT_EQ(budget_failures(results).size(), 1u);
}

TEST(Run, AFailedReferenceFailsTheWholeCase) {
  nlohmann::json suite = test_suite_json({"test-exact"});
  suite["cases"][0]["reference"] = "test-throws";
  const auto results = run_suite_json(suite);
  ASSERT_EQ(results["records"].size(), 2u);
  const auto& exact = record_of(results, "test-exact");
  EXPECT_EQ(exact["failed"], true);
  EXPECT_NE(exact["message"].get<std::string>().find("reference"), std::string::npos);
}

TEST(Run, AnUnknownVariantIsRecordedAsFailed) {
  const auto results = run_suite_json(test_suite_json({"no-such-variant"}));
  const auto& r = record_of(results, "no-such-variant");
  EXPECT_EQ(r["failed"], true);
  EXPECT_NE(r["message"].get<std::string>().find("no variant"), std::string::npos);
}

TEST(Run, PeersAreMarked) {
  const auto results = run_suite_json(test_suite_json({"test-slow"}));
  EXPECT_EQ(record_of(results, "test-slow")["peer"], true);
  EXPECT_EQ(record_of(results, "test-reference")["peer"], false);
  EXPECT_GE(record_of(results, "test-slow")["time_ms"]["min"].get<double>(), 1.9);
}

TEST(Run, RepeatOptionOverridesTheSuite) {
  RunOptions o;
  o.repeat = 1;
  EXPECT_EQ(record_of(run_suite_json(test_suite_json({"test-exact"}), o), "test-exact")["time_ms"]["runs"], 1);
  o.repeat = 0;  // the warm-up frame is the only run
  EXPECT_EQ(record_of(run_suite_json(test_suite_json({"test-exact"}), o), "test-exact")["time_ms"]["runs"], 1);
}

TEST(Run, ACaseRepeatCapsTheTimedRounds) {
  nlohmann::json suite = test_suite_json({"test-exact"});  // the suite asks for 3 rounds
  EXPECT_EQ(record_of(run_suite_json(suite), "test-exact")["time_ms"]["runs"], 3);
  suite["cases"][0]["repeat"] = 0;  // e.g. an encoding case: the warm-up run alone
  EXPECT_EQ(record_of(run_suite_json(suite), "test-exact")["time_ms"]["runs"], 1);
  suite["cases"][0]["repeat"] = 2;
  RunOptions o;
  o.repeat = 5;  // a cap, not a floor: the run's --repeat does not raise it
  EXPECT_EQ(record_of(run_suite_json(suite, o), "test-exact")["time_ms"]["runs"], 2);
  suite["cases"][0]["repeat"] = -1;
  EXPECT_THROW(parse_suite(suite, "s.json"), InputError);
}

TEST(Run, TheScenesReferenceFieldIsTheDefaultReference) {
  nlohmann::json suite = test_suite_json({"test-noisy"});
  suite["cases"][0].erase("reference");
  suite["cases"][0]["scene"]["reference"] = "test-exact";
  const Suite s = parse_suite(suite, "s.json");
  EXPECT_EQ(s.cases[0].reference, "test-exact");
  EXPECT_EQ(s.cases[0].variants.front(), "test-exact");
  suite["cases"][0]["reference"] = "test-reference";  // the case's own choice wins
  EXPECT_EQ(parse_suite(suite, "s.json").cases[0].reference, "test-reference");
}

TEST(Run, SweepRecordsCarryTheSweptValue) {
  nlohmann::json suite = test_suite_json({"test-noisy"});
  suite["cases"][0]["sweep"] = {{"field", "test_noise"}, {"values", {0.001, 0.1}}};
  const auto results = run_suite_json(suite);
  ASSERT_EQ(results["records"].size(), 4u);
  const auto& last = results["records"][3];
  EXPECT_EQ(last["case"], "ramp@0.1");
  EXPECT_EQ(last["sweep"]["group"], "ramp");
  EXPECT_EQ(last["sweep"]["field"], "test_noise");
  EXPECT_DOUBLE_EQ(last["sweep"]["value"].get<double>(), 0.1);
  EXPECT_FALSE(last["within_budget"].get<bool>());
  EXPECT_TRUE(results["records"][1]["within_budget"].get<bool>());
}

TEST(Run, ImagesAreWrittenPerCaseAndVariant) {
  RunOptions o;
  o.images_dir = fresh_dir("run_images");
  run_suite_json(test_suite_json({"test-exact", "test-throws"}), o);
  EXPECT_TRUE(std::filesystem::is_regular_file(o.images_dir / "ramp" / "test-reference.png"));
  EXPECT_TRUE(std::filesystem::is_regular_file(o.images_dir / "ramp" / "test-exact.png"));
  EXPECT_FALSE(std::filesystem::exists(o.images_dir / "ramp" / "test-throws.png"));
}

TEST(Run, ProgressGoesToTheGivenStream) {
  std::ostringstream log;
  RunOptions o;
  o.progress = &log;
  run_suite_json(test_suite_json({"test-exact"}), o);
  EXPECT_NE(log.str().find("[1/1] ramp"), std::string::npos);
  EXPECT_NE(log.str().find("ETA"), std::string::npos);
}

TEST(Run, FieldErrorsAreRelativeToTheReferenceRange) {
  RenderOutput ref, test;
  ref.field = {0, 1, 2, 4};
  test.field = {0, 1, 2, 4.4};
  const auto e = error_between(ref, test);
  EXPECT_NEAR(e["max_rel"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(e["rms_rel"].get<double>(), 0.05, 1e-12);
  EXPECT_EQ(budget_violations(e, {{"rms_rel_max", 0.01}}).size(), 1u);
  EXPECT_TRUE(budget_violations(e, {{"psnr_db_min", 30}}).empty());  // not a field metric: unchecked
}

}  // namespace
}  // namespace fcv::test
