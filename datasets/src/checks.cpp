// Checks shared by the readers.
#include "core/error.h"
#include "datasets/readers.h"

#include <cmath>
#include <unistd.h>

namespace fcv {

void check_finite_samples(const std::vector<float>& values, const std::array<int, 3>& dims, const std::string& where) {
  std::size_t bad = 0, first = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i]) && bad++ == 0) first = i;
  }
  if (bad == 0) return;
  const std::size_t nx = std::size_t(std::max(dims[0], 1)), ny = std::size_t(std::max(dims[1], 1));
  const std::size_t i = first % nx, j = (first / nx) % ny, k = first / (nx * ny);
  fail_input(where, std::to_string(bad) + " of " + std::to_string(values.size()) + " samples are NaN or Inf; the first is " +
                        (std::isnan(values[first]) ? "NaN" : "Inf") + " at voxel index " + std::to_string(first) + " (i, j, k) = (" +
                        std::to_string(i) + ", " + std::to_string(j) + ", " + std::to_string(k) + ")");
}

std::uint64_t physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return std::uint64_t(1) << 40;  // unknown: 1 TiB
  return std::uint64_t(pages) * std::uint64_t(page);
}

}  // namespace fcv
