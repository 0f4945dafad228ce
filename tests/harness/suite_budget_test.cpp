// Budgets that can fail (issue 11): every case of every committed suite that measures a
// variant against a reference has a budget, and the committed results are within it except
// the misses listed, with their reasons, in bench/known_misses.json. A listed miss that no
// longer misses is reported too, so the list cannot go stale.
#include "bench/runner/suite.h"
#include "core/files.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fnmatch.h>

#include <filesystem>
#include <fstream>

namespace fcv::test {
namespace {

namespace fs = std::filesystem;

nlohmann::json read(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

TEST(SuiteBudgets, EveryMeasuredCaseOfEverySuiteHasABudget) {
  int suites = 0;
  for (const auto& f : fs::directory_iterator(fs::path(FCV_SOURCE_ROOT) / "bench" / "suites")) {
    if (f.path().extension() != ".json") continue;
    ++suites;
    const Suite s = load_suite(f.path());
    for (const auto& c : s.cases) {
      if (c.variants.size() < 2) continue;  // the reference alone: nothing is compared
      EXPECT_FALSE(c.budget.empty()) << f.path().filename() << ": case " << c.name << " measures " << c.variants[1]
                                     << " against " << c.reference << " with no budget";
    }
  }
  EXPECT_GE(suites, 5);
}

struct KnownMiss {
  std::string suite, case_pattern, variant, why;
  bool matches(const std::string& s, const nlohmann::json& r) const {
    return s == suite && variant == r.value("variant", std::string()) &&
           ::fnmatch(case_pattern.c_str(), r.value("case", std::string()).c_str(), 0) == 0;
  }
};

std::vector<KnownMiss> known_misses() {
  std::vector<KnownMiss> out;
  for (const auto& m : read(fs::path(FCV_SOURCE_ROOT) / "bench" / "known_misses.json").at("misses")) {
    out.push_back({m.at("suite"), m.at("case"), m.at("variant"), m.at("why")});
    EXPECT_GT(out.back().why.size(), 20u) << "a known miss needs its reason: " << m.dump();
  }
  return out;
}

TEST(SuiteBudgets, CommittedResultsAreWithinBudgetExceptTheKnownMisses) {
  const auto misses = known_misses();
  std::vector<int> used(misses.size(), 0);
  int files = 0;
  for (const char* suite : {"paper", "stability"}) {
    const fs::path file = fs::path(FCV_SOURCE_ROOT) / "reports" / suite / "results.json";
    if (!fs::exists(file)) continue;
    ++files;
    for (const auto& r : read(file).at("records")) {
      if (r.value("within_budget", false)) continue;
      bool listed = false;
      for (std::size_t i = 0; i < misses.size(); ++i)
        if (misses[i].matches(suite, r)) listed = true, ++used[i];
      EXPECT_TRUE(listed) << suite << ": " << r.value("case", std::string()) << " / " << r.value("variant", std::string())
                          << " is over its budget and not in bench/known_misses.json: " << r.value("budget_violations", nlohmann::json()).dump();
    }
  }
  EXPECT_EQ(files, 2);
  for (std::size_t i = 0; i < misses.size(); ++i)
    EXPECT_GT(used[i], 0) << "bench/known_misses.json lists " << misses[i].suite << " " << misses[i].case_pattern << " / "
                          << misses[i].variant << ", which no longer misses its budget: remove it";
}

}  // namespace
}  // namespace fcv::test
