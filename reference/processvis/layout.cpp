// The reference layout solver (thesis §7.3.2, TECHNIQUES.md §6; the model is in layout.h): small
// fixed steps in double, the repulsion of every pair (O(n^2) per step), the spring gain annealed
// with half-life anneal_half_life, until every box's step is below force_tolerance or
// max_iterations. Also the parameters' parsing and the metrics every solver and the peer share.
#include "reference/processvis/layout.h"

#include "core/error.h"
#include "core/parallel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

namespace fcv::processvis {

LayoutParams parse_layout_params(const JsonFields& layout) {
  constexpr double kMaxGapPx = 1e4;
  constexpr double kMinPositive = 1e-12;
  constexpr long kMaxIterationsCap = 100000000;
  layout.warn_unknown({"min_gap", "spring", "repulsion", "anneal", "anneal_half_life", "force_tolerance",
                       "max_iterations"});
  LayoutParams p;
  p.min_gap = layout.number("min_gap", p.min_gap, 0.0, kMaxGapPx);
  p.spring = layout.number("spring", p.spring, kMinPositive, 1.0);
  p.repulsion = layout.number("repulsion", p.repulsion, kMinPositive, 1.0);
  p.anneal = layout.boolean("anneal", p.anneal);
  p.anneal_half_life = layout.number("anneal_half_life", p.anneal_half_life, 1.0, 1e7);
  p.force_tolerance = layout.number("force_tolerance", p.force_tolerance, kMinPositive, 1e4);
  p.max_iterations = static_cast<int>(layout.integer("max_iterations", p.max_iterations, 1, kMaxIterationsCap));
  return p;
}

double total_overlap_area(const std::vector<Box>& boxes) {
  std::vector<std::size_t> order(boxes.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return boxes[a].x0 < boxes[b].x0; });
  double area = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Box& a = boxes[order[k]];
    for (std::size_t m = k + 1; m < order.size(); ++m) {
      const Box& b = boxes[order[m]];
      if (b.x0 >= a.x1) break;  // sorted by x0: no later box reaches a either
      const double w = std::min(a.x1, b.x1) - b.x0;
      const double h = std::min(a.y1, b.y1) - std::max(a.y0, b.y0);
      if (w > 0 && h > 0) area += w * h;
    }
  }
  return area;
}

void measure_layout(const LayoutProblem& problem, LayoutResult& result) {
  result.overlap_area = total_overlap_area(result.boxes);
  double sum = 0, max = 0;
  for (std::size_t i = 0; i < result.boxes.size() && i < problem.items.size(); ++i) {
    const auto c = result.boxes[i].centre();
    const double d = std::hypot(c[0] - problem.items[i].anchor_x, c[1] - problem.items[i].anchor_y);
    sum += d;
    max = std::max(max, d);
  }
  result.mean_displacement = result.boxes.empty() ? 0.0 : sum / static_cast<double>(result.boxes.size());
  result.max_displacement = max;
}

bool layout_feasible(const LayoutProblem& problem) {
  const double gap = problem.params.min_gap;
  double area = 0;
  for (const auto& item : problem.items) area += (item.width + gap) * (item.height + gap);
  return area <= problem.screen_width * problem.screen_height;
}

std::vector<LayoutBody> initial_bodies(const LayoutProblem& problem, const std::vector<Box>* warm_start) {
  std::map<std::string, std::size_t> warm_index;
  if (warm_start) {
    for (std::size_t k = 0; k < warm_start->size(); ++k) warm_index.emplace((*warm_start)[k].id, k);
  }
  std::vector<LayoutBody> bodies(problem.items.size());
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const LayoutItem& item = problem.items[i];
    LayoutBody& b = bodies[i];
    b.half_w = 0.5 * item.width;
    b.half_h = 0.5 * item.height;
    b.ax = item.anchor_x;
    b.ay = item.anchor_y;
    double x = item.anchor_x, y = item.anchor_y;
    if (auto it = warm_index.find(item.id); it != warm_index.end()) {
      const auto c = (*warm_start)[it->second].centre();
      x = c[0];
      y = c[1];
    }
    b.cx = clamp_centre(x, b.half_w, problem.screen_width);
    b.cy = clamp_centre(y, b.half_h, problem.screen_height);
  }
  return bodies;
}

std::vector<Box> bodies_to_boxes(const LayoutProblem& problem, const std::vector<LayoutBody>& bodies) {
  std::vector<Box> boxes(bodies.size());
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const LayoutBody& b = bodies[i];
    boxes[i] = {problem.items[i].id, b.cx - b.half_w, b.cy - b.half_h, b.cx + b.half_w, b.cy + b.half_h};
  }
  return boxes;
}

// Below this many boxes an iteration's O(n^2) pair tests take less time than starting the threads
// for it (measured: a 12-box scene ran 100x slower on 2 threads), so the loop stays on one.
constexpr std::size_t kReferenceParallelMinBoxes = 512;

LayoutResult layout_reference(const LayoutProblem& problem, const std::vector<Box>* warm_start, int threads) {
  const LayoutParams& params = problem.params;
  std::vector<LayoutBody> bodies = initial_bodies(problem, warm_start);
  std::vector<LayoutBody> next = bodies;
  std::vector<double> step_length(bodies.size(), 0.0);

  LayoutResult result;
  result.feasible = layout_feasible(problem);
  LeastOverlapState least(problem, result.feasible);
  const std::size_t n = bodies.size();
  const int loop_threads = n >= kReferenceParallelMinBoxes ? threads : 1;

  for (int it = 0; it < params.max_iterations; ++it) {
    const double gain = annealed_spring_gain(params, params.anneal_half_life, it);
    parallel_for(0, n, loop_threads, [&](std::size_t i) {
      LayoutPushes pushes;
      for (std::size_t j = 0; j < n; ++j) {
        if (j != i) pushes.add(repulsion_push(bodies[i], bodies[j], params.min_gap, i < j));
      }
      next[i] = bodies[i];
      step_body(bodies[i], pushes, gain, problem, next[i].cx, next[i].cy);
      step_length[i] = std::hypot(next[i].cx - bodies[i].cx, next[i].cy - bodies[i].cy);
    });
    std::swap(bodies, next);
    result.iterations = it + 1;
    result.final_step = n ? *std::max_element(step_length.begin(), step_length.end()) : 0.0;
    least.offer(bodies);
    if (result.final_step < params.force_tolerance) {
      result.converged = true;
      break;
    }
  }
  least.finish(bodies, result);
  return result;
}

void LeastOverlapState::offer(const std::vector<LayoutBody>& bodies) {
  if (feasible_) return;
  const double overlap = total_overlap_area(bodies_to_boxes(*problem_, bodies));
  if (overlap < best_overlap_) {
    best_overlap_ = overlap;
    best_ = bodies;
  }
}

void LeastOverlapState::finish(const std::vector<LayoutBody>& last, LayoutResult& result) const {
  result.boxes = bodies_to_boxes(*problem_, feasible_ || best_.empty() ? last : best_);
  measure_layout(*problem_, result);
}

}  // namespace fcv::processvis
