#include "bench/runner/peer_process.h"

#include "bench/runner/timing.h"
#include "core/error.h"
#include "core/files.h"
#include "core/image.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <mutex>
#include <random>
#include <sstream>

extern char** environ;

namespace fcv {

bool have_display() {
  const char* child = std::getenv(kPeerChildEnv);
  const char* display = std::getenv("DISPLAY");
  return (child && *child) || (display && *display);
}

std::vector<std::string> xvfb_prefix() { return {"xvfb-run", "-a", "-s", "-screen 0 1280x1024x24"}; }

// The fcv executable the child runs: this one, or $FCV_PEER_EXE (test programs that are not fcv).
std::string fcv_executable() {
  if (const char* exe = std::getenv("FCV_PEER_EXE"); exe && *exe) return exe;
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("peer: cannot find the fcv executable (/proc/self/exe)");
  return p.string();
}

PeerProcess::PeerProcess(const std::vector<std::string>& argv) {
  int in_pipe[2], out_pipe[2];  // [0] read end, [1] write end
  if (pipe2(in_pipe, O_CLOEXEC) != 0) throw std::runtime_error("peer: pipe failed");
  if (pipe2(out_pipe, O_CLOEXEC) != 0) {
    close(in_pipe[0]);
    close(in_pipe[1]);
    throw std::runtime_error("peer: pipe failed");
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in_pipe[0], 0);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int rc = posix_spawnp(&pid_, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(in_pipe[0]);
  close(out_pipe[1]);
  if (rc != 0) {
    close(in_pipe[1]);
    close(out_pipe[0]);
    throw std::runtime_error("peer: cannot start " + argv[0] + ": " + std::strerror(rc));
  }
  to_child_ = fdopen(in_pipe[1], "w");
  from_child_ = fdopen(out_pipe[0], "r");
}

PeerProcess::~PeerProcess() {
  if (to_child_) {
    std::fputs("quit\n", to_child_);
    std::fclose(to_child_);
  }
  if (from_child_) std::fclose(from_child_);
  if (pid_ > 0) {
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
}

void PeerProcess::send(const std::string& line) {
  if (std::fputs((line + "\n").c_str(), to_child_) < 0 || std::fflush(to_child_) != 0)
    throw std::runtime_error("peer: the child process has gone");
}

std::string PeerProcess::expect(const std::string& word) {
  const std::string prefix = "fcv-peer ";
  std::string line;
  char buf[4096];
  while (true) {
    line.clear();
    while (std::fgets(buf, sizeof buf, from_child_)) {
      line += buf;
      if (!line.empty() && line.back() == '\n') break;
    }
    if (line.empty()) throw std::runtime_error("peer: the child process ended without answering (see its messages above)");
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
    if (line.rfind(prefix, 0) != 0) continue;
    const std::string rest = line.substr(prefix.size());
    const std::string got = rest.substr(0, rest.find(' '));
    const std::string args = rest.size() > got.size() ? rest.substr(got.size() + 1) : "";
    if (got == "input-error") throw InputError(args);  // the child rejected the scene: bad input, not a failure
    if (got == "error") throw std::runtime_error(args);
    if (got != word) throw std::runtime_error("peer: expected '" + word + "', the child said '" + rest + "'");
    return args;
  }
}

namespace {

std::string temp_file(const std::string& stem, const std::string& ext) {
  static std::mt19937_64 rng(std::random_device{}() ^ std::uint64_t(::getpid()));
  return (std::filesystem::temp_directory_path() / (stem + "-" + std::to_string(::getpid()) + "-" +
                                                     std::to_string(rng() % 1000000000ULL) + ext)).string();
}


void say_once_running_under_xvfb() {
  static std::once_flag once;
  std::call_once(once, [] {
    std::cerr << "fcv: no DISPLAY: running the VTK peers in a child process under xvfb-run "
                 "-a -s \"-screen 0 1280x1024x24\"\n";
  });
}

}  // namespace

OutOfProcessVariant::OutOfProcessVariant(std::string technique, std::string name, bool use_xvfb)
    : technique_(std::move(technique)), name_(std::move(name)), use_xvfb_(use_xvfb) {}

OutOfProcessVariant::~OutOfProcessVariant() {
  child_.reset();
  std::error_code ec;
  if (!scene_json_file_.empty()) std::filesystem::remove(scene_json_file_, ec);
  if (!frame_file_.empty()) std::filesystem::remove(frame_file_, ec);
}

void OutOfProcessVariant::prepare(const Scene& scene, const RenderSettings& settings) {
  scene_json_file_ = temp_file("fcv-peer-scene", ".json");
  frame_file_ = temp_file("fcv-peer-frame", ".exr");
  write_text_atomically(scene_json_file_, scene.json.dump());
  std::vector<std::string> argv;
  if (use_xvfb_) {
    say_once_running_under_xvfb();
    argv = xvfb_prefix();
  }
  for (const std::string& a : {fcv_executable(), std::string("peer-render"), std::string("--technique"), technique_,
                               std::string("--variant"), name_, std::string("--scene-json"), scene_json_file_,
                               std::string("--scene-file"), scene.file.string(), std::string("--threads"),
                               std::to_string(settings.threads)})
    argv.push_back(a);
  child_ = std::make_unique<PeerProcess>(argv);
  model_bytes_ = std::stoull(child_->expect("ready"));
}

RenderOutput OutOfProcessVariant::render() {
  child_->send(have_image_ ? "frame -" : "frame " + frame_file_);
  const std::string answer = child_->expect("frame");
  RenderOutput out;
  const auto space = answer.find(' ');
  if (space != std::string::npos) {
    const auto counters = nlohmann::json::parse(answer.substr(space + 1), nullptr, false);
    if (counters.is_object())
      for (auto it = counters.begin(); it != counters.end(); ++it)
        if (it.value().is_number()) out.counters[it.key()] = it.value().get<double>();
  }
  if (!have_image_) {
    first_image_ = read_image(frame_file_);
    have_image_ = true;
  }
  out.image = first_image_;
  return out;
}

int serve_variant(Variant& variant, const Scene& scene, const RenderSettings& settings, std::istream& in, std::ostream& out) {
  auto one_line = [](std::string s) {
    for (char& c : s)
      if (c == '\n' || c == '\r') c = ' ';
    return s;
  };
  try {
    variant.prepare(scene, settings);
    out << "fcv-peer ready " << variant.model_bytes() << std::endl;
    for (std::string line; std::getline(in, line);) {
      if (line == "quit") break;
      if (line.rfind("frame ", 0) != 0) throw std::runtime_error("peer-render: unknown request '" + line + "'");
      RenderOutput frame;
      const double ms = time_frame(variant, frame);
      const std::string file = line.substr(6);
      if (file != "-") write_image(frame.image, file);
      out << "fcv-peer frame " << ms << " " << nlohmann::json(frame.counters).dump() << std::endl;
    }
    return 0;
  } catch (const InputError& e) {
    out << "fcv-peer input-error " << one_line(e.what()) << std::endl;
    return 2;
  } catch (const std::exception& e) {
    out << "fcv-peer error " << one_line(e.what()) << std::endl;
    return 3;
  }
}

}  // namespace fcv
