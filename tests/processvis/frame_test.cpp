// Frames (frame.cpp, processvis_reference.cpp): the layout problem of a frame, draw_frame
// identical at 1 and 2 threads and not blank, the reference variant's counters in both modes.
#include "core/registry.h"
#include "reference/processvis/layout.h"
#include "tests/processvis/processvis_test_util.h"

#include <gtest/gtest.h>

namespace fcv::processvis {
namespace {

TEST(Frame, StateHasOneItemPerGroupAtItsLevelsSize) {
  auto j = test::pv_procedural_scene(16, 40);
  j["lod"] = {{"focus", {0, 0, 640, 360}}};  // everything in focus: the detailed level
  const auto s = test::pv_load(j);
  const FrameState st = frame_state(*s, 0);
  ASSERT_EQ(st.problem.items.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(st.problem.items[i].id, s->description.groups[i].id);
    EXPECT_DOUBLE_EQ(st.problem.items[i].width, s->description.groups[i].levels[0].width);
    EXPECT_EQ(st.details[i]["level"].get<int>(), 0);
  }
  EXPECT_DOUBLE_EQ(st.time, 40);
  EXPECT_DOUBLE_EQ(st.problem.screen_width, 640);
}

TEST(Frame, DrawingIsIdenticalAtOneAndTwoThreads) {
  auto j = test::pv_procedural_scene(24, 40);
  j["lod"] = {{"lens", {{"x", 320}, {"y", 180}, {"radius", 250}}}};
  const auto s = test::pv_load(j);
  const FrameState st = frame_state(*s, 0);
  std::vector<Box> boxes;  // a fixed, hand-made layout: a grid
  for (std::size_t i = 0; i < st.problem.items.size(); ++i) {
    const double x = 10 + 210.0 * double(i % 3), y = 10 + 175.0 * double(i / 3);
    boxes.push_back({st.problem.items[i].id, x, y, x + st.problem.items[i].width, y + st.problem.items[i].height});
  }
  const Image a = draw_frame(*s, st, boxes, 1), b = draw_frame(*s, st, boxes, 2);
  ASSERT_EQ(a.width, 640);
  EXPECT_EQ(a.pixels, b.pixels);
  // not blank: the instruments' panels differ from the background
  std::size_t differing = 0;
  for (std::size_t i = 0; i + 3 < a.pixels.size(); i += 4) differing += std::abs(a.pixels[i] - a.pixels[0]) > 0.05f;
  EXPECT_GT(differing, 5000u);
}

TEST(Frame, ReferenceVariantLaysOutAndDraws) {
  auto j = test::pv_procedural_scene(16, 40);
  j["mode"] = "frame";
  j["frames"] = 2;
  j["rotate_deg_per_frame"] = 4;
  auto v = VariantRegistry::find("processvis", "reference").create();
  v->prepare(Scene::parse(j, "pv-test.json"), RenderSettings{1});
  const RenderOutput out = v->render();
  EXPECT_EQ(out.boxes.size(), 4u);
  EXPECT_EQ(out.image.width, 640);
  EXPECT_EQ(out.counters.at("instruments"), 4);
  EXPECT_EQ(out.counters.at("frames"), 2);
  EXPECT_EQ(out.counters.at("alarming"), 1);  // g0 during its alarm
  EXPECT_GE(out.counters.at("jitter"), 0);
  EXPECT_GT(out.counters.at("iterations"), 0);
}

}  // namespace
}  // namespace fcv::processvis
