// The fast spring layout (TECHNIQUES.md §6, thesis §7.3.2): the reference's model and step
// (reference/processvis/layout.h: spring to the anchor, averaged half-penetration repulsion below
// min_gap, screen clamp), solved with
// - spatial hashing for the repulsion: a uniform grid with cells of the largest box plus the gap
//   (plus a skin) gives every box a neighbour list (Verlet list) of the boxes that can touch it,
//   rebuilt only when some box has moved by half the skin since the last build: O(n) per step
//   instead of the reference's O(n^2);
// - adaptive annealing steps: instead of halving the spring gain every anneal_half_life steps
//   whatever happens, the gain halves as soon as the current level has settled (its largest step
//   fell to level_settle times its first step, or to the tolerance) or after
//   level_max_iterations steps of a level that does not settle (an oscillation): the same
//   continuation (layout.h), followed in few steps per level. Boxes that have not touched another
//   in this solve keep the full spring gain (their equilibrium is their anchor). It stops when
//   halving the gain would move no box by force_tolerance ("frozen") and either every step is
//   below force_tolerance (the reference's criterion) or no pair can be deeper than
//   frozen_penetration * min_gap into the gap after the step (its own: zero overlap with a
//   margin; what is left
//   is the repulsion's slow relaxation of sub-pixel gap penetrations, which the reference spends
//   most of its steps on);
// - a warm start: from the previous frame's boxes with the continuation started at
//   warm_gain_fraction of the spring gain, so a settled layout is not first pulled onto its
//   anchors.
// Deterministic for any thread count: each box's step is computed by one thread from its own
// neighbour list, whose order is fixed by the grid build (cells in order, boxes by index in a cell).
#pragma once
#include "reference/processvis/layout.h"

#include <cstdint>
#include <vector>

namespace fcv::processvis {

struct SpringHashOptions {
  double level_settle = 0.2;         // a level ends when its largest step fell to this fraction of its first
  int level_max_iterations = 8;      // ... or after this many steps (an oscillating level)
  double warm_gain_fraction = 0.25;  // warm start: the spring gain the continuation starts from
  double frozen_penetration = 0.5;   // stop once a level has settled with no pair deeper than this * min_gap into the gap
  double skin_fraction = 0.25;       // neighbour lists cover the contact range plus this fraction of the largest one
  std::size_t parallel_min_boxes = 1024;  // fewer boxes: one thread (thread start-up would dominate)
};

struct SpringHashStats {
  int levels = 0;                    // gain halvings
  int neighbour_builds = 0;          // grid + neighbour list builds
  std::int64_t pair_tests = 0;       // repulsion_push evaluations
  bool stopped_clear = false;        // stopped by the clearance rule (settled, every pair well clear) rather than the tolerance
};

LayoutResult layout_spring_hash(const LayoutProblem& problem, const std::vector<Box>* warm_start, int threads,
                                SpringHashStats* stats = nullptr, const SpringHashOptions& options = {});

}  // namespace fcv::processvis
