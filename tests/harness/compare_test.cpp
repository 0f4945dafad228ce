// fcv compare: passes identical files; catches a planted 2x slowdown of one variant and a
// uniform 2x slowdown of every record (references included), a planted error growth (read
// from the record's metric description), a planted work growth, a NaN error; refuses files
// of different CPUs. Also against the committed baseline (bench/baselines/quick.json), and the
// instruction counts of bench/runner/instructions.h.
#include "bench/runner/compare.h"
#include "bench/runner/instructions.h"
#include "tests/common/input_error.h"
#include "tests/harness/harness_test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace fcv::test {
namespace {

const std::filesystem::path kBaseline = std::filesystem::path(FCV_SOURCE_ROOT) / "bench" / "baselines" / "quick.json";

nlohmann::json& record(nlohmann::json& results, const std::string& case_name, const std::string& variant) {
  for (auto& r : results["records"])
    if (r["case"] == case_name && r["variant"] == variant) return r;
  throw std::runtime_error("no record " + case_name + "/" + variant);
}

void scale_time(nlohmann::json& r, double f) {
  for (const char* k : {"median", "min", "max"}) r["time_ms"][k] = r["time_ms"][k].get<double>() * f;
}

void scale_all_times(nlohmann::json& results, double f) {
  for (auto& r : results["records"])
    if (r.contains("time_ms") && r["time_ms"].is_object()) scale_time(r, f);
}

std::string compare_files(const nlohmann::json& changed, const std::string& name, int& exit_code, const std::string& extra = "",
                          const std::filesystem::path& baseline = results_fixture()) {
  const auto dir = fresh_dir("compare_" + name);
  write_json(dir / "new.json", changed);
  const auto r = run_fcv("compare '" + baseline.string() + "' '" + (dir / "new.json").string() + "' " + extra);
  exit_code = r.exit_code;
  return r.output;
}

// The verdict column of the table row of case/variant ("" when there is no such row).
std::string verdict_of(const std::string& table, const std::string& case_name, const std::string& variant) {
  std::istringstream in(table);
  for (std::string line; std::getline(in, line);) {
    std::istringstream cells(line);
    std::string c, v;
    cells >> c >> v;
    if (c != case_name || v != variant) continue;
    const auto ok = line.rfind("  ok");
    const auto reg = line.find("REGRESSION");
    return reg != std::string::npos ? line.substr(reg) : ok != std::string::npos ? "ok" : line;
  }
  return "";
}

const ComparisonRow& row_of(const Comparison& c, const std::string& case_name, const std::string& variant) {
  for (const auto& r : c.rows)
    if (r.case_name == case_name && r.variant == variant) return r;
  throw std::runtime_error("no row " + case_name + "/" + variant);
}

TEST(Compare, IdenticalFilesPass) {
  int rc = -1;
  const auto out = compare_files(read_json(results_fixture()), "identical", rc);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("0 regressions"), std::string::npos) << out;
  EXPECT_NE(out.find("neghip-dvr"), std::string::npos);
}

TEST(Compare, CatchesAPlantedTwofoldSlowdown) {
  auto changed = read_json(results_fixture());
  scale_time(record(changed, "neghip-dvr", "shearwarp"), 2.0);
  int rc = -1;
  const auto out = compare_files(changed, "slowdown", rc);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("REGRESSION: slower 2.00x"), std::string::npos) << out;
  EXPECT_NE(out.find("1 regression "), std::string::npos) << out;
}

TEST(Compare, ThresholdIsAnOption) {
  auto changed = read_json(results_fixture());
  scale_time(record(changed, "neghip-dvr", "shearwarp"), 2.0);
  int rc = -1;
  auto out = compare_files(changed, "threshold", rc, "--max-slowdown 2.5");
  EXPECT_EQ(rc, 1) << out;  // the minimum doubled: the absolute check (default 2) still sees it
  EXPECT_NE(out.find("REGRESSION: slower 2.00x (absolute, minima)"), std::string::npos) << out;
  out = compare_files(changed, "threshold", rc, "--max-slowdown 2.5 --max-abs-slowdown 2.5");
  EXPECT_EQ(rc, 0) << out;
}

