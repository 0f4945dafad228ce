// Shared by the test executables: a fresh folder per test under the build tree's test temp
// space (FCV_TEST_TMP), and whole-file reads and writes.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace fcv::testing_files {

// FCV_TEST_TMP/<area>/<suite>.<test>[/<name>], emptied and created.
inline std::filesystem::path fresh_test_dir(const std::string& area, const std::string& name = "") {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::filesystem::path dir = std::filesystem::path(FCV_TEST_TMP) / area / (std::string(info->test_suite_name()) + "." + info->name());
  if (!name.empty()) dir /= name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_file(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

// The committed regression inputs of a fuzz target (fuzz/corpus/<target>/reg-*, fuzz/README.md),
// sorted by name; none when the target has no corpus folder.
inline std::vector<std::filesystem::path> fuzz_regression_inputs(const std::string& target) {
  const std::filesystem::path dir = std::filesystem::path(FCV_SOURCE_ROOT) / "fuzz" / "corpus" / target;
  std::vector<std::filesystem::path> out;
  if (!std::filesystem::is_directory(dir)) return out;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().filename().string().rfind("reg-", 0) == 0) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace fcv::testing_files
