// `fcv compare`: regression check between two result files (bench/README.md "Comparing runs").
// Records pair by case + variant. Each pair is judged on:
//  - time, relative: the ratio of medians, the ratio of minima (the statistic least moved by
//    other load on the machine) and the ratio of medians relative to the case's reference
//    measured in the same run (a reference itself relative to the median slowdown of all
//    references, given at least 3) all at or above max_slowdown. Noise-robust, but blind to a
//    change that slows every variant and reference alike;
//  - time, absolute: the ratio of minima at or above max_abs_slowdown, which catches that
//    uniform slowdown (threads lost, a slower sampler);
//  - work: a counter (voxels_processed, ..., "instructions" from bench/runner/instructions.h)
//    grown by max_work_growth or more. Counters are deterministic; "instructions" depends on
//    the build and CPU, so it is judged, like time, only when both files come from one machine;
//  - error: the record's primary error metric ("primary_metric", described by "metrics") grown
//    by max_error_growth or more as an error factor (an RMSE ratio; from dB for PSNR). Old
//    files without those fields: psnr_db for images, rms_rel for fields. A non-finite or null
//    error value in the new file is a regression;
//  - budget, failure, fallback: within budget before and not now; failed now; fell back now.
// Times of two machines (machine.cpu, cpu_family, cpu_model, vector_isa or hardware_threads
// differ; a field is compared when both files have it) are not comparable: compare_results
// refuses them unless allow_cpu_change (`--allow-cpu-change`; `--ignore-machine` is its old
// name), which judges all but time and instruction counts. Likewise a pair whose records ran
// different code paths ("code_path" of both, e.g. "cpu: avx2+fma, 16 lanes" and "cpu: scalar,
// 16 lanes" or "opencl: <device>"; not when the new record fell back, which is judged as a
// fallback) is a regression ("code path changed") unless allow_cpu_change, and its times and
// instruction counts are not judged either way. Counters that are rates or times (names ending
// in "_per_s", "_per_s_per_core" or "_ms") are measurements, not work, and are not judged.
#pragma once
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace fcv {

struct CompareThresholds {
  double max_slowdown = 1.5;      // relative time ratio at or above which a variant regressed
  double max_abs_slowdown = 2.0;  // ratio of minima at or above which it regressed, whatever the references did
  double max_work_growth = 1.1;   // work counter ratio at or above which it regressed
  double max_error_growth = 1.25; // error factor at or above which it regressed (1.25 = 1.9 dB PSNR)
  bool allow_cpu_change = false;  // judge files of two CPUs (or pairs of two code paths) on work (not instructions), error and budget only
};

// How the record describes an error metric (the record's "metrics"[name]), or the guess for old files.
struct ErrorMetric {
  std::string name;              // "psnr_db", "rms_rel", ...
  std::string unit;              // "dB", "" ...
  bool higher_is_better = false;
  bool db = false;               // scale "db": a difference of 20 dB is a factor of 10 in the error
  std::optional<double> cap;     // values beyond are treated as the cap (PSNR of identical images)
};

struct ComparisonRow {
  std::string case_name, variant;
  std::optional<double> base_ms, new_ms;
  std::optional<double> raw_slowdown;       // new median / baseline median
  std::optional<double> min_slowdown;       // new min / baseline min (also the absolute check)
  std::optional<double> relative_slowdown;  // the same, each divided by its run's reference median
  std::optional<double> work_growth;        // largest ratio over the counters both records have
  std::string work_counter;                 // the counter of that ratio
  std::optional<double> error_growth;       // error factor (1 = unchanged, 2 = twice the RMSE)
  std::string error_metric;                 // the metric's name ("psnr_db", "rms_rel", ...)
  std::string error_unit;                   // its unit ("dB", "")
  std::optional<double> base_error, new_error;
  std::vector<std::string> regressions;     // why this row regressed; empty = fine
  std::string note;                         // "new", "fixed", "both failed", "time not judged: code path ..."
};

struct Comparison {
  std::vector<ComparisonRow> rows;          // baseline order, then records only in the results
  std::string machine_difference;           // non-empty when the files' machines differ (then times are not judged)
  std::size_t regression_count() const;
};

// Why the two files' machines differ ("machine.cpu: 'A' in the baseline, 'B' in the results"); empty when they do not.
std::string machine_difference(const nlohmann::json& baseline, const nlohmann::json& results);

// The code paths of a pair when both records name one, they differ and the new record did not fall
// back ("'A' -> 'B'"); empty otherwise.
std::string code_path_change(const nlohmann::json& base_record, const nlohmann::json& new_record);

// InputError when the machines differ and !t.allow_cpu_change.
Comparison compare_results(const nlohmann::json& baseline, const nlohmann::json& results, const CompareThresholds& t);
// A fixed-width text table, one row per pair, then a summary line.
std::string format_comparison(const Comparison& c, const CompareThresholds& t);

// The primary error metric of a pair: the new record's "primary_metric" (else the baseline's),
// described by its "metrics" entry; for old files psnr_db (dB, higher is better, cap 100) when
// both errors have it, else rms_rel. nullopt when neither applies.
std::optional<ErrorMetric> primary_error_metric(const nlohmann::json& base_record, const nlohmann::json& new_record);
// The factor by which the error grew from `before` to `after` under metric m (> 1: worse).
double error_growth(const ErrorMetric& m, double before, double after);

}  // namespace fcv
