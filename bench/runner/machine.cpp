#include "bench/runner/machine.h"

#include "core/files.h"
#include "core/parallel.h"

#include <sys/utsname.h>

#include <cstdio>
#include <cstdlib>
#include <set>
#include <utility>
#include <fstream>
#include <string>
#include <thread>

namespace fcv {
namespace {

// The first processor's fields of /proc/cpuinfo, and the number of distinct (physical id, core id)
// pairs over all processors (physical cores; 0 when the file does not say).
struct CpuInfo {
  std::string model_name = "unknown", vendor;
  int family = -1, model = -1, stepping = -1;
  int cores = 0;
};

CpuInfo read_cpuinfo() {
  CpuInfo info;
  std::ifstream in("/proc/cpuinfo");
  std::set<std::pair<std::string, std::string>> cores;
  std::string physical;
  int processors = 0;
  for (std::string line; std::getline(in, line);) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string key = line.substr(0, colon);
    while (!key.empty() && (key.back() == ' ' || key.back() == '\t')) key.pop_back();
    std::string v = line.substr(colon + 1);
    v.erase(0, v.find_first_not_of(' '));
    auto number = [&] { return std::atoi(v.c_str()); };
    if (key == "processor") ++processors;
    if (key == "physical id") physical = v;
    if (key == "core id") cores.emplace(physical, v);
    if (processors > 1) continue;  // the first processor describes the model
    if (key == "model name") info.model_name = v;
    else if (key == "vendor_id") info.vendor = v;
    else if (key == "cpu family") info.family = number();
    else if (key == "model") info.model = number();
    else if (key == "stepping") info.stepping = number();
  }
  info.cores = int(cores.size());
  return info;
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

std::string vector_isa() {
#if defined(__x86_64__) || defined(__i386__)
  if (__builtin_cpu_supports("avx512f")) return "avx512";
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return "avx2";
#endif
  return "scalar";
}

nlohmann::json machine_description(int threads) {
  const CpuInfo cpu = read_cpuinfo();
  auto known = [](int v) { return v < 0 ? nlohmann::json(nullptr) : nlohmann::json(v); };
  nlohmann::json m = {
      {"cpu", cpu.model_name},
      {"cpu_vendor", cpu.vendor},
      {"cpu_family", known(cpu.family)},
      {"cpu_model", known(cpu.model)},
      {"cpu_stepping", known(cpu.stepping)},
      {"vector_isa", vector_isa()},
      {"cores", cpu.cores > 0 ? cpu.cores : int(std::thread::hardware_concurrency())},
      {"threads", resolve_threads(threads)},
      {"hardware_threads", std::thread::hardware_concurrency()},
      {"os", os_description()},
      {"compiler", compiler_description()},
      {"fcv_version", FCV_VERSION},
  };
  if (const char* isa = std::getenv("FCV_ISA"); isa && *isa) m["fcv_isa"] = isa;
  const std::string commit = git_commit();
  m["git_commit"] = commit.empty() ? nlohmann::json(nullptr) : nlohmann::json(commit);
  return m;
}

}  // namespace fcv
