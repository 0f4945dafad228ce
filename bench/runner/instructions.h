// Instruction counts of one frame: deterministic work, independent of the machine's load
// (bench/README.md "Comparing runs"), for the cases that ask for them ("count_instructions").
//
// perf_event_open is not available on the VMs fcv runs on (`perf stat -e instructions true`
// says "<not supported>"), so the count comes from valgrind's callgrind, which counts every
// instruction executed ("Ir") in software. count_instructions() runs the variant in a child
//   env FCV_COUNT_INSTRUCTIONS=2 valgrind --tool=callgrind --instr-atstart=no
//       --callgrind-out-file=OUT fcv peer-render --technique T --variant V
//       --scene-json SCENE.json --scene-file ORIGINAL.json --threads N      (one command line)
// (the peer protocol of peer_process.h), asks it for two frames and reads the total from OUT.
// Instrumentation starts switched off, so loading and prepare() are not counted; time_frame()
// (timing.cpp) brackets each render() with a CountedFrame, which switches it on for the frame
// whose number the environment variable gives: the second, a steady frame like the timed ones.
// Callgrind's instrumentation state is global, so the frame's work in every thread counts.
//
// Reproducible with threads = 1 to a few hundred instructions (a 32x32 shear-warp frame of a
// 16^3 phantom: 215,089 or 215,384 in repeated runs; callgrind switches instrumentation on at
// its next dispatch). With more threads, worker threads that spin while they wait add a
// varying number of instructions. Either way far below a 10% work threshold.
// The count depends on the build (compiler, -march): compare counts of one machine only.
// A variant that renders in another process (the VTK peers without $DISPLAY) counts only the
// fcv side. Under callgrind a frame runs ~50x slower than natively.
#pragma once
#include "core/scene.h"

#include <filesystem>
#include <optional>
#include <string>

namespace fcv {

// Instructions executed by one steady frame of `variant` on `scene` (json and the file that
// anchors its relative paths), rendered with `threads` worker threads (0 = all cores). nullopt
// with the reason in *why_not when it cannot be measured (valgrind not installed, the build has
// no <valgrind/callgrind.h>, the variant failed, callgrind wrote no total). `fcv_executable`:
// the fcv program to run as the child; empty = this process's executable (/proc/self/exe).
std::optional<double> count_instructions(const Scene& scene, const std::string& variant, int threads,
                                         std::string* why_not, const std::filesystem::path& fcv_executable = {});
// The same for a scene file.
std::optional<double> count_instructions(const std::filesystem::path& scene_file, const std::string& variant,
                                         int threads, std::string* why_not,
                                         const std::filesystem::path& fcv_executable = {});

// Environment variable that selects the frame to count (1 = the first render() of the process).
constexpr const char* kCountInstructionsEnv = "FCV_COUNT_INSTRUCTIONS";

// Brackets one render() call (timing.cpp). Does nothing unless kCountInstructionsEnv names
// this frame's number; then it switches callgrind's instrumentation on for its lifetime (a
// no-op outside valgrind).
class CountedFrame {
 public:
  CountedFrame();
  ~CountedFrame();
  CountedFrame(const CountedFrame&) = delete;
  CountedFrame& operator=(const CountedFrame&) = delete;

 private:
  bool active_ = false;
};

// The total instruction count ("summary:" or "totals:" line, first event) of a callgrind
// output file's text; nullopt when it has none.
std::optional<double> callgrind_total(const std::string& callgrind_out_text);

}  // namespace fcv
