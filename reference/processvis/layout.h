// Collision-free placement of instruments near their 3D anchors' projections (thesis ch. 7,
// TECHNIQUES.md §6): springs pull each instrument's box towards its anchor, boxes closer than a
// minimum gap repel, and the stiffness is annealed so that the system settles. The reference
// integrates the forces with small fixed steps in double until they vanish; fast solvers live in
// accelerated/processvis.
//
// The spring model (thesis §7.3.2), one step for every box i with centre c_i and anchor a_i:
//   c_i <- clamp_to_screen(c_i + g(t) (a_i - c_i) + repulsion * combine_j push(i, j))
// - the spring: a force proportional to the distance to the anchor; g(t) is its gain per step
//   (the fraction of the distance a free box moves in one step);
// - the repulsion: between every pair of boxes closer than min_gap (the boxes grown by min_gap/2
//   on every side overlap), along the axis of least penetration, proportional to the penetration:
//   each box of the pair takes half of it (push(i, j)); a box in several contacts moves by the
//   deepest push towards each side, those of opposite sides cancelling (LayoutPushes: the step
//   cannot overshoot however many boxes press on it, and the order of the pairs does not matter);
// - the annealing: g(t) = spring * 2^(-t / anneal_half_life). The thesis anneals "the stiffness
//   of springs [that] successively increases ... to avoid oscillations between two stable
//   solutions": here it is the layout that stiffens, each step moving a box less along its spring.
//   Without annealing (g = spring = 1, repulsion = 1) two boxes on one anchor jump between
//   "collapsed" and "separated" for ever; with it the jump shrinks by g each step. As g -> 0 the
//   equilibrium's remaining penetration (g * the spring pressure / repulsion) vanishes, so the
//   layout tends to the least-displacement layout with every pair at least min_gap apart (a
//   penalty continuation), and converges (every box's step below force_tolerance) only once the
//   penetration is small: about force_tolerance / ln(2) * anneal_half_life.
// The "force" on a box is its step (px per step): the net of spring and repulsion, zero at
// equilibrium.
#pragma once
#include "core/geometry.h"
#include "core/json_fields.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace fcv::processvis {

struct LayoutItem {
  std::string id;
  double anchor_x = 0, anchor_y = 0;  // the anchor's projection on the screen, in pixels
  double width = 0, height = 0;       // the instrument's box at its current level of detail
};

// Parameters of the spring system (scene field "layout"; parse_layout_params).
struct LayoutParams {
  double min_gap = 4;                // px between boxes below which they repel
  double spring = 1.0;               // anchor spring gain per step (before annealing), in (0, 1]
  double repulsion = 1.0;            // overlap repulsion: fraction of the penetration resolved per step, in (0, 1]
  bool anneal = true;                // anneal the spring stiffness (thesis §7): off shows the oscillation
  double anneal_half_life = 200;     // steps over which the annealed spring gain halves (reference)
  double force_tolerance = 1e-3;     // px per step: the reference stops when every force is below it
  int max_iterations = 20000;
};

struct LayoutProblem {
  double screen_width = 1920, screen_height = 1080;
  std::vector<LayoutItem> items;
  LayoutParams params;
};

struct LayoutResult {
  std::vector<Box> boxes;          // one per item, same ids, in item order
  int iterations = 0;
  bool converged = false;          // forces below the tolerance
  bool feasible = true;            // false when the boxes' total area (with gaps) exceeds the screen's
  double overlap_area = 0;         // total pairwise overlap area, px^2
  double mean_displacement = 0;    // box centre to anchor, px
  double max_displacement = 0;
  double final_step = 0;           // the largest box step of the last iteration, px (the residual force;
                                   // the oscillation amplitude of a layout that does not settle)
};

// Reads the "layout" object (fields as LayoutParams; InputError naming the file and field).
LayoutParams parse_layout_params(const JsonFields& layout);

// The reference solver (see the file comment); `warm_start` (same ids) starts from a previous
// frame's boxes instead of the anchors. Boxes are computed by up to `threads` threads (0 = all);
// the result does not depend on it. Infeasible problems (total area with gaps above the screen's)
// run until the iteration cap (or until nothing moves) and return the least-overlap state seen.
LayoutResult layout_reference(const LayoutProblem& problem, const std::vector<Box>* warm_start = nullptr,
                              int threads = 1);

// Metrics shared by every solver and the peer.
double total_overlap_area(const std::vector<Box>& boxes);  // sort-and-sweep, O(n log n + overlapping pairs)
void measure_layout(const LayoutProblem& problem, LayoutResult& result);  // fills overlap and displacement

// Whether the boxes with their gaps fit the screen by area: sum (w + gap)(h + gap) <= W H.
bool layout_feasible(const LayoutProblem& problem);

// ---- The pieces of one step, shared by the reference and the fast solvers ----

