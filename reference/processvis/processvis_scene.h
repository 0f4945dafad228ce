// A processvis scene (scenes/processvis/README.md; thesis ch. 7, TECHNIQUES.md §6): a process
// description (sensors, instruments, LOD trees, 3D anchors), its stream of values, the wire-frame
// model the anchors sit on, the camera and the time; per frame, each instrument's level of
// detail from the DOI, its box, and the layout problem the solvers (layout.h) place.
#pragma once
#include "core/image.h"
#include "core/scene.h"
#include "reference/processvis/layout.h"

#include <nlohmann/json.hpp>

#include <memory>
#include <string>
#include <vector>

namespace fcv::processvis {

struct ProcessScene;  // defined in process_model.h (helper A): description, stream, model, LOD policy

// What one frame shows before layout: the chosen LOD and size of every instrument, its anchor's
// projection, and the layout problem built from them.
struct FrameState {
  int frame = 0;               // the frame index (its camera: the scene's rotated by frame * rotate_deg_per_frame)
  double time = 0;
  LayoutProblem problem;       // items in instrument order
  nlohmann::json details;      // per instrument: id, LOD, DOI, alarm (the record's details)
};

// Throws InputError naming the file, line and field (see the bad input list).
std::shared_ptr<const ProcessScene> load_process_scene(const Scene& scene);
// Frames of the scene: its "time" alone, or "frames" times as the model rotates ("rotate_deg_per_frame").
int frame_count(const ProcessScene& scene);
FrameState frame_state(const ProcessScene& scene, int frame);
// Every instrument drawn at its box (layout: one box per item of state.problem, same ids) over the
// projected wire-frame model, with leader lines to the anchors; premultiplied linear RGBA.
Image draw_frame(const ProcessScene& scene, const FrameState& state, const std::vector<Box>& layout, int threads);

// Frame-to-frame jitter of two consecutive layouts of the same items: the mean over items of
// |box centre motion - anchor motion|, px (processvis_reference.cpp; every variant reports it).
double layout_jitter(const LayoutProblem& previous_problem, const std::vector<Box>& previous, const LayoutProblem& problem,
                     const std::vector<Box>& boxes);

}  // namespace fcv::processvis
