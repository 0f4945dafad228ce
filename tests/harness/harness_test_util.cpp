#include "tests/harness/harness_test_util.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace fcv::test {

std::filesystem::path fresh_dir(const std::string& name) {
  // One folder per process: ctest runs each test in its own process, several at once, and a
  // suite's SetUpTestSuite runs in every one of them.
  const auto dir = std::filesystem::path(FCV_TEST_TMP) / "harness" / (name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

CommandResult run_fcv(const std::string& args) {
  CommandResult r;
  const std::string cmd = std::string("'") + FCV_EXE + "' " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.output.append(buf, n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

nlohmann::json test_scene() {
  return {{"technique", "twolevel"},
          {"dataset", "gaussian-blob:size=8"},
          {"camera", {{"azimuth", 30}, {"elevation", 20}}},
          {"image", {16, 12}},
          {"budget", {{"psnr_db_min", 30}}}};
}

nlohmann::json test_suite_json(const nlohmann::json& variants) {
  return {{"name", "harness-test"},
          {"description", "test-only variants"},
          {"repeat", 3},
          {"cases", {{{"name", "ramp"}, {"scene", test_scene()}, {"reference", "test-reference"}, {"variants", variants}}}}};
}

void write_json(const std::filesystem::path& file, const nlohmann::json& j) { std::ofstream(file) << j.dump(2); }

nlohmann::json run_suite_json(const nlohmann::json& suite_json, RunOptions options) {
  return run_suite(parse_suite(suite_json, "harness-test.json"), options);
}

const nlohmann::json& record_of(const nlohmann::json& results, const std::string& variant) {
  for (const auto& r : results["records"])
    if (r["variant"] == variant) return r;
  throw std::runtime_error("no record of " + variant);
}

std::filesystem::path results_fixture() {
  return std::filesystem::path(FCV_SOURCE_ROOT) / "tests" / "harness" / "fixtures" / "results_fixture.json";
}

nlohmann::json read_json(const std::filesystem::path& file) { return nlohmann::json::parse(read_text(file)); }

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace fcv::test
