// Honest verdicts (issue 11): a variant that writes NaN or inf, falls back from its own path,
// or is given bad input must show it in its record; the error metrics of every output kind
// propagate NaN instead of scoring it as identical.
#include "bench/runner/error_metrics.h"
#include "bench/runner/runner.h"
#include "core/error.h"
#include "core/metrics.h"
#include "tests/harness/harness_test_util.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fcv::test {
namespace {


TEST(Verdicts, NanPsnrIsNotInfinite) {
  EXPECT_TRUE(std::isnan(psnr_from_rmse(NAN)));   // before: +inf, written as the 999 dB of identical images
  EXPECT_TRUE(std::isinf(psnr_from_rmse(0.0)));   // control: identical images
}

TEST(Verdicts, NonFiniteOutputFailsTheRecordWithCountAndFirstPosition) {
  const auto results = run_suite_json(test_suite_json({"test-exact", "test-nan"}));
  const auto& nan = record_of(results, "test-nan");
  EXPECT_FALSE(nan["within_budget"].get<bool>());
  ASSERT_TRUE(nan["error"]["nonfinite"].is_object());
  EXPECT_EQ(nan["error"]["nonfinite"]["count"], 2);
  EXPECT_EQ(nan["error"]["nonfinite"]["first"], "pixel (3, 2) channel G");
  EXPECT_TRUE(nan["error"]["psnr_db"].is_null());  // NaN is written as null, never as 999
  bool named = false;
  for (const auto& v : nan["budget_violations"]) named |= v.get<std::string>().find("2 non-finite") != std::string::npos;
  EXPECT_TRUE(named) << nan.dump();
  EXPECT_TRUE(record_of(results, "test-exact")["within_budget"].get<bool>());  // control
}

TEST(Verdicts, NanFailsEveryBoundOnItsMetric) {
  const nlohmann::json error = {{"psnr_db", nullptr}, {"ssim", 0.99}};
  EXPECT_EQ(budget_violations(error, {{"psnr_db_min", 30}}).size(), 1u);
  EXPECT_EQ(budget_violations(error, {{"psnr_db_max", 30}}).size(), 1u);
  EXPECT_TRUE(budget_violations(error, {{"ssim_min", 0.9}}).empty());  // control
}

TEST(Verdicts, NanPropagatesThroughEveryOutputKind) {
  RenderOutput ref, test;
  ref.field = {0, 1, 2, 3};
  test.field = {0, NAN, 2, 3};
  ref.rows = {0, 0.5, 1};
  test.rows = {0, NAN, 1};
  ref.polylines = {Polyline{{{0, 0, 0}, {1, 0, 0}}, {}}};
  test.polylines = {Polyline{{{0, 0, 0}, {NAN, 0, 0}}, {}}};
  ref.boxes = {Box{"a", 0, 0, 1, 1}};
  test.boxes = {Box{"a", NAN, 0, 1, 1}};
  for (const char* kind : {"field", "rows", "polylines", "boxes"}) {
    const ErrorResult e = compare_outputs(ref, test, {kind});
    EXPECT_EQ(e.kind->name, kind);
    EXPECT_GE(e.nonfinite.count, 1u) << kind;
    nlohmann::json record;
    e.write_to(record);
    EXPECT_FALSE(budget_violations(record["error"], nlohmann::json::object()).empty()) << kind;
    const auto& primary = record["error"][e.kind->primary_metric];
    EXPECT_TRUE(primary.is_null()) << kind << ": " << record.dump();
  }
}

TEST(Verdicts, TheRecordNamesItsOutputKindAndMetrics) {
  const auto results = run_suite_json(test_suite_json({"test-noisy"}));
  const auto& r = record_of(results, "test-noisy");
  EXPECT_EQ(r["output"], "image");
  EXPECT_EQ(r["primary_metric"], "psnr_db");
  EXPECT_EQ(r["metrics"]["psnr_db"]["unit"], "dB");
  EXPECT_EQ(r["metrics"]["psnr_db"]["better"], "higher");
  EXPECT_EQ(r["metrics"]["rmse"]["better"], "lower");
  EXPECT_GE(r["threads"].get<int>(), 1);
  EXPECT_TRUE(results["techniques"].is_object());
}

TEST(Verdicts, AFallbackFailsUnlessTheSceneAllowsIt) {
  auto suite = test_suite_json({"test-exact", "test-fallback"});
  auto results = run_suite_json(suite);
  const auto& fb = record_of(results, "test-fallback");
  EXPECT_EQ(fb["fallback"], "planted fallback");
  EXPECT_EQ(fb["code_path"], "cpu");
  EXPECT_FALSE(fb["within_budget"].get<bool>());
  EXPECT_TRUE(record_of(results, "test-exact")["within_budget"].get<bool>());
  suite["cases"][0]["scene"]["allow_fallback"] = true;
  results = run_suite_json(suite);
  EXPECT_TRUE(record_of(results, "test-fallback")["within_budget"].get<bool>());
}

TEST(Verdicts, FailuresSayWhetherTheInputWasBad) {
  const auto results = run_suite_json(test_suite_json({"test-throws", "test-bad-input"}));
  EXPECT_EQ(record_of(results, "test-throws")["failure"], "internal");
  EXPECT_EQ(record_of(results, "test-bad-input")["failure"], "input");
}

TEST(Verdicts, MetricNamesComeFromTheOutputKinds) {
  const auto& names = error_metric_names();
  for (const char* m : {"psnr_db", "rms_rel", "mismatch_fraction", "hausdorff", "mean_displacement"})
    EXPECT_NE(std::find(names.begin(), names.end(), m), names.end()) << m;
}

TEST(OutputKinds, PolylineDistancesAgainstHandComputedValues) {
  // Two parallel unit segments 0.5 apart: every vertex is 0.5 from the other line.
  RenderOutput ref, test;
  ref.polylines = {Polyline{{{0, 0, 0}, {1, 0, 0}}, {}}};
  test.polylines = {Polyline{{{0, 0.5, 0}, {1, 0.5, 0}}, {}}, Polyline{{{0, 3, 0}}, {}}};  // plus a stray point 3 away
  const auto e = compare_outputs(ref, test, {"polylines"}).values;
  EXPECT_NEAR(e["hausdorff"].get<double>(), 3.0, 1e-12);
  // vertices: test (0.5, 0.5, 3) to ref; ref (0.5, 0.5) to test: mean = (0.5 * 4 + 3) / 5
  EXPECT_NEAR(e["mean_distance"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(e["line_count_rel"].get<double>(), 1.0, 1e-12);
}

TEST(OutputKinds, BoxesPairByIdAndCountsMustMatch) {
  RenderOutput ref, test;
  ref.boxes = {Box{"a", 0, 0, 2, 2}, Box{"b", 10, 10, 12, 12}};
  test.boxes = {Box{"b", 13, 14, 15, 16}, Box{"a", 0, 0, 2, 2}};  // b moved by (3, 4)
  const auto e = compare_outputs(ref, test, {"boxes"}).values;
  EXPECT_NEAR(e["max_displacement"].get<double>(), 5.0, 1e-12);
  EXPECT_NEAR(e["mean_displacement"].get<double>(), 2.5, 1e-12);
  test.boxes.pop_back();
  EXPECT_THROW(compare_outputs(ref, test, {"boxes"}), InputError);
}

TEST(OutputKinds, GridCountsCellMismatchesApartFromTiesAndComparesArraysInside) {
  RenderOutput ref, test;
  ref.grid.dims = test.grid.dims = {4, 1, 1};
  ref.grid.cell = {0, 1, 1, kOutsideCell};
  ref.grid.tie = {0, 1, 0, 0};                      // voxel 1 lies on the face of cells 0 and 1
  test.grid.cell = {0, 0, 2, kOutsideCell};          // voxel 1 differs at a tie, voxel 2 away from one
  ref.grid.arrays = {GridArray{"p", 1, {1.0f, 2.0f, 3.0f, NAN}}};
  test.grid.arrays = {GridArray{"p", 1, {1.5f, 2.0f, 3.0f, NAN}}};  // NaN outside is no error
  const ErrorResult r = compare_outputs(ref, test, {"grid"});
  EXPECT_EQ(r.nonfinite.count, 0u);
  EXPECT_NEAR(r.values["cell_mismatch_fraction"].get<double>(), 0.25, 1e-12);
  EXPECT_NEAR(r.values["tie_mismatch_fraction"].get<double>(), 0.25, 1e-12);
  EXPECT_NEAR(r.values["tie_fraction"].get<double>(), 0.25, 1e-12);
  EXPECT_NEAR(r.values["array_max_abs"].get<double>(), 0.5, 1e-7);
  EXPECT_NEAR(r.values["array_rmse"].get<double>(), std::sqrt(0.25 / 3), 1e-7);
  test.grid.arrays[0].values[2] = NAN;  // NaN inside the mesh: a non-finite output
  EXPECT_EQ(compare_outputs(ref, test, {"grid"}).nonfinite.count, 1u);
  test.grid.dims = {2, 2, 1};
  EXPECT_THROW(compare_outputs(ref, test, {"grid"}), InputError);
}

TEST(OutputKinds, RowsCountMismatchesBeyondTolerance) {
  RenderOutput ref, test;
  ref.rows = {0, 0.25, 0.5, 1};
  test.rows = {0, 0.25 + 1e-9, 0.6, 1};
  const auto e = compare_outputs(ref, test, {"rows"}).values;
  EXPECT_NEAR(e["mismatch_fraction"].get<double>(), 0.25, 1e-12);
  EXPECT_NEAR(e["max_abs"].get<double>(), 0.1, 1e-9);
}

}  // namespace
}  // namespace fcv::test
