// fcv compare: passes identical files, catches a planted 2x slowdown and a planted PSNR drop,
// and is not fooled by a machine that is slower overall.
#include "bench/runner/compare.h"
#include "tests/harness/harness_test_util.h"

#include <gtest/gtest.h>

namespace fcv::test {
namespace {

const std::filesystem::path kFixture = std::filesystem::path(__FILE__).parent_path() / "fixtures" / "results_fixture.json";

nlohmann::json& record(nlohmann::json& results, const std::string& case_name, const std::string& variant) {
  for (auto& r : results["records"])
    if (r["case"] == case_name && r["variant"] == variant) return r;
  throw std::runtime_error("no record " + case_name + "/" + variant);
}

void scale_time(nlohmann::json& r, double f) {
  for (const char* k : {"median", "min", "max"}) r["time_ms"][k] = r["time_ms"][k].get<double>() * f;
}

std::string compare_files(const nlohmann::json& changed, const std::string& name, int& exit_code, const std::string& extra = "") {
  const auto dir = fresh_dir("compare_" + name);
  write_json(dir / "new.json", changed);
  const auto r = run_fcv("compare '" + kFixture.string() + "' '" + (dir / "new.json").string() + "' " + extra);
  exit_code = r.exit_code;
  return r.output;
}

TEST(Compare, IdenticalFilesPass) {
  int rc = -1;
  const auto out = compare_files(read_json(kFixture), "identical", rc);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("0 regressions"), std::string::npos) << out;
  EXPECT_NE(out.find("neghip-dvr"), std::string::npos);
}

TEST(Compare, CatchesAPlantedTwofoldSlowdown) {
  auto changed = read_json(kFixture);
  scale_time(record(changed, "neghip-dvr", "shearwarp"), 2.0);
  int rc = -1;
  const auto out = compare_files(changed, "slowdown", rc);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("REGRESSION: slower 2.00x"), std::string::npos) << out;
  EXPECT_NE(out.find("1 regression "), std::string::npos) << out;
}

TEST(Compare, ThresholdIsAnOption) {
  auto changed = read_json(kFixture);
  scale_time(record(changed, "neghip-dvr", "shearwarp"), 2.0);
  int rc = -1;
  const auto out = compare_files(changed, "threshold", rc, "--max-slowdown 2.5");
  EXPECT_EQ(rc, 0) << out;
}

TEST(Compare, CatchesAPlantedPsnrDrop) {
  auto changed = read_json(kFixture);
  record(changed, "head-contour", "shearwarp")["error"]["psnr_db"] = 35.0;  // 41.9 -> 35 dB: RMSE x2.2
  int rc = -1;
  const auto out = compare_files(changed, "psnr", rc);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("REGRESSION: error 2.21x"), std::string::npos) << out;
  EXPECT_NE(out.find("41.9->35.0 dB"), std::string::npos) << out;
}

TEST(Compare, CatchesANewFailureAndAMissingRecord) {
  auto changed = read_json(kFixture);
  auto& r = record(changed, "blob-rbf", "octree-cpu");
  r["failed"] = true;
  r["message"] = "boom";
  auto& records = changed["records"];
  records.erase(records.begin());  // neghip-dvr/reference
  int rc = -1;
  const auto out = compare_files(changed, "failure", rc);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("REGRESSION: failed: boom"), std::string::npos) << out;
  EXPECT_NE(out.find("missing from the results"), std::string::npos) << out;
}

TEST(Compare, MalformedInputIsExitTwo) {
  const auto dir = fresh_dir("compare_bad");
  write_json(dir / "bad.json", {{"records", {{{"case", "x"}}}}});
  const auto r = run_fcv("compare '" + kFixture.string() + "' '" + (dir / "bad.json").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.json"), std::string::npos) << r.output;
}

TEST(Compare, AMachineSlowerOverallIsNotARegression) {
  const auto base = read_json(kFixture);
  auto changed = base;
  for (auto& r : changed["records"])
    if (r["time_ms"].is_object()) scale_time(r, 1.8);
  const Comparison c = compare_results(base, changed, {});
  EXPECT_EQ(c.regression_count(), 0u) << format_comparison(c, {});
  for (const auto& row : c.rows) {
    if (row.raw_slowdown) {
      EXPECT_NEAR(*row.raw_slowdown, 1.8, 1e-9);
    }
  }
}

TEST(Compare, OnlyTheVariantSlowerIsARegressionEvenWhenTheReferenceGotFaster) {
  const auto base = read_json(kFixture);
  auto changed = base;
  scale_time(record(changed, "tooth-mip", "reference"), 0.5);
  const Comparison c = compare_results(base, changed, {});
  for (const auto& row : c.rows) {
    if (row.case_name != "tooth-mip" || row.variant != "shearwarp") continue;
    ASSERT_TRUE(row.relative_slowdown.has_value());
    EXPECT_NEAR(*row.relative_slowdown, 2.0, 1e-9);
    EXPECT_TRUE(row.regressions.empty());  // raw time unchanged: noise in the reference, not a regression
  }
}

TEST(Compare, MoreWorkIsARegressionWhateverTheTime) {
  const auto base = read_json(kFixture);
  auto changed = base;
  record(changed, "neghip-dvr", "shearwarp")["counters"]["voxels_processed"] = 98304 * 3;
  const Comparison c = compare_results(base, changed, {});
  EXPECT_EQ(c.regression_count(), 1u);
  EXPECT_NE(format_comparison(c, {}).find("more work 3.00x"), std::string::npos);
}

}  // namespace
}  // namespace fcv::test
