// Variant "reference" of technique "processvis" (thesis ch. 7, TECHNIQUES.md §6), both modes:
// for each frame f of the scene, state = frame_state(scene, f) (LOD from DOI, anchors projected),
// then layout_reference (layout.h: fixed small steps in double until the forces vanish), warm-
// started from the previous frame's boxes; the output is the last frame's boxes (layout mode) and
// also its drawing (frame mode, draw_frame). Counters: instruments, mean iterations per frame,
// overlap area and displacement of the last frame, feasible / converged over all frames, the
// frame-to-frame jitter (mean |box centre motion - anchor motion| over instruments and frame
// pairs, px) and the drawing time.
#include "core/registry.h"
#include "reference/processvis/frame_loop.h"
#include "reference/processvis/layout.h"
#include "reference/processvis/process_model.h"
#include "reference/processvis/processvis_scene.h"

#include <cmath>

namespace fcv::processvis {

// The jitter between two frames' layouts of the same items (defined above).
double layout_jitter(const LayoutProblem& previous_problem, const std::vector<Box>& previous, const LayoutProblem& problem,
                     const std::vector<Box>& boxes) {
  const std::size_t n = std::min({previous.size(), boxes.size(), previous_problem.items.size(), problem.items.size()});
  if (n == 0) return 0;
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto a = previous[i].centre(), b = boxes[i].centre();
    const double ax = problem.items[i].anchor_x - previous_problem.items[i].anchor_x;
    const double ay = problem.items[i].anchor_y - previous_problem.items[i].anchor_y;
    sum += std::hypot(b[0] - a[0] - ax, b[1] - a[1] - ay);
  }
  return sum / double(n);
}

namespace {

// The frame loop every layout variant shares (frame_loop.h) with the reference solver.
class ProcessvisReference : public FrameLoopVariant {
 protected:
  LayoutResult solve(const LayoutProblem& problem, const std::vector<Box>* warm_start) override {
    return layout_reference(problem, warm_start, threads_);
  }
};

}  // namespace

FCV_REGISTER_VARIANT(processvis_reference, "processvis", "reference",
                     "annealed springs to the projected anchors with overlap repulsion, fixed small steps in double until the forces "
                     "vanish, warm-started frame to frame; instruments drawn by exact coverage",
                     false, [] { return std::make_unique<ProcessvisReference>(); });

}  // namespace fcv::processvis