// A box during the iteration: centre, half sizes, anchor.
struct LayoutBody {
  double cx = 0, cy = 0;
  double half_w = 0, half_h = 0;
  double ax = 0, ay = 0;
};

// Bodies at the anchors (or at `warm_start`'s centres, matched by id), clamped to the screen.
std::vector<LayoutBody> initial_bodies(const LayoutProblem& problem, const std::vector<Box>* warm_start);
// The result's boxes (item order, ids) from the bodies.
std::vector<Box> bodies_to_boxes(const LayoutProblem& problem, const std::vector<LayoutBody>& bodies);

// What every solver returns for an infeasible problem: the least-overlap state it passed through,
// not its last one. offer() a state after each step (nothing is kept for a feasible problem);
// finish() writes the boxes (the last state when feasible or nothing was offered, else the best)
// and measure_layout's metrics into the result.
class LeastOverlapState {
 public:
  LeastOverlapState(const LayoutProblem& problem, bool feasible) : problem_(&problem), feasible_(feasible) {}
  void offer(const std::vector<LayoutBody>& bodies);
  void finish(const std::vector<LayoutBody>& last, LayoutResult& result) const;

 private:
  const LayoutProblem* problem_;
  bool feasible_;
  std::vector<LayoutBody> best_;
  double best_overlap_ = std::numeric_limits<double>::infinity();
};

// The annealed spring gain at step `iteration` (0-based) with half-life `half_life`.
inline double annealed_spring_gain(const LayoutParams& p, double half_life, int iteration) {
  return p.anneal ? p.spring * std::exp2(-iteration / half_life) : p.spring;
}

// A centre kept on the screen: the box inside [0, extent] when it fits, centred when it does not.
inline double clamp_centre(double c, double half, double extent) {
  if (2 * half >= extent) return 0.5 * extent;
  return c < half ? half : (c > extent - half ? extent - half : c);
}

// The push box `a` gets from box `b` (both grown by min_gap / 2): zero unless they are closer than
// min_gap on both axes; else half the penetration along the axis of least penetration, away from
// `b`. Coincident centres: `a_first` (a's index is lower) sends `a` to the negative side.
struct LayoutPush {
  double x = 0, y = 0;
  bool contact = false;
};
inline LayoutPush repulsion_push(const LayoutBody& a, const LayoutBody& b, double min_gap, bool a_first) {
  LayoutPush push;
  const double dx = a.cx - b.cx, dy = a.cy - b.cy;
  const double pen_x = a.half_w + b.half_w + min_gap - std::abs(dx);
  const double pen_y = a.half_h + b.half_h + min_gap - std::abs(dy);
  if (pen_x <= 0 || pen_y <= 0) return push;
  push.contact = true;
  const double tie_sign = a_first ? -1.0 : 1.0;
  if (pen_x <= pen_y) {
    push.x = 0.5 * pen_x * (dx > 0 ? 1.0 : (dx < 0 ? -1.0 : tie_sign));
  } else {
    push.y = 0.5 * pen_y * (dy > 0 ? 1.0 : (dy < 0 ? -1.0 : tie_sign));
  }
  return push;
}

// The pushes one box gets in a step, combined per direction: the deepest push towards +x, -x, +y
// and -y. A box pressed from one side by several boxes moves by the deepest of them (never by
// their sum, which overshoots), a box pressed from both sides by the difference; shallow contacts
// do not dilute a deep one (as a mean would), and the result does not depend on the order.
struct LayoutPushes {
  double plus_x = 0, minus_x = 0, plus_y = 0, minus_y = 0;  // minus_* <= 0
  int contacts = 0;
  void add(const LayoutPush& p) {
    if (!p.contact) return;
    ++contacts;
    plus_x = std::max(plus_x, p.x);
    minus_x = std::min(minus_x, p.x);
    plus_y = std::max(plus_y, p.y);
    minus_y = std::min(minus_y, p.y);
  }
  double x() const { return plus_x + minus_x; }
  double y() const { return plus_y + minus_y; }
  double deepest() const { return 2 * std::max({plus_x, -minus_x, plus_y, -minus_y}); }  // the deepest penetration, px
};

// One body's next centre from its pushes, the spring gain and the screen; the step's length is the
// body's force.
inline void step_body(const LayoutBody& body, const LayoutPushes& pushes, double gain, const LayoutProblem& problem,
                      double& next_x, double& next_y) {
  const double rep = problem.params.repulsion;
  next_x = clamp_centre(body.cx + gain * (body.ax - body.cx) + rep * pushes.x(), body.half_w, problem.screen_width);
  next_y = clamp_centre(body.cy + gain * (body.ay - body.cy) + rep * pushes.y(), body.half_h, problem.screen_height);
}

}  // namespace fcv::processvis
