// The fast spring layout of spring_hash_solver.h: neighbour lists from a uniform grid, adaptive
// annealing levels, warm start. The step itself (repulsion_push, step_body, clamp) is the
// reference's, from reference/processvis/layout.h.
#include "accelerated/processvis/spring_hash_solver.h"

#include "core/parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace fcv::processvis {
namespace spring_hash_detail {

constexpr double kGainHalving = 0.5;     // each annealing level halves the spring gain
constexpr long kMaxGridCells = 1 << 20;  // tiny boxes on a huge screen: coarser cells, same lists

constexpr double kMinSkinPx = 0.5;       // boxes of a pixel or less: still a skin worth the rebuilds it saves

inline double square(double v) { return v * v; }

// For every box, the boxes that can come within the contact range (min_gap) before either has
// moved by half the skin: compressed rows (offsets into indices), with the centres at the build.
struct NeighbourLists {
  std::vector<std::uint32_t> offsets, indices;
  std::vector<double> built_x, built_y;
};

// Runs body(i) for every box, on the solver's arena when it has one (each i written by one thread).
class BoxLoop {
 public:
  BoxLoop(std::size_t n, int threads, std::size_t parallel_min) : n_(n) {
    const int resolved = resolve_threads(threads);
    if (resolved > 1 && n >= parallel_min) arena_.emplace(resolved);
  }
  template <class Body>
  void run(const Body& body) {
    if (!arena_) {
      for (std::size_t i = 0; i < n_; ++i) body(i);
      return;
    }
    arena_->execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n_), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) body(i);
      });
    });
  }

 private:
  std::size_t n_;
  std::optional<tbb::task_arena> arena_;
};

void build_neighbour_lists(const LayoutProblem& problem, const std::vector<LayoutBody>& bodies, double skin,
                           BoxLoop& loop, NeighbourLists& lists) {
  const std::size_t n = bodies.size();
  const double gap = problem.params.min_gap;
  double max_half_w = 0, max_half_h = 0;
  for (const auto& b : bodies) {
    max_half_w = std::max(max_half_w, b.half_w);
    max_half_h = std::max(max_half_h, b.half_h);
  }
  // Cells at least as wide as the largest contact range plus the skin: touching boxes lie in
  // neighbouring cells.
  const double reach_x = 2 * max_half_w + gap + skin, reach_y = 2 * max_half_h + gap + skin;
  long nx = std::max(1L, static_cast<long>(problem.screen_width / reach_x));
  long ny = std::max(1L, static_cast<long>(problem.screen_height / reach_y));
  while (nx * ny > kMaxGridCells) {
    nx = std::max(1L, nx / 2);
    ny = std::max(1L, ny / 2);
  }
  const double cell_w = problem.screen_width / double(nx), cell_h = problem.screen_height / double(ny);
  auto cell_of = [&](double v, double size, long count) {
    return std::clamp(static_cast<long>(std::floor(v / size)), 0L, count - 1);
  };
  // Counting sort of the boxes into cells, by index within a cell.
  std::vector<long> cell(n);
  std::vector<std::uint32_t> cell_start(static_cast<std::size_t>(nx * ny) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell[i] = cell_of(bodies[i].cy, cell_h, ny) * nx + cell_of(bodies[i].cx, cell_w, nx);
    ++cell_start[static_cast<std::size_t>(cell[i]) + 1];
  }
  for (std::size_t c = 1; c < cell_start.size(); ++c) cell_start[c] += cell_start[c - 1];
  std::vector<std::uint32_t> cell_boxes(n);
  {
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_boxes[fill[static_cast<std::size_t>(cell[i])]++] = static_cast<std::uint32_t>(i);
  }
  // Two passes over the 3x3 cells around each box: count, then fill at the prefix offsets.
  auto scan = [&](std::size_t i, auto&& take) {
    const LayoutBody& a = bodies[i];
    const long cx = cell[i] % nx, cy = cell[i] / nx;
    for (long y = std::max(0L, cy - 1); y <= std::min(ny - 1, cy + 1); ++y) {
      for (long x = std::max(0L, cx - 1); x <= std::min(nx - 1, cx + 1); ++x) {
        const std::size_t c = static_cast<std::size_t>(y * nx + x);
        for (std::uint32_t k = cell_start[c]; k < cell_start[c + 1]; ++k) {
          const std::uint32_t j = cell_boxes[k];
          if (j == i) continue;
          const LayoutBody& b = bodies[j];
          if (std::abs(a.cx - b.cx) < a.half_w + b.half_w + gap + skin &&
              std::abs(a.cy - b.cy) < a.half_h + b.half_h + gap + skin)
            take(j);
        }
      }
    }
  };
  std::vector<std::uint32_t> counts(n, 0);
  loop.run([&](std::size_t i) { scan(i, [&](std::uint32_t) { ++counts[i]; }); });
  lists.offsets.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) lists.offsets[i + 1] = lists.offsets[i] + counts[i];
  lists.indices.resize(lists.offsets[n]);
  loop.run([&](std::size_t i) {
    std::uint32_t at = lists.offsets[i];
    scan(i, [&](std::uint32_t j) { lists.indices[at++] = j; });
  });
  lists.built_x.resize(n);
  lists.built_y.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    lists.built_x[i] = bodies[i].cx;
    lists.built_y[i] = bodies[i].cy;
  }
}

}  // namespace spring_hash_detail

