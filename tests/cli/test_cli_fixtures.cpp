// A technique added as one folder (tests/fixtures/techniques/<name>/: descriptor, reference, fast
// variant, suite.json) gets, with no edit elsewhere: `fcv list techniques`, `fcv run` on its
// suite within budget, and a report with its own section, table and speed-versus-error chart.
// Also: `fcv render` writes each output kind by extension, and its exit statuses.
#include "tests/common/test_files.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;

struct CommandRun {
  int status = -1;
  std::string output;
};

CommandRun run(const std::string& exe, const std::string& args) {
  CommandRun r;
  const std::string command = "'" + exe + "' " + args + " 2>&1";
  FILE* p = ::popen(command.c_str(), "r");
  char buf[4096];
  while (p && std::fgets(buf, sizeof buf, p)) r.output += buf;
  const int st = p ? ::pclose(p) : -1;
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

fs::path fresh(const std::string& name) {
  const fs::path d = fs::path(FCV_TEST_TMP) / "cli_fixtures" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

using fcv::testing_files::slurp;

TEST(TechniqueFixtures, EachFolderIsListedRunWithinBudgetAndReported) {
  int folders = 0;
  for (const auto& entry : fs::directory_iterator(FCV_FIXTURES_DIR)) {
    if (!entry.is_directory()) continue;
    ++folders;
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    const CommandRun list = run(FCV_FIXTURES_EXE, "list techniques --json");
    ASSERT_EQ(list.status, 0) << list.output;
    EXPECT_NE(list.output.find("\"name\": \"" + name + "\""), std::string::npos) << list.output;
    EXPECT_EQ(run(FCV_EXE, "list techniques --json").output.find("\"name\": \"" + name + "\""), std::string::npos)
        << "a fixture leaked into the real fcv";

    const fs::path dir = fresh(name);
    const CommandRun r = run(FCV_FIXTURES_EXE, "run '" + (entry.path() / "suite.json").string() + "' --out '" + (dir / "r.json").string() + "'");
    ASSERT_EQ(r.status, 0) << r.output;
    const auto results = nlohmann::json::parse(slurp(dir / "r.json"));
    ASSERT_TRUE(results["techniques"].contains(name));
    std::size_t compared = 0;
    for (const auto& rec : results["records"]) {
      EXPECT_TRUE(rec["within_budget"].get<bool>()) << rec.dump();
      compared += !rec["error"].is_null();
    }
    EXPECT_GT(compared, 0u);

    const CommandRun rep = run(FCV_FIXTURES_EXE, "report '" + (dir / "r.json").string() + "' --out '" + (dir / "report").string() + "'");
    ASSERT_EQ(rep.status, 0) << rep.output;
    const std::string index = slurp(dir / "report" / "index.md");
    EXPECT_NE(index.find(name), std::string::npos);
    EXPECT_NE(index.find("fast"), std::string::npos) << "the fast variant's row";
    bool chart = false;
    for (const auto& f : fs::recursive_directory_iterator(dir / "report" / "charts")) chart |= f.path().extension() == ".png";
    EXPECT_TRUE(chart) << "no chart for technique " << name;
  }
  EXPECT_GE(folders, 1);
}

TEST(RenderOutputs, RowsGoToCsvAndAMissingKindWritesNothing) {
  const fs::path dir = fresh("render_rows");
  std::ofstream(dir / "rows.json") << R"({"technique": "toy", "dataset": "gaussian-blob:size=8", "mode": "rows", "rows": 5})";
  const CommandRun ok = run(FCV_FIXTURES_EXE, "render '" + (dir / "rows.json").string() + "' --out '" + (dir / "doi.csv").string() + "'");
  ASSERT_EQ(ok.status, 0) << ok.output;
  EXPECT_EQ(slurp(dir / "doi.csv"), "doi\n0.1\n0.3\n0.5\n0.7\n0.9\n");
  // the rows mode has no image: exit 2, and not even the CSV named first is written
  const CommandRun bad = run(FCV_FIXTURES_EXE, "render '" + (dir / "rows.json").string() + "' --out '" + (dir / "b.csv").string() + "' --out '" +
                                            (dir / "b.png").string() + "'");
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_FALSE(fs::exists(dir / "b.csv"));
  EXPECT_FALSE(fs::exists(dir / "b.png"));
}

TEST(RenderExit, ABrokenBudgetExitsOneAndStillWritesTheRecord) {
  const fs::path dir = fresh("render_budget");
  // 4x4 samples cannot reach 80 dB against the exact coverage
  std::ofstream(dir / "disc.json") << R"({"technique": "toy", "dataset": "gaussian-blob:size=8", "radius": 7, "image": [24, 24],
                                         "budget": {"psnr_db_min": 80}})";
  const CommandRun r = run(FCV_FIXTURES_EXE, "render '" + (dir / "disc.json").string() + "' --variant fast --metrics '" + (dir / "m.json").string() + "'");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("over its budget"), std::string::npos) << r.output;
  const auto m = nlohmann::json::parse(slurp(dir / "m.json"));
  EXPECT_FALSE(m["within_budget"].get<bool>());
  // control: a budget it meets exits 0
  std::ofstream(dir / "easy.json") << R"({"technique": "toy", "dataset": "gaussian-blob:size=8", "radius": 7, "image": [24, 24],
                                         "budget": {"psnr_db_min": 20}})";
  EXPECT_EQ(run(FCV_FIXTURES_EXE, "render '" + (dir / "easy.json").string() + "' --variant fast --metrics '" + (dir / "e.json").string() + "'").status, 0);
}

