// Progress of a suite run on stderr: "[3/12] neghip-64: 4 variants ... elapsed 2.1 s, ETA 6 s".
#pragma once
#include <chrono>
#include <ostream>
#include <string>

namespace fcv {

class Progress {
 public:
  Progress(std::ostream* out, std::size_t total);  // out null = silent
  void start_case(std::size_t index, const std::string& name, std::size_t variants);
  void end_case(std::size_t index, const std::string& summary);

 private:
  std::ostream* out_;
  std::size_t total_;
  std::chrono::steady_clock::time_point start_;
};

// "2.1 s", "3 min 5 s".
std::string format_duration(double seconds);

}  // namespace fcv
