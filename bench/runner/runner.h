// `fcv run`: every case x variant of a suite, into one result file (CONTRACT.md "Result files").
#pragma once
#include "bench/runner/suite.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace fcv {

struct RunOptions {
  int threads = 0;
  std::optional<int> repeat;          // overrides the suite's
  std::filesystem::path images_dir;   // when set: <dir>/<case>/<variant>.png
  std::ostream* progress = nullptr;   // progress lines (stderr in the command)
  // > 0: every case runs in a child process killed after this many seconds (bench/runner/
  // isolated_case.h); `child_command` is the `fcv run` command line that selects this suite's
  // cases (suite, shard, threads, repeat, images), to which "--only-case I --out FILE" is added.
  double case_timeout_s = 0;
  std::vector<std::string> child_command;
};

// The whole result document: fcv_version, suite, machine, settings, records.
nlohmann::json run_suite(const Suite& suite, const RunOptions& options);

// Records that failed or broke their budget, as "case/variant: why" lines.
std::vector<std::string> budget_failures(const nlohmann::json& results);

}  // namespace fcv
