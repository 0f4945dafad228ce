// File helpers: atomic output (nothing half-written), where fcv's own files live.
#pragma once
#include <filesystem>
#include <functional>
#include <string>

namespace fcv {

// Runs write(tmp) with a temporary path beside `target` (same extension), then renames it onto
// target. If write throws, the temporary is removed and the exception propagates.
void write_atomically(const std::filesystem::path& target, const std::function<void(const std::filesystem::path&)>& write);
void write_text_atomically(const std::filesystem::path& target, const std::string& text);

// The project's root (bundled datasets/, bench/suites/, reports/): $FCV_ROOT, else the
// source tree the binary was built from.
std::filesystem::path fcv_root();

// Reads a whole file; InputError naming the file if it cannot be read.
std::string read_text_file(const std::filesystem::path& path);

// "1.5 MiB"
std::string human_bytes(double bytes);

}  // namespace fcv
