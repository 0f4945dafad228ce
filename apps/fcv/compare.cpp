// fcv compare BASELINE.json RESULTS.json [--max-slowdown F] [--max-abs-slowdown F] [--max-work-growth F]
//             [--max-error-growth F] [--allow-cpu-change]
#include "apps/fcv/command.h"
#include "bench/runner/compare.h"
#include "bench/runner/results_file.h"
#include "core/error.h"

#include <iostream>

namespace fcv {
namespace {

struct CompareOptions {
  std::string baseline, results;
  CompareThresholds thresholds;
};

void compare_command(const CompareOptions& o) {
  const auto baseline = load_results(o.baseline);
  const auto results = load_results(o.results);
  Comparison c;
  try {
    c = compare_results(baseline, results, o.thresholds);
  } catch (const InputError& e) {  // the machines differ
    fail_input(o.results, e.what());
  }
  std::cout << format_comparison(c, o.thresholds);
  if (c.regression_count() > 0) command_exit_code() = 1;
}

CommandRegistrar reg_compare(70, [](CLI::App& app) {
  auto o = std::make_shared<CompareOptions>();
  auto* c = app.add_subcommand("compare", "regression check between two result files; exit 1 on a regression");
  c->add_option("baseline", o->baseline, "baseline result file")->required();
  c->add_option("results", o->results, "new result file")->required();
  c->add_option("--max-slowdown", o->thresholds.max_slowdown,
                "slowdown factor (median, minimum and relative to the reference, all of them) that is a regression; default 1.5")
      ->check(CLI::PositiveNumber);
  c->add_option("--max-abs-slowdown", o->thresholds.max_abs_slowdown,
                "slowdown of the minimum that is a regression even when the references slowed alike; default 2")
      ->check(CLI::PositiveNumber);
  c->add_option("--max-work-growth", o->thresholds.max_work_growth,
                "growth of a work counter (instructions included) that is a regression; default 1.1")
      ->check(CLI::PositiveNumber);
  c->add_option("--max-error-growth", o->thresholds.max_error_growth,
                "growth factor of the error (RMSE; 1.25 = 1.9 dB PSNR) that is a regression; default 1.25")
      ->check(CLI::PositiveNumber);
  c->add_flag("--allow-cpu-change", o->thresholds.allow_cpu_change,
              "compare files of different CPUs (model name, family/model, vector ISA, hardware threads) and records of "
              "different code paths (code_path: the ISA path, the OpenCL device): judge work counters, errors and budgets, "
              "not times or instruction counts. Without it such files are refused (exit 2) and such pairs are regressions");
  // The option's first name (fcv 0.1.0); kept so that scripts that pass it still run.
  c->add_flag("--ignore-machine", o->thresholds.allow_cpu_change, "the old name of --allow-cpu-change")->group("");
  c->callback([o] { compare_command(*o); });
});

}  // namespace
}  // namespace fcv
