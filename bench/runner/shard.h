// Running a suite on several machines (bench/README.md "Running a suite"): `fcv run SUITE
// --shard K/N` runs the cases whose index i (0-based, in suite order, each sweep point a case)
// has i mod N = K - 1, and says so in the result file's "shard" object; a Slurm job array sets
// K and N through SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT. `fcv merge` puts the shards'
// files back into one, in the order of the whole run.
#pragma once
#include "bench/runner/suite.h"

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace fcv {

struct Shard {
  int index = 1;       // 1..count
  int count = 1;
  std::string source;  // "--shard" or "SLURM_ARRAY_TASK_ID"
};

// "K/N" with 1 <= K <= N; InputError naming --shard otherwise.
Shard parse_shard(const std::string& text);

using EnvironmentLookup = std::function<const char*(const char*)>;
// The shard of a Slurm array task: SLURM_ARRAY_TASK_COUNT tasks with ids MIN, MIN + STEP, ...
// (SLURM_ARRAY_TASK_MIN, default 0; SLURM_ARRAY_TASK_STEP, default 1); task id MIN + i*STEP is
// shard i + 1. nullopt when SLURM_ARRAY_TASK_ID is not set; InputError naming the variable when
// the values do not fit (an array given as a list, "--array=1,3,7": use --shard).
std::optional<Shard> shard_from_environment(const EnvironmentLookup& getenv = [](const char* n) { return std::getenv(n); });

// Keeps the shard's cases of `suite` (in order) and returns the result file's "shard" object:
// {"index", "count", "source", "suite_cases": cases before, "cases": kept names, "case_indices"}.
nlohmann::json select_shard(Suite& suite, const Shard& shard);

// The result documents of `files` merged into one (fcv merge): the records in the whole run's
// order (by case index when the files are shards), "started" the earliest, "wall_seconds" the
// longest, "merged_from" one entry per file. InputError naming the file and the field when the
// files are not parts of one run: different suites, fcv versions, commits or settings, a
// case + variant in two files, shards of different counts, a shard twice or one missing.
nlohmann::json merge_results(const std::vector<std::filesystem::path>& files);

}  // namespace fcv
