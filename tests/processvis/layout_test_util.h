// Hand-built and random layout problems for the layout tests (reference, fast solvers, peer).
#pragma once
#include "reference/processvis/layout.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace fcv::test {

struct ItemSpec {
  std::string id;
  double x, y, w, h;
};

inline processvis::LayoutProblem make_problem(double width, double height, const std::vector<ItemSpec>& items) {
  processvis::LayoutProblem p;
  p.screen_width = width;
  p.screen_height = height;
  for (const auto& s : items) p.items.push_back({s.id, s.x, s.y, s.w, s.h});
  return p;
}

// `n` boxes with sides uniform in [min_side, max_side] and anchors uniform on the screen (a fresh
// case per seed).
inline processvis::LayoutProblem random_problem(unsigned seed, int n, double width, double height, double min_side,
                                                double max_side) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> side(min_side, max_side), ux(0, width), uy(0, height);
  processvis::LayoutProblem p;
  p.screen_width = width;
  p.screen_height = height;
  for (int i = 0; i < n; ++i) {
    const double w = side(rng), h = side(rng);
    p.items.push_back({"i" + std::to_string(i), ux(rng), uy(rng), w, h});
  }
  return p;
}

// The boxes at their anchors (clamped to the screen), before any step.
inline std::vector<Box> anchor_boxes(const processvis::LayoutProblem& p) {
  return processvis::bodies_to_boxes(p, processvis::initial_bodies(p, nullptr));
}

// The largest step of one more reference step from `boxes` at step `iteration` (the residual force).
inline double max_step_from(const processvis::LayoutProblem& p, const std::vector<Box>& boxes, int iteration) {
  const auto bodies = processvis::initial_bodies(p, &boxes);
  const double gain = processvis::annealed_spring_gain(p.params, p.params.anneal_half_life, iteration);
  double worst = 0;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    processvis::LayoutPushes pushes;
    for (std::size_t j = 0; j < bodies.size(); ++j) {
      if (j != i) pushes.add(processvis::repulsion_push(bodies[i], bodies[j], p.params.min_gap, i < j));
    }
    double nx = 0, ny = 0;
    processvis::step_body(bodies[i], pushes, gain, p, nx, ny);
    worst = std::max(worst, std::hypot(nx - bodies[i].cx, ny - bodies[i].cy));
  }
  return worst;
}

}  // namespace fcv::test
