// fcv run SUITE [--out RESULTS.json] [--repeat N] [--threads N] [--images DIR] [--shard K/N] [--case-timeout S]
#include "apps/fcv/command.h"
#include "bench/runner/peer_process.h"
#include "bench/runner/runner.h"
#include "bench/runner/shard.h"
#include "bench/runner/suite.h"
#include "core/error.h"
#include "core/files.h"

#include <iostream>

namespace fcv {
namespace {

struct RunCommandOptions {
  std::string suite;
  std::string out;
  int repeat = -1;  // -1: the suite's
  int threads = 0;
  std::string images;
  std::string shard;  // "K/N"; empty: from SLURM_ARRAY_TASK_ID / _COUNT when set, else the whole suite
  double case_timeout = 0;  // > 0: each case in a child process, killed after this many seconds
  int only_case = -1;       // the child's side: run only this case (index after the shard selection)
};

// The command line that makes a child `fcv run` select the same cases with the same settings.
std::vector<std::string> child_command(const RunCommandOptions& o, const Suite& suite, const std::optional<Shard>& shard) {
  std::vector<std::string> argv = {fcv_executable(), "run", suite.file.string(), "--threads", std::to_string(o.threads)};
  if (o.repeat >= 0) argv.insert(argv.end(), {"--repeat", std::to_string(o.repeat)});
  if (!o.images.empty()) argv.insert(argv.end(), {"--images", o.images});
  if (shard) argv.insert(argv.end(), {"--shard", std::to_string(shard->index) + "/" + std::to_string(shard->count)});
  return argv;
}

void require_folder_of(const std::filesystem::path& file, const std::string& option) {
  const auto dir = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(dir)) fail_input(file.string(), option + ": output folder '" + dir.string() + "' does not exist");
}

void run_command(const RunCommandOptions& o) {
  Suite suite = load_suite(find_suite_file(o.suite));
  const std::optional<Shard> shard = o.shard.empty() ? shard_from_environment() : std::optional<Shard>(parse_shard(o.shard));
  const nlohmann::json shard_info = shard ? select_shard(suite, *shard) : nlohmann::json();
  if (o.only_case >= 0) {
    if (std::size_t(o.only_case) >= suite.cases.size()) fail_input(suite.file.string(), "--only-case: no case " + std::to_string(o.only_case));
    suite.cases = {suite.cases[std::size_t(o.only_case)]};
  }
  std::string default_out = suite.name + "-results.json";
  if (shard) default_out = suite.name + "-results-" + std::to_string(shard->index) + "of" + std::to_string(shard->count) + ".json";
  const std::filesystem::path out = std::filesystem::path(o.out.empty() ? default_out : o.out);
  require_folder_of(out, "--out");
  RunOptions options;
  options.threads = o.threads;
  if (o.repeat >= 0) options.repeat = o.repeat;
  options.progress = &std::cerr;
  options.case_timeout_s = o.case_timeout;
  if (o.case_timeout > 0) options.child_command = child_command(o, suite, shard);
  if (!o.images.empty()) {
    options.images_dir = o.images;
    std::filesystem::create_directories(options.images_dir);
  }
  std::cerr << "fcv run: suite '" << suite.name << "' (" << suite.file.string() << "): " << suite.cases.size() << " cases";
  if (shard)
    std::cerr << " of " << shard_info["suite_cases"].get<std::size_t>() << ", shard " << shard->index << "/" << shard->count
              << " (" << shard->source << ")";
  std::cerr << "\n";
  nlohmann::json results = run_suite(suite, options);
  if (shard) results["shard"] = shard_info;
  write_text_atomically(out, results.dump(2) + "\n");
  std::cerr << "fcv run: wrote " << results["records"].size() << " records to " << out.string() << "\n";
  const auto failures = budget_failures(results);
  if (failures.empty()) return;
  for (const auto& f : failures) std::cerr << "fcv run: over budget or failed: " << f << "\n";
  std::cerr << "fcv run: " << failures.size() << " of " << results["records"].size() << " records failed their check\n";
  command_exit_code() = 1;
}

CommandRegistrar reg_run(60, [](CLI::App& app) {
  auto o = std::make_shared<RunCommandOptions>();
  auto* c = app.add_subcommand("run", "run every case x variant of a suite: time, error against the reference, budget");
  c->add_option("suite", o->suite, "suite name (fcv list suites) or suite file")->required();
  c->add_option("--out", o->out, "result file (JSON); default <suite>-results.json");
  c->add_option("--repeat", o->repeat, "timed frames per variant after the warm-up (default: the suite's)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--images", o->images, "also write each case's images to DIR/<case>/<variant>.png");
  c->add_option("--shard", o->shard,
                "run shard K of N: the cases i (0-based, sweep points included) with i mod N = K-1; default from "
                "SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT when set (fcv merge joins the shards)");
  c->add_option("--case-timeout", o->case_timeout,
                "run each case in a child process and kill it after S seconds: a hanging or crashing case becomes "
                "failed records (\"failure\": \"timeout\" or \"crash\") and the run goes on (default 0: in-process, no limit)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--only-case", o->only_case, "run only case I of the (sharded) suite (used by --case-timeout)")
      ->group("");  // internal: hidden from --help
  add_threads_option(c, o->threads);
  c->callback([o] { run_command(*o); });
});

}  // namespace
}  // namespace fcv
