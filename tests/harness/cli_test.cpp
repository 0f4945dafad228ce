// The fcv command end to end with the real variants: fcv run quick, fcv render --metrics
// (one record shaped like a result record), bad input.
#include "bench/runner/results_file.h"
#include "tests/harness/harness_test_util.h"

#include <gtest/gtest.h>

namespace fcv::test {
namespace {

// neghip (64^3) at 32x32: the reference takes tens of milliseconds, shear-warp differs from it.
nlohmann::json neghip_scene() {
  return {{"technique", "twolevel"},
          {"dataset", "neghip"},
          {"camera", {{"azimuth", 30}, {"elevation", 20}}},
          {"image", {32, 32}},
          {"objects", {{{"label", 1}, {"mode", "dvr"}}}},
          {"budget", {{"psnr_db_min", 30}}}};
}

TEST(Cli, RunQuickWritesAValidResultFile) {
  const auto dir = fresh_dir("cli_run_quick");
  const auto r = run_fcv("run quick --repeat 1 --out '" + (dir / "quick.json").string() + "' --images '" +
                         (dir / "images").string() + "'");
  // The quick suite is within its budgets: exit 0, and every record says so.
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("fcv run: [1/"), std::string::npos) << r.output;
  const auto results = read_json(dir / "quick.json");
  const auto problems = results_problems(results);
  EXPECT_TRUE(problems.empty()) << problems.front();
  EXPECT_EQ(results["suite"], "quick");
  ASSERT_GE(results["records"].size(), 4u);
  for (const auto& rec : results["records"]) EXPECT_TRUE(rec["within_budget"].get<bool>()) << rec.dump();
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "images" / "neghip-dvr-64" / "reference.png"));
}

TEST(Cli, RenderMetricsWritesOneResultRecord) {
  const auto dir = fresh_dir("cli_render_metrics");
  write_json(dir / "scene.json", neghip_scene());
  const auto r = run_fcv("render '" + (dir / "scene.json").string() + "' --variant shearwarp --out '" +
                         (dir / "out.png").string() + "' --metrics '" + (dir / "metrics.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto record = read_json(dir / "metrics.json");
  const auto problems = record_problems(record);
  EXPECT_TRUE(problems.empty()) << problems.front();
  EXPECT_EQ(record["case"], "scene");
  EXPECT_EQ(record["variant"], "shearwarp");
  EXPECT_TRUE(record["error"]["psnr_db"].is_number());
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "out.png"));
}

TEST(Cli, RenderMetricsOfTheReferenceHasNoError) {
  const auto dir = fresh_dir("cli_render_reference");
  write_json(dir / "scene.json", neghip_scene());
  const auto r = run_fcv("render '" + (dir / "scene.json").string() + "' --metrics '" + (dir / "m.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto record = read_json(dir / "m.json");
  EXPECT_TRUE(record_problems(record).empty());
  EXPECT_TRUE(record["error"].is_null());
  EXPECT_EQ(record["variant"], "reference");
}

TEST(Cli, UnknownSuiteIsExitTwo) {
  const auto r = run_fcv("run no-such-suite-anywhere");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no such suite"), std::string::npos) << r.output;
}

TEST(Cli, MalformedSuiteIsExitTwoNamingTheField) {
  const auto dir = fresh_dir("cli_bad_suite");
  write_json(dir / "bad.json", {{"cases", {{{"name", "x"}, {"scene", neghip_scene()}, {"sweep", {{"field", "camera.azimuth"}}}}}}});
  const auto r = run_fcv("run '" + (dir / "bad.json").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sweep.from"), std::string::npos) << r.output;
}

TEST(Cli, OverBudgetIsExitOneAfterWritingTheFile) {
  const auto dir = fresh_dir("cli_over_budget");
  nlohmann::json scene = neghip_scene();
  scene["budget"] = {{"psnr_db_min", 900}};  // nothing but an identical image meets it
  write_json(dir / "s.json", {{"repeat", 1}, {"cases", {{{"name", "tight"}, {"scene", scene}, {"variants", {"shearwarp"}}}}}});
  const auto r = run_fcv("run '" + (dir / "s.json").string() + "' --out '" + (dir / "r.json").string() + "'");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("tight/shearwarp"), std::string::npos) << r.output;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "r.json"));
}

}  // namespace
}  // namespace fcv::test
