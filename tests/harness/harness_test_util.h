// Helpers of the harness tests: a fresh temp folder per test, running the fcv binary,
// a small in-memory suite of the test-only variants (test_variants.cpp).
#pragma once
#include "bench/runner/runner.h"
#include "bench/runner/suite.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace fcv::test {

// FCV_TEST_TMP/<name>, emptied.
std::filesystem::path fresh_dir(const std::string& name);

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};
// Runs FCV_EXE with `args` (a shell-quoted argument string).
CommandResult run_fcv(const std::string& args);

// A scene of the test variants: technique twolevel, a 16x12 image.
nlohmann::json test_scene();
// A suite document with one case per variant list; budget psnr_db_min 30.
nlohmann::json test_suite_json(const nlohmann::json& variants);

// Runs a suite document in this process (bench/runner/runner.h run_suite), named "harness-test.json".
nlohmann::json run_suite_json(const nlohmann::json& suite_json, RunOptions options = {});
// The first record of `variant` in a results document; throws when there is none.
const nlohmann::json& record_of(const nlohmann::json& results, const std::string& variant);
// tests/harness/fixtures/results_fixture.json, from the source root (not __FILE__: under
// ccache's base_dir __FILE__ is relative to the build folder).
std::filesystem::path results_fixture();

void write_json(const std::filesystem::path& file, const nlohmann::json& j);
nlohmann::json read_json(const std::filesystem::path& file);
std::string read_text(const std::filesystem::path& file);

}  // namespace fcv::test
