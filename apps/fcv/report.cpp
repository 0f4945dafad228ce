// fcv report RESULTS.json --out DIR [--bench GOOGLE_BENCHMARK.json ...]
// Runs the report generator reports/fcv_report.py (under fcv_root()) with Debian's python3,
// which has matplotlib; the generator writes DIR/index.md, DIR/charts/*.png|svg, DIR/tables/*.tex.
#include "apps/fcv/command.h"
#include "bench/runner/results_file.h"
#include "core/error.h"
#include "core/files.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <vector>

extern char** environ;

namespace fcv {
namespace {

struct ReportOptions {
  std::string results;
  std::string out;
  std::vector<std::string> bench;
};

// Debian's interpreter (matplotlib comes from python3-matplotlib), else the first python3 on PATH.
std::string python_interpreter() {
  if (const char* env = std::getenv("FCV_PYTHON"); env && *env) return env;
  if (::access("/usr/bin/python3", X_OK) == 0) return "/usr/bin/python3";
  return "python3";
}

int run_program(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0) return 127;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

void report_command(const ReportOptions& o) {
  load_results(o.results);  // a malformed file fails here, with the field named
  for (const auto& b : o.bench)
    if (!std::filesystem::is_regular_file(b)) fail_input(b, "--bench: no such file");
  const auto script = fcv_root() / "reports" / "fcv_report.py";
  if (!std::filesystem::is_regular_file(script)) fail_input(script.string(), "report generator not found (set FCV_ROOT?)");
  std::filesystem::create_directories(o.out);
  const std::string python = python_interpreter();
  std::vector<std::string> argv = {python, script.string(), o.results, "--out", o.out};
  for (const auto& b : o.bench) {
    argv.push_back("--bench");
    argv.push_back(b);
  }
  const int rc = run_program(argv);
  if (rc == 127) throw InputError(python + ": cannot run python3 (install python3 and python3-matplotlib)");
  if (rc == 3) throw InputError(python + ": matplotlib is missing (apt-get install python3-matplotlib)");
  if (rc != 0) throw InputError(script.string() + ": the report generator failed (exit " + std::to_string(rc) + ")");
  std::cerr << "fcv report: wrote " << (std::filesystem::path(o.out) / "index.md").string() << "\n";
}

CommandRegistrar reg(80, [](CLI::App& app) {
  auto o = std::make_shared<ReportOptions>();
  auto* c = app.add_subcommand("report", "write paper-style tables and charts of a result file");
  c->add_option("results", o->results, "result file (from fcv run)")->required();
  c->add_option("--out", o->out, "output folder (index.md, charts/, tables/)")->required();
  c->add_option("--bench", o->bench, "Google Benchmark JSON (fcv_bench --benchmark_out=FILE.json) to include as a table");
  c->callback([o] { report_command(*o); });
});

}  // namespace
}  // namespace fcv
