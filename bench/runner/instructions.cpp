#include "bench/runner/instructions.h"

#include "bench/runner/peer_process.h"
#include "core/files.h"
#include "core/json_fields.h"
#include "core/registry.h"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define FCV_HAVE_CALLGRIND 1
#else
#define FCV_HAVE_CALLGRIND 0
#endif

namespace fcv {
namespace {

// The frame number kCountInstructionsEnv asks for; 0 = none (read once).
int wanted_frame() {
  static const int wanted = [] {
    const char* v = std::getenv(kCountInstructionsEnv);
    return v ? std::atoi(v) : 0;
  }();
  return wanted;
}

std::atomic<int> frames_started{0};

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::stringstream dirs(path);
  for (std::string dir; std::getline(dirs, dir, ':');)
    if (!dir.empty() && ::access((std::filesystem::path(dir) / program).c_str(), X_OK) == 0) return true;
  return false;
}

std::string read_text_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The last lines of a log, on one line, for a message.
std::string tail_of(const std::string& text, std::size_t count = 4) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  std::string t;
  for (std::size_t i = lines.size() > count ? lines.size() - count : 0; i < lines.size(); ++i) t += (t.empty() ? "" : " | ") + lines[i];
  return t.empty() ? "no log" : t;
}

// A temp folder for one measurement, removed with this object.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    static std::atomic<int> serial{0};
    path = std::filesystem::temp_directory_path() /
           ("fcv-instructions-" + std::to_string(::getpid()) + "-" + std::to_string(serial++));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};


// The frame counted: the second, a steady frame (the first may fill caches, compile kernels).
constexpr int kCountedFrame = 2;

double measure(const Scene& scene, const std::string& variant, int threads, const std::filesystem::path& fcv) {
  if (!FCV_HAVE_CALLGRIND)
    throw std::runtime_error("this fcv was built without <valgrind/callgrind.h> (install valgrind and rebuild)");
  if (!on_path("valgrind")) throw std::runtime_error("valgrind is not installed (apt-get install valgrind)");
  const VariantInfo& info = VariantRegistry::find(scene.technique, variant);
  const TempDir dir;
  const auto scene_json = dir.path / "scene.json", out = dir.path / "callgrind.out", log = dir.path / "valgrind.log";
  write_text_atomically(scene_json, scene.json.dump());
  std::vector<std::string> argv;
  if (info.peer && !have_display()) argv = xvfb_prefix();  // a VTK peer renders in the child: it needs X
  for (const std::string& a :
       {std::string("env"), std::string(kCountInstructionsEnv) + "=" + std::to_string(kCountedFrame),
        std::string("valgrind"), std::string("--tool=callgrind"), std::string("--instr-atstart=no"),
        "--callgrind-out-file=" + out.string(), "--log-file=" + log.string(),
        (fcv.empty() ? fcv_executable() : fcv.string()), std::string("peer-render"), std::string("--technique"),
        scene.technique, std::string("--variant"), variant, std::string("--scene-json"), scene_json.string(),
        std::string("--scene-file"), scene.file.string(), std::string("--threads"), std::to_string(threads)})
    argv.push_back(a);
  try {
    PeerProcess child(argv);  // its destructor says "quit" and waits: callgrind writes `out` at exit
    child.expect("ready");
    for (int frame = 1; frame <= kCountedFrame; ++frame) {
      child.send("frame -");
      child.expect("frame");
    }
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string(e.what()) + " [valgrind: " + tail_of(read_text_file(log)) + "]");
  }
  const auto total = callgrind_total(read_text_file(out));
  if (!total) throw std::runtime_error("callgrind wrote no total to " + out.string() + " [valgrind: " + tail_of(read_text_file(log)) + "]");
  if (*total <= 0)
    throw std::runtime_error("callgrind counted no instructions: no render() was bracketed with a CountedFrame "
                             "(bench/runner/timing.cpp)");
  return *total;
}

}  // namespace

CountedFrame::CountedFrame() {
  const int wanted = wanted_frame();
  if (wanted <= 0 || ++frames_started != wanted) return;
  active_ = true;
#if FCV_HAVE_CALLGRIND
  CALLGRIND_START_INSTRUMENTATION;
#endif
}

CountedFrame::~CountedFrame() {
#if FCV_HAVE_CALLGRIND
  if (active_) CALLGRIND_STOP_INSTRUMENTATION;
#endif
}

std::optional<double> callgrind_total(const std::string& text) {
  std::istringstream in(text);
  std::optional<double> summary, totals;
  for (std::string line; std::getline(in, line);) {
    for (auto [prefix, slot] : {std::pair{"summary:", &summary}, std::pair{"totals:", &totals}}) {
      const std::string p(prefix);
      if (line.rfind(p, 0) != 0) continue;
      std::istringstream fields(line.substr(p.size()));
      double first = 0;
      if (fields >> first) *slot = first;
    }
  }
  return totals ? totals : summary;
}

std::optional<double> count_instructions(const Scene& scene, const std::string& variant, int threads,
                                         std::string* why_not, const std::filesystem::path& fcv_executable) {
  try {
    return measure(scene, variant, threads, fcv_executable);
  } catch (const std::exception& e) {
    if (why_not) *why_not = std::string("instructions of ") + scene.technique + "/" + variant + ": " + e.what();
    return std::nullopt;
  }
}

std::optional<double> count_instructions(const std::filesystem::path& scene_file, const std::string& variant,
                                         int threads, std::string* why_not,
                                         const std::filesystem::path& fcv_executable) {
  try {
    return count_instructions(Scene::load(scene_file), variant, threads, why_not, fcv_executable);
  } catch (const std::exception& e) {  // a bad scene file
    if (why_not) *why_not = scene_file.string() + ": " + e.what();
    return std::nullopt;
  }
}

}  // namespace fcv
