// Sharding (fcv run --shard K/N, Slurm job arrays) and fcv merge: a sharded and merged run of
// the quick suite has exactly the whole run's case/variant list, in the same order; merge
// refuses files that are not the parts of one run.
#include "bench/runner/results_file.h"
#include "bench/runner/shard.h"
#include "tests/common/input_error.h"
#include "tests/harness/harness_test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <map>

namespace fcv::test {
namespace {


using Keys = std::vector<std::pair<std::string, std::string>>;

Keys case_variant_list(const nlohmann::json& results) {
  Keys out;
  for (const auto& r : results["records"]) out.emplace_back(r["case"], r["variant"]);
  return out;
}

// The fixture's list with each case's records together (as a run writes them; the fixture
// has a failed record of its first case at the end).
Keys grouped_by_case(const Keys& keys) {
  Keys out;
  for (const auto& k : keys) {
    if (std::any_of(out.begin(), out.end(), [&](const auto& o) { return o.first == k.first; })) continue;
    for (const auto& same : keys)
      if (same.first == k.first) out.push_back(same);
  }
  return out;
}

// ---- choosing a shard

TEST(Shard, ParsesKOfN) {
  const Shard s = parse_shard("2/5");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 5);
  for (const char* bad : {"0/3", "4/3", "3", "a/b", "1/0", "1/3x", "-1/3"})
    EXPECT_NE(input_error([&] { parse_shard(bad); }).find("--shard"), std::string::npos) << bad;
}

TEST(Shard, FromSlurmArrayVariables) {
  auto env = [](std::map<std::string, std::string> vars) {
    return [vars](const char* name) -> const char* {
      auto it = vars.find(name);
      return it == vars.end() ? nullptr : it->second.c_str();
    };
  };
  EXPECT_FALSE(shard_from_environment(env({})).has_value());
  auto s = shard_from_environment(env({{"SLURM_ARRAY_TASK_ID", "3"}, {"SLURM_ARRAY_TASK_COUNT", "4"}, {"SLURM_ARRAY_TASK_MIN", "0"}}));
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->index, 4);  // --array=0-3: task 3 is the last of 4
  EXPECT_EQ(s->count, 4);
  EXPECT_EQ(s->source, "SLURM_ARRAY_TASK_ID");
  s = shard_from_environment(env({{"SLURM_ARRAY_TASK_ID", "1"}, {"SLURM_ARRAY_TASK_COUNT", "4"}, {"SLURM_ARRAY_TASK_MIN", "1"}}));
  EXPECT_EQ(s->index, 1);  // --array=1-4: task 1 is the first
  s = shard_from_environment(env({{"SLURM_ARRAY_TASK_ID", "6"}, {"SLURM_ARRAY_TASK_COUNT", "4"}, {"SLURM_ARRAY_TASK_MIN", "0"},
                                  {"SLURM_ARRAY_TASK_STEP", "2"}}));
  EXPECT_EQ(s->index, 4);  // --array=0-6:2
  // A list (--array=1,3,7), a missing count, garbage: refused, naming the variable.
  EXPECT_NE(input_error([&] {
              shard_from_environment(env({{"SLURM_ARRAY_TASK_ID", "7"}, {"SLURM_ARRAY_TASK_COUNT", "3"}, {"SLURM_ARRAY_TASK_MIN", "1"}}));
            }).find("SLURM_ARRAY_TASK_ID"), std::string::npos);
  EXPECT_NE(input_error([&] { shard_from_environment(env({{"SLURM_ARRAY_TASK_ID", "1"}})); }).find("SLURM_ARRAY_TASK_COUNT"),
            std::string::npos);
  EXPECT_NE(input_error([&] {
              shard_from_environment(env({{"SLURM_ARRAY_TASK_ID", "x"}, {"SLURM_ARRAY_TASK_COUNT", "3"}}));
            }).find("expected an integer"), std::string::npos);
}

