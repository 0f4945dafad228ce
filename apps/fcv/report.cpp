// fcv report RESULTS.json --out DIR [--bench GOOGLE_BENCHMARK.json ...]
// Runs the report generator, the Python package reports/fcv_report (under fcv_root()), as
// `python3 -m fcv_report` with reports/ on PYTHONPATH and Debian's python3, which has matplotlib.
// The generator writes DIR/index.md, DIR/charts/*.png|svg, DIR/tables/*.tex into a fresh folder
// and renames it over DIR, keeping DIR's other entries (results.json, images/).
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

// This process's environment with `dir` put first on PYTHONPATH.
std::vector<std::string> environment_with_pythonpath(const std::string& dir) {
  std::vector<std::string> env;
  std::string path = dir;
  for (char** e = environ; *e; ++e) {
    const std::string var = *e;
    if (var.rfind("PYTHONPATH=", 0) == 0) {
      if (var.size() > 11) path += ":" + var.substr(11);
    } else {
      env.push_back(var);
    }
  }
  env.push_back("PYTHONPATH=" + path);
  return env;
}

std::vector<char*> c_strings(const std::vector<std::string>& v) {
  std::vector<char*> out;
  for (const auto& s : v) out.push_back(const_cast<char*>(s.c_str()));
  out.push_back(nullptr);
  return out;
}

int run_program(const std::vector<std::string>& argv, const std::vector<std::string>& env) {
  auto args = c_strings(argv);
  auto envp = c_strings(env);
  pid_t pid = 0;
  if (posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), envp.data()) != 0) return 127;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

void report_command(const ReportOptions& o) {
  load_results(o.results);  // a malformed file fails here, with the field named
  for (const auto& b : o.bench)
    if (!std::filesystem::is_regular_file(b)) fail_input(b, "--bench: no such file");
  const auto reports = fcv_root() / "reports";
  const auto package = reports / "fcv_report";
  if (!std::filesystem::is_regular_file(package / "__main__.py"))
    fail_input(package.string(), "report generator not found (set FCV_ROOT?)");
  const std::string python = python_interpreter();
  std::vector<std::string> argv = {python, "-m", "fcv_report", o.results, "--out", o.out};
  for (const auto& b : o.bench) {
    argv.push_back("--bench");
    argv.push_back(b);
  }
  const int rc = run_program(argv, environment_with_pythonpath(reports.string()));
  if (rc == 127) throw InputError(python + ": cannot run python3 (install python3 and python3-matplotlib)");
  if (rc == 3) throw InputError(python + ": matplotlib is missing (apt-get install python3-matplotlib)");
  if (rc != 0) throw InputError(package.string() + ": the report generator failed (exit " + std::to_string(rc) + ")");
  std::cerr << "fcv report: wrote " << (std::filesystem::path(o.out) / "index.md").string() << "\n";
}

CommandRegistrar reg_report(80, [](CLI::App& app) {
  auto o = std::make_shared<ReportOptions>();
  auto* c = app.add_subcommand("report", "write paper-style tables and charts of a result file");
  c->add_option("results", o->results, "result file (from fcv run)")->required();
  c->add_option("--out", o->out, "output folder (index.md, charts/, tables/)")->required();
  c->add_option("--bench", o->bench, "Google Benchmark JSON (fcv_bench --benchmark_out=FILE.json) to include as a table");
  c->callback([o] { report_command(*o); });
});

}  // namespace
}  // namespace fcv
