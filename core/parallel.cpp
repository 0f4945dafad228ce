#include "core/parallel.h"

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace fcv {

int resolve_threads(int requested) {
  const int all = tbb::info::default_concurrency();
  return requested <= 0 ? all : requested;
}

void parallel_for(std::size_t begin, std::size_t end, int threads, const std::function<void(std::size_t)>& body) {
  if (end <= begin) return;
  const int n = resolve_threads(threads);
  if (n == 1 || end - begin == 1) {
    for (std::size_t i = begin; i < end; ++i) body(i);
    return;
  }
  tbb::task_arena arena(n);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(begin, end, 1), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i < r.end(); ++i) body(i);
    });
  });
}

}  // namespace fcv
