#include "core/files.h"

#include "core/error.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <unistd.h>

namespace fcv {

void write_atomically(const std::filesystem::path& target, const std::function<void(const std::filesystem::path&)>& write) {
  namespace fs = std::filesystem;
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir)) fail_input(target.string(), "output folder '" + dir.string() + "' does not exist");
  static thread_local std::mt19937_64 rng(std::random_device{}() ^ std::uint64_t(::getpid()));
  const fs::path tmp = dir / (target.stem().string() + ".tmp-" + std::to_string(rng() % 1000000000ULL) + target.extension().string());
  try {
    write(tmp);
    fs::rename(tmp, target);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

void write_text_atomically(const std::filesystem::path& target, const std::string& text) {
  write_atomically(target, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) fail_input(target.string(), "cannot write file");
  });
}

std::filesystem::path fcv_root() {
  if (const char* env = std::getenv("FCV_ROOT"); env && *env) return env;
  return FCV_SOURCE_ROOT;
}

std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail_input(path.string(), std::filesystem::exists(path) ? "cannot read file" : "no such file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string human_bytes(double b) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  int u = 0;
  while (b >= 1024 && u < 4) {
    b /= 1024;
    ++u;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.1f %s", b, units[u]);
  return buf;
}

}  // namespace fcv
