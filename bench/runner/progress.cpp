#include "bench/runner/progress.h"

#include <cstdio>

namespace fcv {

std::string format_duration(double seconds) {
  char buf[48];
  if (seconds < 60) std::snprintf(buf, sizeof buf, "%.1f s", seconds);
  else std::snprintf(buf, sizeof buf, "%d min %d s", int(seconds) / 60, int(seconds) % 60);
  return buf;
}

Progress::Progress(std::ostream* out, std::size_t total)
    : out_(out), total_(total), start_(std::chrono::steady_clock::now()) {}

void Progress::start_case(std::size_t index, const std::string& name, std::size_t variants) {
  if (!out_) return;
  *out_ << "fcv run: [" << index + 1 << "/" << total_ << "] " << name << " (" << variants
        << (variants == 1 ? " variant" : " variants") << ")\n";
  out_->flush();
}

void Progress::end_case(std::size_t index, const std::string& summary) {
  if (!out_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const std::size_t done = index + 1;
  const double eta = elapsed / double(done) * double(total_ - done);
  *out_ << "fcv run: [" << done << "/" << total_ << "] " << summary << "; elapsed " << format_duration(elapsed)
        << ", ETA " << format_duration(eta) << "\n";
  out_->flush();
}

}  // namespace fcv