TEST(Compare, CatchesAPlantedPsnrDrop) {
  auto changed = read_json(results_fixture());
  record(changed, "head-contour", "shearwarp")["error"]["psnr_db"] = 35.0;  // 41.9 -> 35 dB: RMSE x2.2
  int rc = -1;
  const auto out = compare_files(changed, "psnr", rc);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("REGRESSION: error 2.21x"), std::string::npos) << out;
  EXPECT_NE(out.find("41.9->35.0 dB"), std::string::npos) << out;
}

TEST(Compare, CatchesANewFailureAndAMissingRecord) {
  auto changed = read_json(results_fixture());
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
  const auto r = run_fcv("compare '" + results_fixture().string() + "' '" + (dir / "bad.json").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.json"), std::string::npos) << r.output;
}

TEST(Compare, AUniformSlowdownBelowTheAbsoluteThresholdIsNotARegression) {
  const auto base = read_json(results_fixture());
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
  const auto base = read_json(results_fixture());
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
  const auto base = read_json(results_fixture());
  auto changed = base;
  record(changed, "neghip-dvr", "shearwarp")["counters"]["voxels_processed"] = 98304 * 3;
  const Comparison c = compare_results(base, changed, {});
  EXPECT_EQ(c.regression_count(), 1u);
  EXPECT_NE(format_comparison(c, {}).find("more work 3.00x (voxels_processed)"), std::string::npos);
}

// ---- a slowdown that hits every record alike (threads lost, a slower sampler)

TEST(Compare, CatchesAUniformTwofoldSlowdownOfEveryRecord) {
  auto changed = read_json(results_fixture());
  scale_all_times(changed, 2.0);  // references included: the relative ratios stay at 1
  const Comparison c = compare_results(read_json(results_fixture()), changed, {});
  std::size_t timed = 0;
  for (const auto& row : c.rows) {
    if (!row.min_slowdown) continue;
    ++timed;
    ASSERT_TRUE(row.relative_slowdown.has_value()) << row.case_name << "/" << row.variant;
    EXPECT_NEAR(*row.relative_slowdown, 1.0, 1e-9);
    ASSERT_EQ(row.regressions.size(), 1u) << row.case_name << "/" << row.variant;
    EXPECT_EQ(row.regressions[0].rfind("slower 2.00x (absolute, minima)", 0), 0u) << row.regressions[0];
  }
  EXPECT_EQ(timed, 15u);  // every record but the failed vtk-gpu one
  EXPECT_EQ(c.regression_count(), timed);
  // The same files judged with the absolute check set above 2x: nothing (negative control).
  CompareThresholds loose;
  loose.max_abs_slowdown = 2.5;
  EXPECT_EQ(compare_results(read_json(results_fixture()), changed, loose).regression_count(), 0u);
}

TEST(Compare, ThreadsOfTheRecordsAreNamedInASlowdown) {
  auto base = read_json(results_fixture());
  for (auto& r : base["records"]) r["threads"] = 2;
  auto changed = base;
  scale_all_times(changed, 2.0);
  for (auto& r : changed["records"]) r["threads"] = 1;
  const Comparison c = compare_results(base, changed, {});
  EXPECT_EQ(row_of(c, "tooth-mip", "shearwarp").regressions.at(0), "slower 2.00x (absolute, minima) (threads 2 -> 1) (same work)");
}

// ---- deterministic work: counters and instruction counts

TEST(Compare, CatchesAPlantedInstructionCountGrowth) {
  auto base = read_json(results_fixture());
  record(base, "tooth-mip", "shearwarp")["counters"]["instructions"] = 1.0e8;
  auto changed = base;
  record(changed, "tooth-mip", "shearwarp")["counters"]["instructions"] = 1.2e8;
  Comparison c = compare_results(base, changed, {});
  EXPECT_EQ(c.regression_count(), 1u) << format_comparison(c, {});
  EXPECT_EQ(row_of(c, "tooth-mip", "shearwarp").regressions.at(0), "more work 1.20x (instructions)");
  // Below --max-work-growth: fine; the threshold is separate from the time threshold.
  record(changed, "tooth-mip", "shearwarp")["counters"]["instructions"] = 1.05e8;
  EXPECT_EQ(compare_results(base, changed, {}).regression_count(), 0u);
  CompareThresholds strict;
  strict.max_work_growth = 1.04;
  EXPECT_EQ(compare_results(base, changed, strict).regression_count(), 1u);
}

TEST(Compare, ACounterThatDisappearedIsARegression) {
  const auto base = read_json(results_fixture());
  auto changed = base;
  record(changed, "tooth-mip", "shearwarp")["counters"].erase("voxels_processed");
  const Comparison c = compare_results(base, changed, {});
  EXPECT_EQ(row_of(c, "tooth-mip", "shearwarp").regressions.at(0), "counter voxels_processed missing");
}

// ---- the error metric comes from the record

TEST(Compare, ReadsTheErrorMetricFromTheRecord) {
  // A new output kind's metric: "mean_offset_px", lower is better, linear.
  auto base = read_json(results_fixture());
  auto& r = record(base, "blob-rbf", "octree-cpu");
  r["error"] = {{"mean_offset_px", 0.5}, {"rmse", 0.1}};
  r["output"] = "polylines";
  r["primary_metric"] = "mean_offset_px";
  r["metrics"] = {{"mean_offset_px", {{"unit", "px"}, {"better", "lower"}, {"scale", "linear"}}},
                  {"rmse", {{"unit", ""}, {"better", "lower"}, {"scale", "linear"}}}};
  auto changed = base;
  record(changed, "blob-rbf", "octree-cpu")["error"]["mean_offset_px"] = 0.8;
  Comparison c = compare_results(base, changed, {});
  const auto& row = row_of(c, "blob-rbf", "octree-cpu");
  EXPECT_EQ(row.error_metric, "mean_offset_px");
  ASSERT_TRUE(row.error_growth.has_value());
  EXPECT_NEAR(*row.error_growth, 1.6, 1e-12);
  EXPECT_EQ(row.regressions.at(0), "error 1.60x");
  EXPECT_NE(format_comparison(c, {}).find("0.5->0.8 px"), std::string::npos) << format_comparison(c, {});
  // Negative control: the same numbers for a higher-is-better score are an improvement.
  for (auto* doc : {&base, &changed}) record(*doc, "blob-rbf", "octree-cpu")["metrics"]["mean_offset_px"]["better"] = "higher";
  c = compare_results(base, changed, {});
  EXPECT_TRUE(row_of(c, "blob-rbf", "octree-cpu").regressions.empty());
  EXPECT_NEAR(*row_of(c, "blob-rbf", "octree-cpu").error_growth, 0.625, 1e-12);
}

TEST(Compare, DecibelMetricsUseTheirCap) {
  const ErrorMetric psnr{"psnr_db", "dB", true, true, 100.0};
  EXPECT_NEAR(error_growth(psnr, 999, 120), 1.0, 1e-12);     // both beyond the cap: identical images
  EXPECT_NEAR(error_growth(psnr, 999, 60), 100.0, 1e-9);     // 100 dB -> 60 dB: the RMSE x100
  EXPECT_NEAR(error_growth(psnr, 41.9, 35.0), std::pow(10.0, 6.9 / 20), 1e-12);
  const ErrorMetric uncapped{"psnr_db", "dB", true, true, std::nullopt};
  EXPECT_NEAR(error_growth(uncapped, 999, 120), std::pow(10.0, 879.0 / 20), std::pow(10.0, 879.0 / 20) * 1e-9);
}

TEST(Compare, OldFilesFallBackToPsnrAndRmsRel) {
  auto base = read_json(results_fixture());  // no "primary_metric" in the fixture
  const auto& image_record = record(base, "tooth-mip", "shearwarp");
  const auto image = primary_error_metric(image_record, image_record);
  ASSERT_TRUE(image.has_value());
  EXPECT_EQ(image->name, "psnr_db");
  EXPECT_TRUE(image->db && image->higher_is_better && image->cap == 100.0);
  const auto& field_record = record(base, "blob-rbf", "octree-cpu");
  const auto field = primary_error_metric(field_record, field_record);
  ASSERT_TRUE(field.has_value());
  EXPECT_EQ(field->name, "rms_rel");
  EXPECT_FALSE(field->db || field->higher_is_better);
}

// ---- non-finite errors are regressions, never skipped

TEST(Compare, CatchesANanError) {
  auto changed = read_json(results_fixture());
  record(changed, "tooth-mip", "shearwarp")["error"]["psnr_db"] = std::nan("");  // written as null
  int rc = -1;
  const auto out = compare_files(changed, "nan", rc);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_EQ(verdict_of(out, "tooth-mip", "shearwarp"), "REGRESSION: error.psnr_db: null (not finite)") << out;
  EXPECT_EQ(verdict_of(out, "neghip-dvr", "shearwarp"), "ok") << out;  // the others are judged as before
}

TEST(Compare, CatchesANonFiniteOutputRecord) {
  auto changed = read_json(results_fixture());
  auto& e = record(changed, "blob-rbf", "octree-cpu")["error"];
  e["rms_rel"] = nullptr;
  e["nonfinite"] = {{"count", 3}, {"first", "sample 17"}};
  record(changed, "tooth-mip", "reference")["nonfinite"] = {{"count", 1}, {"first", "pixel (4, 2)"}};  // a reference's own
  const Comparison c = compare_results(read_json(results_fixture()), changed, {});
  EXPECT_EQ(row_of(c, "blob-rbf", "octree-cpu").regressions.at(0), "non-finite output: 3 values, first at sample 17");
  EXPECT_EQ(row_of(c, "tooth-mip", "reference").regressions.at(0), "non-finite output: 1 values, first at pixel (4, 2)");
  EXPECT_TRUE(row_of(c, "blob-rbf", "reference").regressions.empty());
}

TEST(Compare, AnErrorThatTurnedNullIsARegression) {
  auto changed = read_json(results_fixture());
  record(changed, "tooth-mip", "shearwarp")["error"] = nullptr;
  const Comparison c = compare_results(read_json(results_fixture()), changed, {});
  EXPECT_EQ(row_of(c, "tooth-mip", "shearwarp").regressions.at(0), "error: null, the baseline has one");
}

TEST(Compare, AFallbackIsARegression) {
  auto base = read_json(results_fixture());
  record(base, "blob-rbf", "octree-cpu")["code_path"] = "opencl: pthread-AMD EPYC";
  auto changed = base;
  auto& r = record(changed, "blob-rbf", "octree-cpu");
  r["code_path"] = "cpu";
  r["fallback"] = "kernel build failed";
  const Comparison c = compare_results(base, changed, {});
  EXPECT_EQ(row_of(c, "blob-rbf", "octree-cpu").regressions.at(0), "fell back: kernel build failed");
  EXPECT_EQ(compare_results(base, base, {}).regression_count(), 0u);
}

// ---- two machines

TEST(Compare, DifferentCpusAreRefused) {
  auto changed = read_json(results_fixture());
  changed["machine"]["cpu"] = "Other CPU 1000";
  int rc = -1;
  auto out = compare_files(changed, "cpu", rc);
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find("machine.cpu: \"Test CPU 9000\" in the baseline, \"Other CPU 1000\" in the results"), std::string::npos) << out;
  EXPECT_NE(out.find("new.json"), std::string::npos) << out;
  EXPECT_NE(input_error([&] { compare_results(read_json(results_fixture()), changed, {}); }).find("--allow-cpu-change"), std::string::npos);
}

