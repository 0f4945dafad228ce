#include "bench/runner/machine.h"

#include "core/files.h"
#include "core/parallel.h"

#include <sys/utsname.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <thread>

namespace fcv {
namespace {

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) != 0) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string v = line.substr(colon + 1);
    v.erase(0, v.find_first_not_of(' '));
    return v;
  }
  return "unknown";
}

std::string os_description() {
  utsname u{};
  if (uname(&u) != 0) return "unknown";
  std::string s = std::string(u.sysname) + " " + u.release + " " + u.machine;
  std::ifstream in("/etc/os-release");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("PRETTY_NAME=", 0) != 0) continue;
    std::string name = line.substr(12);
    if (name.size() >= 2 && name.front() == '"') name = name.substr(1, name.size() - 2);
    return name + " (" + s + ")";
  }
  return s;
}

std::string compiler_description() {
#if defined(__clang__)
  return std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  return std::string("gcc ") + __VERSION__;
#else
  return "unknown";
#endif
}

// Output of a short command, first line, or "" when it fails.
std::string command_line_output(const std::string& command) {
  FILE* p = popen(command.c_str(), "r");
  if (!p) return "";
  char buf[256] = {0};
  const bool got = std::fgets(buf, sizeof buf, p) != nullptr;
  const int status = pclose(p);
  if (!got || status != 0) return "";
  std::string s = buf;
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

std::string git_commit() {
  const std::string root = fcv_root().string();
  if (root.find('\'') != std::string::npos) return "";
  const std::string git = "git -C '" + root + "' ";
  std::string commit = command_line_output(git + "rev-parse HEAD 2>/dev/null");
  if (commit.empty()) return "";
  // reports/ (the generator and the generated reports) does not change results; scripts/paper.sh checks it
  if (!command_line_output(git + "status --porcelain --untracked-files=no -- . ':(exclude)reports' 2>/dev/null | head -1").empty()) commit += "-dirty";
  return commit;
}

}  // namespace

nlohmann::json machine_description(int threads) {
  nlohmann::json m = {
      {"cpu", cpu_model()},
      {"threads", resolve_threads(threads)},
      {"hardware_threads", std::thread::hardware_concurrency()},
      {"os", os_description()},
      {"compiler", compiler_description()},
      {"fcv_version", FCV_VERSION},
  };
  const std::string commit = git_commit();
  m["git_commit"] = commit.empty() ? nlohmann::json(nullptr) : nlohmann::json(commit);
  return m;
}

}  // namespace fcv
