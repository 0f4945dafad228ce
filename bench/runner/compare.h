// `fcv compare`: regression check between two result files (bench/README.md "Comparing runs").
// Records pair by case + variant. Time is judged three ways: the ratio of medians, the ratio
// of minima (the statistic least moved by other load on the machine), and the ratio of
// medians relative to the case's reference measured in the same run (which cancels a machine
// that is slower overall; a reference itself is judged relative to the median slowdown of all
// references, given at least 3); a slowdown counts only when all of them exceed the
// threshold. Work counters, where both records have them, are noise-free and judged on their own. Error growth is the factor by
// which the RMSE grew (from PSNR for images, rms_rel for fields).
#pragma once
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace fcv {

struct CompareThresholds {
  double max_slowdown = 1.5;      // time or work ratio above which a variant regressed
  double max_error_growth = 1.25; // RMSE ratio above which a variant regressed (1.25 = 1.9 dB PSNR)
};

struct ComparisonRow {
  std::string case_name, variant;
  std::optional<double> base_ms, new_ms;
  std::optional<double> raw_slowdown;       // new median / baseline median
  std::optional<double> min_slowdown;       // new min / baseline min
  std::optional<double> relative_slowdown;  // the same, each divided by its run's reference median
  std::optional<double> work_growth;        // largest ratio over the counters both records have
  std::optional<double> error_growth;       // RMSE ratio
  std::string error_metric;                 // "psnr_db" or "rms_rel"
  std::optional<double> base_error, new_error;
  std::vector<std::string> regressions;     // why this row regressed; empty = fine
  std::string note;                         // "new", "fixed", "both failed"
};

struct Comparison {
  std::vector<ComparisonRow> rows;          // baseline order, then records only in the results
  std::size_t regression_count() const;
};

Comparison compare_results(const nlohmann::json& baseline, const nlohmann::json& results, const CompareThresholds& t);
// A fixed-width text table, one row per pair, then a summary line.
std::string format_comparison(const Comparison& c, const CompareThresholds& t);

}  // namespace fcv
