// Cases with a hard time limit (`fcv run --case-timeout S`, issue 14): each case of the suite runs
// in a child `fcv run ... --only-case I` in a process group of its own; a case that runs past
// the limit is killed (with any peer processes it started) and becomes one failed record per
// variant, "failure": "timeout"; a case whose process dies (a crash in a library) becomes
// "failure": "crash" with the signal. The run goes on with the next case either way, so one
// hanging or crashing case costs its own records, not the run.
#pragma once
#include <string>
#include <vector>

namespace fcv {

struct ChildOutcome {
  enum class Kind { Exited, TimedOut, Killed } kind = Kind::Exited;
  int exit_status = 0;  // Exited: the status; Killed: the signal
  double seconds = 0;   // wall time
  std::string describe(double timeout_s) const;  // "timed out after 30 s (--case-timeout)", "died of signal 11 (Segmentation fault)"
};

// Runs argv (argv[0] a path) with this process's stdin, stdout and stderr, in a new process
// group; after `timeout_s` seconds (0: no limit) kills the whole group. Throws std::runtime_error
// when the child cannot be started.
ChildOutcome run_child_with_timeout(const std::vector<std::string>& argv, double timeout_s);

}  // namespace fcv
