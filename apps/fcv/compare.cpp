// fcv compare BASELINE.json RESULTS.json [--max-slowdown F] [--max-error-growth F]
#include "apps/fcv/command.h"
#include "bench/runner/compare.h"
#include "bench/runner/results_file.h"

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
  const Comparison c = compare_results(baseline, results, o.thresholds);
  std::cout << format_comparison(c, o.thresholds);
  if (c.regression_count() > 0) command_exit_code() = 1;
}

CommandRegistrar reg(70, [](CLI::App& app) {
  auto o = std::make_shared<CompareOptions>();
  auto* c = app.add_subcommand("compare", "regression check between two result files; exit 1 on a regression");
  c->add_option("baseline", o->baseline, "baseline result file")->required();
  c->add_option("results", o->results, "new result file")->required();
  c->add_option("--max-slowdown", o->thresholds.max_slowdown,
                "largest accepted slowdown factor (raw and relative to the reference); default 1.5")
      ->check(CLI::PositiveNumber);
  c->add_option("--max-error-growth", o->thresholds.max_error_growth,
                "largest accepted RMSE growth factor (1.25 = 1.9 dB PSNR); default 1.25")
      ->check(CLI::PositiveNumber);
  c->callback([o] { compare_command(*o); });
});

}  // namespace
}  // namespace fcv
