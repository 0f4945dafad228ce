// Shared by the test executables: a fresh folder per test under the build tree's test temp
// space (FCV_TEST_TMP), and whole-file reads and writes.
#pragma once
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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

}  // namespace fcv::testing_files
