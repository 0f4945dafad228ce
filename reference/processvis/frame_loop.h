// What every processvis layout variant does per render (the reference,
// reference/processvis/processvis_reference.cpp, and the fast solvers and peers of
// accelerated/processvis): for each frame of the scene, the frame's layout problem (frame_state:
// LOD from DOI, anchors projected), its layout by the variant's solver, warm-started from the
// previous frame's boxes; the last frame's boxes (layout mode) and
// drawing (frame mode); the reference's counters (instruments, frames, iterations per frame, the
// last frame's overlap and displacement, feasible / converged over all frames, jitter, alarming,
// detailed, draw_ms) so that the records line up.
#pragma once
#include "core/registry.h"
#include "reference/processvis/layout.h"
#include "reference/processvis/processvis_scene.h"

#include <memory>
#include <vector>

namespace fcv::processvis {

class FrameLoopVariant : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override;
  RenderOutput render() override;
  std::size_t model_bytes() const override;

 protected:
  // One frame's layout, from the previous frame's boxes when there is one.
  virtual LayoutResult solve(const LayoutProblem& problem, const std::vector<Box>* warm_start) = 0;
  // Extra counters of the solver, summed over the frames by the solver itself; called once per render.
  virtual void add_counters(RenderOutput&) {}
  virtual void begin_render() {}
  int threads_ = 0;

 private:
  bool frame_mode_ = false;
  std::shared_ptr<const ProcessScene> scene_;
};

}  // namespace fcv::processvis
