// One frame of process visualization (processvis_scene.h; thesis ch. 7, TECHNIQUES.md §6):
// frame_state chooses every group's level of detail from its DOI (lod.h) at the frame's time and
// camera and builds the layout problem (items = instruments at their level's size, anchors =
// their 3D anchors' projections, anchoring.h); draw_frame draws the projected wire frame in thin
// lines, a leader line from each box to its anchor, then the instruments at their boxes
// (instruments.h), over an opaque background.
#include "core/parallel.h"
#include "reference/processvis/anchoring.h"
#include "reference/processvis/instruments.h"
#include "reference/processvis/lod.h"
#include "reference/processvis/process_model.h"
#include "reference/processvis/processvis_scene.h"

#include <algorithm>
#include <cmath>

namespace fcv::processvis {

namespace {

constexpr Rgba kBackground{0.96f, 0.96f, 0.94f, 1.0f};
constexpr Rgba kWireColour{0.45f, 0.5f, 0.58f, 0.8f};
constexpr Rgba kLeaderColour{0.25f, 0.25f, 0.3f, 0.7f};
constexpr double kWireWidth = 1.0, kLeaderWidth = 1.0, kAnchorDotRadius = 2.5;

// The point of box b nearest to p (p itself when inside): where a leader line leaves the box.
draw2d::Point frame_nearest_on_box(const Box& b, double px, double py) {
  return {std::clamp(px, b.x0, b.x1), std::clamp(py, b.y0, b.y1)};
}

}  // namespace

FrameState frame_state(const ProcessScene& s, int frame) {
  FrameState st;
  st.frame = frame;
  st.time = s.frame_time(frame);
  const Camera camera = frame_camera(s, frame);
  st.problem.screen_width = s.width;
  st.problem.screen_height = s.height;
  st.problem.params = s.layout;
  st.details = nlohmann::json::array();
  for (const SensorGroup& g : s.description.groups) {
    const Eigen::Vector2d a = project_point(camera, s.wire, g.anchor);
    const bool alarm = group_alarming(s.description, s.stream, g, st.time);
    const double doi = group_doi(s.lod, a, alarm);
    const int level = choose_level(g, doi);
    const LodLevel& l = g.levels[std::size_t(level)];
    st.problem.items.push_back({g.id, a.x(), a.y(), l.width, l.height});
    st.details.push_back({{"id", g.id}, {"level", level}, {"lod", l.id}, {"instrument", to_string(l.type)}, {"doi", doi}, {"alarm", alarm}});
  }
  return st;
}

Image draw_frame(const ProcessScene& s, const FrameState& state, const std::vector<Box>& layout, int threads) {
  Image image(s.width, s.height);
  parallel_for(0, std::size_t(s.height), threads, [&](std::size_t y) {
    for (int x = 0; x < s.width; ++x)
      for (int c = 0; c < 4; ++c) image.at(x, int(y))[c] = kBackground[std::size_t(c)] * (c < 3 ? kBackground[3] : 1.0f);
  });
  DrawList list;
  const auto& items = state.problem.items;
  const Camera camera = frame_camera(s, state.frame);
  for (const auto& seg : s.wire.segments) {
    const Eigen::Vector2d a = project_point(camera, s.wire, seg[0]), b = project_point(camera, s.wire, seg[1]);
    list.line({a.x(), a.y()}, {b.x(), b.y()}, kWireWidth, kWireColour);
  }
  const std::size_t n = std::min(items.size(), layout.size());
  for (std::size_t i = 0; i < n; ++i) {
    const draw2d::Point from = frame_nearest_on_box(layout[i], items[i].anchor_x, items[i].anchor_y);
    list.line(from, {items[i].anchor_x, items[i].anchor_y}, kLeaderWidth, kLeaderColour);
    list.disc(items[i].anchor_x, items[i].anchor_y, kAnchorDotRadius, kLeaderColour);
  }
  // Instruments: each builds its own list (in parallel), appended in item order.
  std::vector<DrawList> instruments(n);
  parallel_for(0, n, threads, [&](std::size_t i) {
    const SensorGroup& g = s.description.groups[i];
    const int level = state.details.is_array() && i < state.details.size() ? state.details[i]["level"].get<int>() : 0;
    const InstrumentView view = instrument_view(s.description, s.stream, g, level, state.time);
    draw_instrument(instruments[i], layout[i], view, s.font_size);
  });
  for (const auto& l : instruments) list.append(l);
  rasterize(list, image, threads);
  return image;
}

}  // namespace fcv::processvis