// Same model name ("AMD EPYC" on Zen 3 and Zen 4 alike), another family/model or vector ISA:
// another CPU. A field only one file has (old files) is not compared.
TEST(Compare, AnotherFamilyModelOrIsaUnderOneNameIsAnotherCpu) {
  auto base = read_json(results_fixture());
  base["machine"]["cpu_family"] = 25;
  base["machine"]["cpu_model"] = 1;
  base["machine"]["vector_isa"] = "avx2";
  EXPECT_TRUE(machine_difference(read_json(results_fixture()), base).empty());  // the fixture has no such fields
  for (const char* field : {"cpu_model", "vector_isa"}) {
    auto changed = base;
    if (std::string(field) == "cpu_model") changed["machine"]["cpu_model"] = 17;
    else changed["machine"]["vector_isa"] = "avx512";
    const std::string why = machine_difference(base, changed);
    EXPECT_EQ(why.rfind(std::string("machine.") + field + ":", 0), 0u) << why;
    const std::string refusal = input_error([&] { compare_results(base, changed, {}); });
    EXPECT_NE(refusal.find(why), std::string::npos) << refusal;
    EXPECT_NE(refusal.find("--allow-cpu-change"), std::string::npos) << refusal;
    CompareThresholds allow;
    allow.allow_cpu_change = true;
    scale_all_times(changed, 3.0);
    EXPECT_EQ(compare_results(base, changed, allow).regression_count(), 0u) << field;
  }
}

