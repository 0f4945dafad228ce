#include "bench/runner/isolated_case.h"

#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

namespace fcv {
namespace {

// How often the parent looks whether the child is done.
constexpr auto kPollInterval = std::chrono::milliseconds(20);

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

}  // namespace

std::string ChildOutcome::describe(double timeout_s) const {
  switch (kind) {
    case Kind::TimedOut: return "timed out after " + seconds_text(timeout_s) + " s (--case-timeout); the case's processes were killed";
    case Kind::Killed: return "the case's process died of signal " + std::to_string(exit_status) + " (" + strsignal(exit_status) + ")";
    case Kind::Exited: break;
  }
  return "the case's process exited with status " + std::to_string(exit_status);
}

ChildOutcome run_child_with_timeout(const std::vector<std::string>& argv, double timeout_s) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fcv run: cannot start a case process: ") + std::strerror(errno));
  if (pid == 0) {
    setpgid(0, 0);  // its own group, so that a timeout also ends the peers it starts
    execv(args[0], args.data());
    _exit(127);
  }
  setpgid(pid, pid);  // also from the parent: no race with the kill below
  ChildOutcome out;
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  for (;;) {
    int status = 0;
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) {
      out.seconds = elapsed();
      if (WIFSIGNALED(status)) out.kind = ChildOutcome::Kind::Killed, out.exit_status = WTERMSIG(status);
      else out.exit_status = WEXITSTATUS(status);
      kill(-pid, SIGKILL);  // whatever the case left running in its group
      return out;
    }
    if (r < 0 && errno != EINTR) throw std::runtime_error(std::string("fcv run: waiting for a case process: ") + std::strerror(errno));
    if (timeout_s > 0 && elapsed() > timeout_s) {
      kill(-pid, SIGKILL);
      waitpid(pid, &status, 0);
      out.kind = ChildOutcome::Kind::TimedOut;
      out.seconds = elapsed();
      return out;
    }
    std::this_thread::sleep_for(kPollInterval);
  }
}

}  // namespace fcv