TEST(Shard, EveryNthCaseSweepPointsIncluded) {
  const Suite whole = load_suite(find_suite_file("quick"));
  ASSERT_GE(whole.cases.size(), 7u);
  std::vector<std::string> seen(whole.cases.size());
  for (int k = 1; k <= 3; ++k) {
    Suite part = whole;
    const nlohmann::json info = select_shard(part, Shard{k, 3, "--shard"});
    EXPECT_EQ(info["suite_cases"], whole.cases.size());
    ASSERT_EQ(info["cases"].size(), part.cases.size());
    for (std::size_t j = 0; j < part.cases.size(); ++j) {
      const std::size_t i = info["case_indices"][j];
      EXPECT_EQ(i % 3, std::size_t(k - 1));
      EXPECT_EQ(part.cases[j].name, whole.cases[i].name);
      EXPECT_TRUE(seen[i].empty()) << "case " << i << " in two shards";
      seen[i] = part.cases[j].name;
    }
  }
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], whole.cases[i].name) << "case " << i << " in no shard";
}

// ---- the whole quick suite, sharded and merged

TEST(Shard, AShardedAndMergedRunHasTheWholeRunsCasesInOrder) {
  for (const char* v : {"SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_MIN", "SLURM_ARRAY_TASK_STEP"})
    unsetenv(v);  // a test run inside a Slurm array: the whole run must be whole
  const auto dir = fresh_dir("shard_quick");
  const auto whole = dir / "whole.json";
  auto r = run_fcv("run quick --repeat 0 --out '" + whole.string() + "'");
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.output;  // 1: a record over budget, still written
  std::vector<std::filesystem::path> shards;
  for (int k = 1; k <= 3; ++k) {
    shards.push_back(dir / ("shard" + std::to_string(k) + ".json"));
    const std::string out = " --out '" + shards.back().string() + "'";
    if (k == 2) {  // from a Slurm array's variables (--array=0-2, task 1)
      setenv("SLURM_ARRAY_TASK_ID", "1", 1);
      setenv("SLURM_ARRAY_TASK_COUNT", "3", 1);
      setenv("SLURM_ARRAY_TASK_MIN", "0", 1);
      r = run_fcv("run quick --repeat 0" + out);
      for (const char* v : {"SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_MIN"}) unsetenv(v);
    } else {
      r = run_fcv("run quick --repeat 0 --shard " + std::to_string(k) + "/3" + out);
    }
    ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.output;
    const auto doc = read_json(shards.back());
    EXPECT_EQ(doc["shard"]["index"], k);
    EXPECT_EQ(doc["shard"]["count"], 3);
    EXPECT_EQ(doc["shard"]["source"], k == 2 ? "SLURM_ARRAY_TASK_ID" : "--shard");
  }
  const auto merged = dir / "merged.json";
  r = run_fcv("merge '" + shards[2].string() + "' '" + shards[0].string() + "' '" + shards[1].string() + "' --out '" +
              merged.string() + "'");  // out of order on purpose
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto all = read_json(merged), expected = read_json(whole);
  EXPECT_TRUE(results_problems(all).empty()) << results_problems(all).front();
  EXPECT_FALSE(all.contains("shard"));
  EXPECT_EQ(all["merged_from"].size(), 3u);
  EXPECT_EQ(case_variant_list(all), case_variant_list(expected));
  EXPECT_GT(case_variant_list(expected).size(), 10u);

  // Not the parts of one run: a shard missing, a shard twice, a whole run with a shard.
  r = run_fcv("merge '" + shards[0].string() + "' '" + shards[1].string() + "' --out '" + (dir / "x.json").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("shard 3 is missing"), std::string::npos) << r.output;
  r = run_fcv("merge '" + shards[0].string() + "' '" + shards[1].string() + "' '" + shards[2].string() + "' '" +
              shards[1].string() + "' --out '" + (dir / "x.json").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("shard.index: shard 2 again"), std::string::npos) << r.output;
  r = run_fcv("merge '" + whole.string() + "' '" + shards[0].string() + "' --out '" + (dir / "x.json").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.json"));
}

// ---- merge refusals on synthetic shards of the fixture

// The fixture's records split by case into `count` shards, as fcv run --shard would write them.
std::vector<nlohmann::json> fixture_shards(int count) {
  const auto whole = read_json(results_fixture());
  std::vector<std::string> cases;
  for (const auto& r : whole["records"])
    if (std::find(cases.begin(), cases.end(), r["case"]) == cases.end()) cases.push_back(r["case"]);
  std::vector<nlohmann::json> out;
  for (int k = 1; k <= count; ++k) {
    nlohmann::json doc = whole;
    doc["records"] = nlohmann::json::array();
    doc["shard"] = {{"index", k}, {"count", count}, {"source", "--shard"}, {"suite_cases", cases.size()},
                    {"cases", nlohmann::json::array()}, {"case_indices", nlohmann::json::array()}};
    for (std::size_t i = 0; i < cases.size(); ++i) {
      if (int(i % count) != k - 1) continue;
      doc["shard"]["cases"].push_back(cases[i]);
      doc["shard"]["case_indices"].push_back(i);
      for (const auto& r : whole["records"])
        if (r["case"] == cases[i]) doc["records"].push_back(r);
    }
    out.push_back(doc);
  }
  return out;
}

std::vector<std::filesystem::path> write_all(const std::string& name, const std::vector<nlohmann::json>& docs) {
  const auto dir = fresh_dir(name);
  std::vector<std::filesystem::path> files;
  for (std::size_t i = 0; i < docs.size(); ++i) {
    files.push_back(dir / ("part" + std::to_string(i + 1) + ".json"));
    write_json(files.back(), docs[i]);
  }
  return files;
}

TEST(Merge, RestoresTheWholeRunsOrder) {
  auto parts = fixture_shards(3);
  const auto merged = merge_results(write_all("merge_order", {parts[1], parts[2], parts[0]}));
  EXPECT_EQ(case_variant_list(merged), grouped_by_case(case_variant_list(read_json(results_fixture()))));
}

TEST(Merge, RefusesDifferentSuitesAndVersions) {
  auto parts = fixture_shards(2);
  parts[1]["suite"] = "other";
  auto files = write_all("merge_suite", parts);
  EXPECT_NE(input_error([&] { merge_results(files); }).find("part2.json: suite: \"other\""), std::string::npos);
  parts = fixture_shards(2);
  parts[1]["fcv_version"] = "9.9.9";
  files = write_all("merge_version", parts);
  EXPECT_NE(input_error([&] { merge_results(files); }).find("fcv_version"), std::string::npos);
  parts = fixture_shards(2);
  parts[0]["settings"]["repeat"] = 1;
  files = write_all("merge_settings", parts);
  EXPECT_NE(input_error([&] { merge_results(files); }).find("settings"), std::string::npos);
}

TEST(Merge, RefusesADuplicateCaseAndVariant) {
  auto parts = fixture_shards(2);
  parts[1]["records"].push_back(parts[0]["records"][0]);
  parts[1]["shard"]["cases"].push_back(parts[0]["records"][0]["case"]);
  parts[1]["shard"]["case_indices"].push_back(0);
  const auto files = write_all("merge_duplicate", parts);
  const std::string msg = input_error([&] { merge_results(files); });
  EXPECT_NE(msg.find("case 'neghip-dvr' variant 'reference' is also in"), std::string::npos) << msg;
}

TEST(Merge, RefusesMissingAndMismatchedShards) {
  auto parts = fixture_shards(3);
  auto files = write_all("merge_missing", {parts[0], parts[2]});
  EXPECT_NE(input_error([&] { merge_results(files); }).find("shard 2 is missing"), std::string::npos);
  auto other = fixture_shards(2);
  files = write_all("merge_counts", {parts[0], parts[1], parts[2], other[1]});
  EXPECT_NE(input_error([&] { merge_results(files); }).find("shard"), std::string::npos);
  // Unsharded files that do not overlap merge in the given order (negative control).
  auto a = read_json(results_fixture()), b = a;
  a["records"].erase(a["records"].begin() + 3, a["records"].end());
  b["records"].erase(b["records"].begin(), b["records"].begin() + 3);
  EXPECT_EQ(case_variant_list(merge_results(write_all("merge_plain", {a, b}))), case_variant_list(read_json(results_fixture())));
}

}  // namespace
}  // namespace fcv::test
