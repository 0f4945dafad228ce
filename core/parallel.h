// Threading with deterministic results: work is split into fixed chunks whose results do
// not depend on which thread ran them (no reductions across chunks in float order).
#pragma once
#include <cstddef>
#include <functional>

namespace fcv {

// Number of worker threads for `requested` (0 = all cores).
int resolve_threads(int requested);

// Calls body(i) for i in [begin, end) on up to `threads` threads (0 = all cores). Each index
// is processed exactly once; body must write only to storage owned by index i.
void parallel_for(std::size_t begin, std::size_t end, int threads, const std::function<void(std::size_t)>& body);

}  // namespace fcv