// A pair that ran another code path (the ISA path of octree-cpu) is not timed against the other,
// and without --allow-cpu-change it is a regression that says why.
TEST(Compare, AnotherCodePathIsNotTimedAndIsARegressionUnlessAllowed) {
  auto base = read_json(results_fixture());
  record(base, "blob-rbf", "octree-cpu")["code_path"] = "cpu: avx2+fma, 16 lanes";
  auto changed = base;
  record(changed, "blob-rbf", "octree-cpu")["code_path"] = "cpu: scalar, 16 lanes";
  scale_time(record(changed, "blob-rbf", "octree-cpu"), 4.0);
  Comparison c = compare_results(base, changed, {});
  const ComparisonRow& row = row_of(c, "blob-rbf", "octree-cpu");
  ASSERT_EQ(row.regressions.size(), 1u);
  EXPECT_EQ(row.regressions[0], "code path changed: 'cpu: avx2+fma, 16 lanes' -> 'cpu: scalar, 16 lanes' (times not judged; --allow-cpu-change)");
  EXPECT_FALSE(row.raw_slowdown);
  EXPECT_EQ(c.regression_count(), 1u);
  CompareThresholds allow;
  allow.allow_cpu_change = true;
  c = compare_results(base, changed, allow);
  EXPECT_EQ(c.regression_count(), 0u);
  EXPECT_EQ(row_of(c, "blob-rbf", "octree-cpu").note, "time not judged: code path 'cpu: avx2+fma, 16 lanes' -> 'cpu: scalar, 16 lanes'");
  // Same path: the 4x slowdown is judged.
  record(changed, "blob-rbf", "octree-cpu")["code_path"] = "cpu: avx2+fma, 16 lanes";
  EXPECT_EQ(compare_results(base, changed, {}).regression_count(), 1u);
}

