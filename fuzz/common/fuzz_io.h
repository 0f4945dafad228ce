// Shared by the fuzz targets (fuzz/README.md): fcv's readers take paths, so each input is written
// to files in a per-process scratch folder (/dev/shm when there is one) and the reader is called
// on them. The contract of every target: the reader returns a valid object or throws
// fcv::InputError; any other exception aborts (libFuzzer reports it as a crash), as do sanitizer
// reports, leaks, hangs (-timeout) and oversized allocations (-malloc_limit_mb).
#pragma once
#include "core/error.h"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <string_view>
#include <system_error>
#include <typeinfo>
#include <unistd.h>
#include <utility>

namespace fcv::fuzz {

// The scratch folder of this process, created on first use and removed at exit.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    std::error_code ec;
    const std::filesystem::path root = std::filesystem::is_directory("/dev/shm", ec) ? "/dev/shm" : std::filesystem::temp_directory_path();
    std::filesystem::path d = root / ("fcv-fuzz-" + std::to_string(::getpid()));
    std::filesystem::remove_all(d, ec);
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code e;
      std::filesystem::remove_all(scratch_dir(), e);
    });
    return d;
  }();
  return dir;
}

// Writes `bytes` to scratch_dir()/name (replacing it) and returns the path.
inline std::filesystem::path write_input(const std::string& name, std::string_view bytes) {
  const std::filesystem::path p = scratch_dir() / name;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  out.close();
  if (!out) std::abort();  // the scratch folder itself failed: not the reader's fault, but no result either
  return p;
}

// Removes every file of the scratch folder (between inputs, so that no input sees another's files).
inline void clear_scratch() {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(scratch_dir(), ec)) std::filesystem::remove_all(e.path(), ec);
}

// The part separator of multi-file inputs (a detached header and its data file): the input is
// split at the first occurrence (fuzz/README.md lists each target's layout).
inline constexpr std::string_view kSplit = "\n--fcv-fuzz-next-file--\n";

inline std::pair<std::string_view, std::string_view> split_input(std::string_view in, bool& found) {
  const auto p = in.find(kSplit);
  found = p != std::string_view::npos;
  if (!found) return {in, {}};
  return {in.substr(0, p), in.substr(p + kSplit.size())};
}

// Runs `f` under the contract: InputError is a clean rejection; anything else aborts with its type and message.
template <typename F>
int run_contract(F&& f) {
  try {
    f();
  } catch (const fcv::InputError& e) {
    // the one allowed failure; FCV_FUZZ_VERBOSE=1 prints it (to see why an input is rejected)
    static const bool verbose = std::getenv("FCV_FUZZ_VERBOSE") != nullptr;
    if (verbose) std::fprintf(stderr, "fcv-fuzz: InputError: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fcv-fuzz: contract violation: uncaught %s: %s\n", typeid(e).name(), e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fcv-fuzz: contract violation: uncaught non-std exception\n");
    std::abort();
  }
  return 0;
}

}  // namespace fcv::fuzz

// fcv's warnings ("unknown field, ignored") and VTK's output window write to std::cerr; with
// millions of inputs that is only noise, so std::cerr is silenced. libFuzzer's, the sanitizers'
// and run_contract's reports use stderr directly and still show.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  static std::ofstream null_stream("/dev/null");
  std::cerr.rdbuf(null_stream.rdbuf());
  return 0;
}
