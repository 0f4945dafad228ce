// The frame loop shared by the processvis layout variants (frame_loop.h).
#include "reference/processvis/frame_loop.h"

#include "reference/processvis/process_model.h"

#include <chrono>

namespace fcv::processvis {

void FrameLoopVariant::prepare(const Scene& scene, const RenderSettings& settings) {
  threads_ = settings.threads;
  frame_mode_ = TechniqueRegistry::get("processvis").mode_of(scene.json, scene.file.string()).name == "frame";
  scene_ = load_process_scene(scene);
}

RenderOutput FrameLoopVariant::render() {
  begin_render();
  RenderOutput out;
  const int frames = frame_count(*scene_);
  std::vector<Box> previous;
  LayoutProblem previous_problem;
  double iterations = 0, jitter = 0;
  bool feasible = true, converged = true;
  FrameState state;
  LayoutResult result;
  for (int f = 0; f < frames; ++f) {
    state = frame_state(*scene_, f);
    result = solve(state.problem, previous.empty() ? nullptr : &previous);
    iterations += result.iterations;
    feasible = feasible && result.feasible;
    converged = converged && result.converged;
    if (f > 0) jitter += layout_jitter(previous_problem, previous, state.problem, result.boxes);
    previous = result.boxes;
    previous_problem = state.problem;
  }
  out.boxes = result.boxes;
  if (frame_mode_) {
    const auto start = std::chrono::steady_clock::now();
    out.image = draw_frame(*scene_, state, result.boxes, threads_);
    out.counters["draw_ms"] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
  double alarming = 0, detailed = 0;
  for (const auto& d : state.details) {
    alarming += d.value("alarm", false);
    detailed += d.value("level", 0) == 0;
  }
  out.counters["instruments"] = double(state.problem.items.size());
  out.counters["frames"] = frames;
  out.counters["iterations"] = frames > 0 ? iterations / frames : 0.0;
  out.counters["overlap_area"] = result.overlap_area;
  out.counters["mean_displacement"] = result.mean_displacement;
  out.counters["max_displacement"] = result.max_displacement;
  out.counters["feasible"] = feasible;
  out.counters["converged"] = converged;
  out.counters["jitter"] = frames > 1 ? jitter / (frames - 1) : 0.0;
  out.counters["alarming"] = alarming;
  out.counters["detailed"] = detailed;
  out.details["instruments"] = state.details;
  add_counters(out);
  return out;
}

std::size_t FrameLoopVariant::model_bytes() const { return scene_ && scene_->model ? scene_->model->bytes() : 0; }

}  // namespace fcv::processvis