// Rates and times among the counters (a faster kernel has more GFLOP/s) are not work.
TEST(Compare, RateCountersAreNotWork) {
  auto base = read_json(results_fixture());
  auto& r = record(base, "blob-rbf", "octree-cpu");
  r["counters"]["kernel_gflop_per_s_per_core"] = 10.0;
  r["counters"]["kernel_gaussians_per_s"] = 1e9;
  r["counters"]["kernel_cpu_ms"] = 5.0;
  auto changed = base;
  auto& n = record(changed, "blob-rbf", "octree-cpu");
  n["counters"]["kernel_gflop_per_s_per_core"] = 40.0;
  n["counters"]["kernel_gaussians_per_s"] = 4e9;
  n["counters"]["kernel_cpu_ms"] = 20.0;
  EXPECT_EQ(compare_results(base, changed, {}).regression_count(), 0u);
  r["counters"]["rbfs_listed"] = 100.0;
  n["counters"]["rbfs_listed"] = 200.0;  // a work counter still is
  EXPECT_EQ(compare_results(base, changed, {}).regression_count(), 1u);
}

// --allow-cpu-change, under its old name --ignore-machine too.
TEST(Compare, IgnoringTheMachineJudgesWorkAndErrorButNotTime) {
 for (const std::string option : {"--allow-cpu-change", "--ignore-machine"}) {
  auto base = read_json(results_fixture());
  record(base, "neghip-dvr", "shearwarp")["counters"]["instructions"] = 1.0e8;
  auto changed = base;
  changed["machine"]["cpu"] = "Other CPU 1000";
  scale_all_times(changed, 3.0);
  record(changed, "neghip-dvr", "shearwarp")["counters"]["instructions"] = 2.0e8;  // another build: not judged
  record(changed, "tooth-mip", "shearwarp")["counters"]["voxels_processed"] = 1310720 * 2;
  int rc = -1;
  const auto out = compare_files(changed, "ignore_machine", rc, option, [&] {
    const auto dir = fresh_dir("compare_ignore_machine_base");
    write_json(dir / "base.json", base);
    return dir / "base.json";
  }());
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("WARNING: machine.cpu"), std::string::npos) << out;
  EXPECT_EQ(verdict_of(out, "tooth-mip", "shearwarp"), "REGRESSION: more work 2.00x (voxels_processed)") << out;
  EXPECT_EQ(verdict_of(out, "neghip-dvr", "shearwarp"), "ok") << out;
  EXPECT_NE(out.find("1 regression "), std::string::npos) << out;
 }
}