TEST(RunCaseTimeout, AHangingOrCrashingCaseBecomesFailedRecordsAndTheRunGoesOn) {
  const fs::path dir = fresh("case_timeout");
  std::ofstream(dir / "suite.json") << R"({"name": "misbehaving", "repeat": 1, "cases": [
      {"name": "fine", "scene": {"technique": "toy", "dataset": "gaussian-blob:size=8", "radius": 5, "image": [16, 16]},
       "budget": {"psnr_db_min": 20}},
      {"name": "hangs", "scene": {"technique": "toy", "dataset": "gaussian-blob:size=8", "radius": 5, "image": [16, 16], "stall_s": 120},
       "budget": {"psnr_db_min": 20}},
      {"name": "crashes", "scene": {"technique": "toy", "dataset": "gaussian-blob:size=8", "radius": 5, "image": [16, 16], "abort": true},
       "budget": {"psnr_db_min": 20}},
      {"name": "fine-after", "scene": {"technique": "toy", "dataset": "gaussian-blob:size=8", "radius": 6, "image": [16, 16]},
       "budget": {"psnr_db_min": 20}}]})";
  const auto start = std::chrono::steady_clock::now();
  const CommandRun r = run(FCV_FIXTURES_EXE, "run '" + (dir / "suite.json").string() + "' --case-timeout 3 --out '" + (dir / "r.json").string() + "'");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.status, 1) << r.output;  // failed records: the run's check fails, but it finishes
  EXPECT_LT(seconds, 60) << "the 120 s stall was not cut at 3 s";
  const auto results = nlohmann::json::parse(slurp(dir / "r.json"));
  std::map<std::string, std::string> failure;  // case/variant -> failure ("" when it ran)
  for (const auto& rec : results["records"])
    failure[rec["case"].get<std::string>() + "/" + rec["variant"].get<std::string>()] = rec.value("failure", std::string());
  EXPECT_EQ(failure["fine/fast"], "");
  EXPECT_EQ(failure["hangs/fast"], "timeout");
  EXPECT_EQ(failure["hangs/reference"], "timeout");  // the case's process is killed as a whole
  EXPECT_EQ(failure["crashes/fast"], "crash");
  EXPECT_EQ(failure["fine-after/fast"], "");
  EXPECT_EQ(results["settings"]["case_timeout_s"], 3);
  for (const auto& rec : results["records"]) {
    if (rec["case"] == "fine" || rec["case"] == "fine-after") {
      EXPECT_TRUE(rec["within_budget"].get<bool>()) << rec.dump();
    }
  }
}

}  // namespace