LayoutResult layout_spring_hash(const LayoutProblem& problem, const std::vector<Box>* warm_start, int threads,
                                SpringHashStats* stats, const SpringHashOptions& options) {
  using namespace spring_hash_detail;
  const LayoutParams& params = problem.params;
  const std::size_t n = problem.items.size();
  std::vector<LayoutBody> bodies = initial_bodies(problem, warm_start);
  std::vector<LayoutBody> next = bodies;
  std::vector<double> step_length(n, 0.0), drift(n, 0.0), halving_shift(n, 0.0), penetration(n, 0.0);
  std::vector<unsigned char> touched(n, 0);  // has been in contact in this solve

  LayoutResult result;
  result.feasible = layout_feasible(problem);
  SpringHashStats local;
  SpringHashStats& st = stats ? *stats : local;
  st = {};
  BoxLoop loop(n, threads, options.parallel_min_boxes);
  NeighbourLists lists;
  bool rebuild = true;
  double largest_reach = 0;  // the largest box's contact range: 2 * max half size + min_gap
  for (const auto& b : bodies) largest_reach = std::max(largest_reach, 2 * std::max(b.half_w, b.half_h) + params.min_gap);
  const double skin = std::max(options.skin_fraction * largest_reach, kMinSkinPx);

  LeastOverlapState least(problem, result.feasible);
  auto keep_if_best = [&] { least.offer(bodies); };

  double gain = params.spring * (warm_start && params.anneal ? options.warm_gain_fraction : 1.0);
  double level_first_step = -1;
  int level_iterations = 0;
  auto next_level = [&] {
    keep_if_best();
    gain *= kGainHalving;
    ++st.levels;
    level_first_step = -1;
    level_iterations = 0;
  };

  for (int it = 0; it < params.max_iterations; ++it) {
    if (rebuild) {
      build_neighbour_lists(problem, bodies, skin, loop, lists);
      ++st.neighbour_builds;
    }
    loop.run([&](std::size_t i) {
      LayoutPushes pushes;
      for (std::uint32_t k = lists.offsets[i]; k < lists.offsets[i + 1]; ++k) {
        const std::uint32_t j = lists.indices[k];
        pushes.add(repulsion_push(bodies[i], bodies[j], params.min_gap, i < j));
      }
      const int contacts = pushes.contacts;
      penetration[i] = pushes.deepest();
      if (contacts > 0) touched[i] = 1;
      const double box_gain = touched[i] ? gain : params.spring;
      next[i] = bodies[i];
      step_body(bodies[i], pushes, box_gain, problem, next[i].cx, next[i].cy);
      // Squared lengths (the maxima below take the root once).
      step_length[i] = square(next[i].cx - bodies[i].cx) + square(next[i].cy - bodies[i].cy);
      drift[i] = square(next[i].cx - lists.built_x[i]) + square(next[i].cy - lists.built_y[i]);
      halving_shift[i] = contacts > 0 ? square(kGainHalving * gain) * (square(bodies[i].ax - next[i].cx) + square(bodies[i].ay - next[i].cy)) : 0.0;
    });
    st.pair_tests += static_cast<std::int64_t>(lists.indices.size());
    std::swap(bodies, next);
    result.iterations = it + 1;
    const double max_step = n ? std::sqrt(*std::max_element(step_length.begin(), step_length.end())) : 0.0;
    result.final_step = max_step;
    rebuild = n && std::sqrt(*std::max_element(drift.begin(), drift.end())) > 0.5 * skin;
    ++level_iterations;
    if (level_first_step < 0) level_first_step = max_step;

    const bool level_settled = max_step <= options.level_settle * level_first_step;
    const double deepest = n ? *std::max_element(penetration.begin(), penetration.end()) : 0.0;
    const double shift = n ? std::sqrt(*std::max_element(halving_shift.begin(), halving_shift.end())) : 0.0;
    const bool frozen = shift < params.force_tolerance;  // further annealing moves no box by the tolerance
    // Penetration after this step: at most the deepest before it plus two boxes' steps.
    if (params.anneal && frozen && params.min_gap > 0 &&
        deepest + 2 * max_step <= options.frozen_penetration * params.min_gap) {
      result.converged = true;  // the fast solver's own stop: springs frozen, every pair well clear
      st.stopped_clear = true;
      break;
    }
    if (max_step < params.force_tolerance) {
      if (!params.anneal || frozen) {
        result.converged = true;
        break;
      }
      next_level();
    } else if (params.anneal && (level_settled || level_iterations >= options.level_max_iterations)) {
      next_level();
    }
  }
  keep_if_best();
  least.finish(bodies, result);
  return result;
}

}  // namespace fcv::processvis