// ---- against the committed baseline (bench/baselines/quick.json): planted changes only,
// never a fresh run's times (CI machines differ from the one that wrote the baseline)

TEST(CompareBaseline, TheBaselineComparedWithItselfPasses) {
  int rc = -1;
  const auto out = compare_files(read_json(kBaseline), "baseline_self", rc, "", kBaseline);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("0 regressions"), std::string::npos) << out;
}

TEST(CompareBaseline, CatchesAPlantedTwofoldSlowdownOfOneCase) {
  const auto base = read_json(kBaseline);
  auto changed = base;
  const std::string planted = "neghip-dvr-64";  // every variant of the case, its reference included
  for (auto& r : changed["records"])
    if (r["case"] == planted && !r.value("failed", false)) scale_time(r, 2.0);
  int rc = -1;
  const auto out = compare_files(changed, "baseline_2x", rc, "", kBaseline);
  EXPECT_EQ(rc, 1) << out;
  std::size_t flagged = 0;
  for (const auto& r : base["records"]) {
    if (r.value("failed", false)) continue;
    const std::string c = r["case"], v = r["variant"];
    const std::string verdict = verdict_of(out, c, v);
    if (c == planted) {
      ++flagged;
      EXPECT_EQ(verdict.rfind("REGRESSION: slower 2.00x", 0), 0u) << c << "/" << v << ": " << verdict << "\n" << out;
    } else {
      EXPECT_EQ(verdict, "ok") << c << "/" << v << "\n" << out;
    }
  }
  EXPECT_GE(flagged, 2u);
  EXPECT_NE(out.find(std::to_string(flagged) + " regressions"), std::string::npos) << out;
}

TEST(CompareBaseline, CatchesAPlantedUniformTwofoldSlowdown) {
  auto changed = read_json(kBaseline);
  scale_all_times(changed, 2.0);
  int rc = -1;
  const auto out = compare_files(changed, "baseline_uniform", rc, "", kBaseline);
  EXPECT_EQ(rc, 1) << out;
  for (const auto& r : changed["records"]) {
    if (r.value("failed", false)) continue;
    EXPECT_EQ(verdict_of(out, r["case"], r["variant"]).rfind("REGRESSION: slower 2.00x", 0), 0u)
        << r["case"] << "/" << r["variant"] << "\n" << out;
  }
}

