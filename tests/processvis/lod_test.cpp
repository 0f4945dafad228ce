// Levels of detail from DOI (lod.h): the lens' linear falloff, the focus region, alarms, the
// thresholds, and the alarm of the procedural process switching its group's LOD at the scripted time.
#include "reference/processvis/lod.h"
#include "tests/processvis/processvis_test_util.h"

#include <gtest/gtest.h>

namespace fcv::processvis {
namespace {

TEST(Lod, LensFallsLinearlyWithDistance) {
  LodPolicy p;
  p.lens = true;
  p.lens_x = 100;
  p.lens_y = 50;
  p.lens_radius = 40;
  EXPECT_DOUBLE_EQ(lens_doi(p, {100, 50}), 1);
  EXPECT_DOUBLE_EQ(lens_doi(p, {130, 50}), 0.25);   // 1 - 30/40
  EXPECT_DOUBLE_EQ(lens_doi(p, {100, 70}), 0.5);    // 1 - 20/40
  EXPECT_DOUBLE_EQ(lens_doi(p, {124, 82}), 0);      // distance 40: the rim
  EXPECT_DOUBLE_EQ(lens_doi(p, {300, 50}), 0);
  p.lens = false;
  EXPECT_DOUBLE_EQ(lens_doi(p, {100, 50}), 0);
}

TEST(Lod, FocusRegionAndAlarmsGiveFullInterest) {
  LodPolicy p;
  p.focus = true;
  p.focus_rect = {10, 10, 50, 30};
  EXPECT_DOUBLE_EQ(focus_doi(p, {20, 20}), 1);
  EXPECT_DOUBLE_EQ(focus_doi(p, {60, 20}), 0);
  EXPECT_DOUBLE_EQ(group_doi(p, {60, 20}, false), 0);
  EXPECT_DOUBLE_EQ(group_doi(p, {60, 20}, true), 1);
  p.alarms = false;
  EXPECT_DOUBLE_EQ(group_doi(p, {60, 20}, true), 0);
  p.base_doi = 0.3;
  EXPECT_DOUBLE_EQ(group_doi(p, {60, 20}, false), 0.3);
}

TEST(Lod, LevelFromThresholds) {
  SensorGroup g;
  g.levels = standard_lod_tree({0, 1, 2, 3}, InstrumentType::MultiGauge);
  ASSERT_EQ(g.levels.size(), 4u);  // multigauge, multibar, numeric, led
  EXPECT_EQ(g.levels[0].type, InstrumentType::MultiGauge);
  EXPECT_EQ(g.levels[3].type, InstrumentType::Led);
  EXPECT_DOUBLE_EQ(g.levels[0].min_doi, 0.75);
  EXPECT_EQ(choose_level(g, 1.0), 0);
  EXPECT_EQ(choose_level(g, 0.75), 0);
  EXPECT_EQ(choose_level(g, 0.7), 1);
  EXPECT_EQ(choose_level(g, 0.25), 2);
  EXPECT_EQ(choose_level(g, 0.0), 3);
  // each level's screen area shrinks towards the compact end
  for (std::size_t i = 1; i < g.levels.size(); ++i) EXPECT_LT(level_area(g.levels[i]), level_area(g.levels[i - 1]));
}

TEST(Lod, AlarmSwitchesTheGroupToItsDetailedLevelAtTheScriptedTime) {
  // sensor 1 (group g0) leaves its range over [30, 90): compact (LED) before and after, detailed during
  for (double t : {29.0, 30.0, 89.0, 90.0}) {
    const auto s = test::pv_load(test::pv_procedural_scene(16, t));
    const FrameState st = frame_state(*s, 0);
    ASSERT_EQ(st.details.size(), 4u);
    const bool during = t >= 30 && t < 90;
    EXPECT_EQ(st.details[0]["alarm"].get<bool>(), during) << t;
    EXPECT_EQ(st.details[0]["level"].get<int>(), during ? 0 : 3) << t;
    EXPECT_EQ(st.details[1]["level"].get<int>(), 3) << t;  // no alarm in g1
    EXPECT_DOUBLE_EQ(st.problem.items[0].width, s->description.groups[0].levels[during ? 0 : 3].width);
  }
}

}  // namespace
}  // namespace fcv::processvis