TEST(CompareBaseline, CatchesAPlantedErrorGrowth) {
  auto changed = read_json(kBaseline);
  std::string c, v;
  for (auto& r : changed["records"]) {
    if (r.value("failed", false) || !r["error"].is_object() || !r["error"].contains("psnr_db")) continue;
    r["error"]["psnr_db"] = r["error"]["psnr_db"].get<double>() - 6.0;  // the RMSE x2
    c = r["case"];
    v = r["variant"];
    break;
  }
  ASSERT_FALSE(c.empty()) << "the baseline has no image error";
  int rc = -1;
  const auto out = compare_files(changed, "baseline_error", rc, "", kBaseline);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_EQ(verdict_of(out, c, v).rfind("REGRESSION: error 2.00x", 0), 0u) << out;
  EXPECT_NE(out.find("1 regression "), std::string::npos) << out;
}

// ---- instruction counts (valgrind's callgrind)

bool have_valgrind() { return std::system("valgrind --version >/dev/null 2>&1") == 0; }

Scene phantom_scene(int size, int image, const std::filesystem::path& dir) {
  const std::string n = std::to_string(size);
  const nlohmann::json j = {{"technique", "twolevel"},
                            {"dataset", "phantom-spheres:size=" + n},
                            {"labels", "phantom-labels:size=" + n},
                            {"camera", {{"azimuth", 60}, {"elevation", 10}}},
                            {"image", {image, image}},
                            {"global", "mip"},
                            {"objects", {{{"label", 1}, {"mode", "mip"}}, {{"label", 2}, {"mode", "mip"}}}}};
  return Scene::parse(j, dir / "scene.json");
}

TEST(Instructions, OneFrameIsCountedExactlyAndGrowsWithTheWork) {
  if (!have_valgrind()) GTEST_SKIP() << "valgrind is not installed (scripts/install-deps.sh installs it)";
  const auto dir = fresh_dir("instructions");
  std::string why;
  const auto count = [&](int size, int image, const char* variant) {
    const auto n = count_instructions(phantom_scene(size, image, dir), variant, 1, &why, FCV_EXE);
    EXPECT_TRUE(n.has_value()) << why;
    return n.value_or(0);
  };
  const double small = count(16, 32, "shearwarp");
  EXPECT_GT(small, 1e4);
  // Reproducible with one thread to a few hundred instructions (measured: 215,089 or 215,384),
  // far below any --max-work-growth.
  EXPECT_NEAR(count(16, 32, "shearwarp"), small, 0.01 * small);
  // The reference casts one ray per pixel: 4x the pixels, about 4x the instructions.
  const double rays = count(16, 32, "reference"), more_rays = count(16, 64, "reference");
  EXPECT_GT(more_rays, 3 * rays);
  EXPECT_LT(more_rays, 5 * rays);
}

TEST(Instructions, AnUnknownVariantSaysWhy) {
  const auto dir = fresh_dir("instructions_unknown");
  std::string why;
  EXPECT_FALSE(count_instructions(phantom_scene(16, 32, dir), "no-such-variant", 1, &why, FCV_EXE).has_value());
  EXPECT_NE(why.find("no-such-variant"), std::string::npos) << why;
}

TEST(Instructions, ReadsTheCallgrindTotal) {
  EXPECT_EQ(callgrind_total("version: 1\nevents: Ir\nsummary: 12345\nfn=x\n1 5\ntotals: 12345\n"), 12345.0);
  EXPECT_EQ(callgrind_total("events: Ir\nsummary: 77\n"), 77.0);
  EXPECT_FALSE(callgrind_total("events: Ir\nfn=x\n").has_value());
}

}  // namespace
}  // namespace fcv::test
