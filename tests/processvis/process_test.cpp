// The process description and stream (process.cpp) and the procedural process
// (procedural_process.h): parsing, the LOD tree's order, sample and hold, the scripted events at
// their known times, and every bad input of the issue naming its file, line and field.
#include "reference/processvis/anchoring.h"
#include "reference/processvis/procedural_process.h"
#include "tests/processvis/processvis_test_util.h"

#include <gtest/gtest.h>

namespace fcv::processvis {
namespace {

const char* kDescription = R"({"sensors": [
    {"id": "T1", "unit": "C", "range": [10, 90], "scale": [0, 100], "anchor": "tank0"},
    {"id": "T2", "column": "temp2", "range": [10, 90], "anchor": [0, 0, 1]},
    {"id": "P1", "range": [1, 5], "anchor": "pump0"}],
  "groups": [{"id": "temps", "sensors": ["T1", "T2"], "lod": [
    {"id": "led", "instrument": "led"},
    {"id": "all", "instrument": "multigauge", "history": 4, "coarser": "avg"},
    {"id": "avg", "instrument": "numeric", "size": [80, 30], "coarser": "led"}]}]})";

// Loads a scene whose process is the description and stream texts; returns the error message
// ("" when it loads).
std::string process_test_error(const std::string& description, const std::string& stream) {
  const auto dir = test::pv_temp_dir("process");
  test::pv_write(dir / "d.json", description);
  test::pv_write(dir / "s.csv", stream);
  nlohmann::json j = test::pv_procedural_scene();
  j["process"] = {{"description", (dir / "d.json").string()}, {"stream", (dir / "s.csv").string()}};
  try {
    test::pv_load(j);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Process, DescriptionOrdersTheLodTreeAndAddsImplicitGroups) {
  const ProcessDescription d = parse_process_description(nlohmann::json::parse(kDescription), "d.json");
  ASSERT_EQ(d.groups.size(), 2u);  // "temps" and P1's own group
  const SensorGroup& g = d.groups[0];
  ASSERT_EQ(g.levels.size(), 3u);
  EXPECT_EQ(g.levels[0].id, "all");
  EXPECT_EQ(g.levels[1].id, "avg");
  EXPECT_EQ(g.levels[2].id, "led");
  EXPECT_EQ(g.levels[0].history, 4);
  EXPECT_DOUBLE_EQ(g.levels[1].width, 80);
  EXPECT_NEAR(g.levels[0].min_doi, 2.0 / 3.0, 1e-12);
  EXPECT_EQ(d.groups[1].id, "P1");
  EXPECT_EQ(d.groups[1].levels.front().type, InstrumentType::Bar);
  EXPECT_EQ(d.sensors[1].column, "temp2");
  // default scale: the range widened by 25% on each side
  EXPECT_DOUBLE_EQ(d.sensors[1].scale_min, -10);
  EXPECT_DOUBLE_EQ(d.sensors[1].scale_max, 110);
}

TEST(Process, StreamIsSampleAndHold) {
  EXPECT_EQ(process_test_error(kDescription, "time,T1,temp2,P1\n0,20,30,2\n5,25,35,3\n10,95,40,4\n"), "");
  const auto dir = test::pv_temp_dir("process");
  const ProcessDescription d = read_process_description(dir / "d.json");
  const ProcessStream s = read_process_stream(dir / "s.csv", d);
  EXPECT_DOUBLE_EQ(s.value(0, -1), 20);  // before the stream: the first sample
  EXPECT_DOUBLE_EQ(s.value(0, 4.99), 20);
  EXPECT_DOUBLE_EQ(s.value(0, 5), 25);
  EXPECT_DOUBLE_EQ(s.value(0, 100), 95);
  EXPECT_DOUBLE_EQ(s.value(1, 7), 35);
}

TEST(Process, BadInputNamesFileLineAndField) {
  const std::string ok_stream = "time,T1,temp2,P1\n0,20,30,2\n";
  // a sensor without a column
  std::string e = process_test_error(kDescription, "time,T1,P1\n0,20,2\n");
  EXPECT_NE(e.find("s.csv"), std::string::npos) << e;
  EXPECT_NE(e.find("temp2"), std::string::npos) << e;
  EXPECT_NE(e.find("'T2'"), std::string::npos) << e;
  // a timestamp going backwards: line 4
  e = process_test_error(kDescription, "time,T1,temp2,P1\n0,20,30,2\n5,20,30,2\n4,20,30,2\n");
  EXPECT_NE(e.find("s.csv: line 4: time"), std::string::npos) << e;
  // a non-numeric value: line 3, column temp2
  e = process_test_error(kDescription, "time,T1,temp2,P1\n0,20,30,2\n1,20,hot,2\n");
  EXPECT_NE(e.find("s.csv"), std::string::npos) << e;
  EXPECT_NE(e.find("line 3"), std::string::npos) << e;
  EXPECT_NE(e.find("temp2"), std::string::npos) << e;
  // min > max
  std::string d = kDescription;
  d.replace(d.find("[1, 5]"), 6, "[5, 1]");
  e = process_test_error(d, ok_stream);
  EXPECT_NE(e.find("d.json: sensors[2].range"), std::string::npos) << e;
  EXPECT_NE(e.find("min"), std::string::npos) << e;
  // an LOD tree with a cycle
  d = kDescription;
  d.replace(d.find(R"({"id": "led", "instrument": "led"})"), 34, R"({"id": "led", "instrument": "led", "coarser": "all"})");
  e = process_test_error(d, ok_stream);
  EXPECT_NE(e.find("d.json: groups[0].lod"), std::string::npos) << e;
  EXPECT_NE(e.find("cycle"), std::string::npos) << e;
  // an unknown sensor in a group, an unknown LOD link
  d = kDescription;
  d.replace(d.find(R"(["T1", "T2"])"), 12, R"(["T1", "T7"])");
  e = process_test_error(d, ok_stream);
  EXPECT_NE(e.find("groups[0].sensors"), std::string::npos) << e;
  d = kDescription;
  d.replace(d.find(R"("coarser": "led")"), 16, R"("coarser": "lde")");
  e = process_test_error(d, ok_stream);
  EXPECT_NE(e.find("groups[0].lod[2].coarser"), std::string::npos) << e;
  EXPECT_EQ(process_test_error(kDescription, ok_stream), "");  // the control
}

TEST(Process, ProceduralEventsHappenAtTheirScriptedTimes) {
  ProceduralProcess p;
  p.sensors = 3;
  p.events = {{EventKind::Alarm, 0, 30, 60, 0, 0.1, 0, 0},
              {EventKind::Drift, 1, 10, 20, 2.0, 0, 0, 0},
              {EventKind::Oscillation, 2, 0, 100, 0, 0, 5, 8}};
  ProceduralProcess calm = p;
  calm.events.clear();
  for (double t = 0; t < 600; t += 7.3)
    for (int s = 0; s < 3; ++s) {
      const double v = procedural_value(calm, s, t);
      EXPECT_GE(v, kProceduralRangeMin);
      EXPECT_LE(v, kProceduralRangeMax);
    }
  EXPECT_DOUBLE_EQ(procedural_value(p, 0, 29.999), procedural_value(calm, 0, 29.999));
  EXPECT_DOUBLE_EQ(procedural_value(p, 0, 30), 86);  // 80 + 0.1 * 60
  EXPECT_DOUBLE_EQ(procedural_value(p, 0, 60), procedural_value(calm, 0, 60));
  EXPECT_NEAR(procedural_value(p, 1, 15) - procedural_value(calm, 1, 15), 10, 1e-9);   // 2 (15 - 10)
  EXPECT_NEAR(procedural_value(p, 1, 300) - procedural_value(calm, 1, 300), 20, 1e-9);  // held after the end
  EXPECT_NEAR(procedural_value(p, 2, 2) - procedural_value(calm, 2, 2), 5, 1e-9);       // 5 sin(2 pi 2 / 8)
  // deterministic from the seed, different for another seed
  ProceduralProcess other = calm;
  other.seed = 2;
  EXPECT_EQ(procedural_value(calm, 1, 42), procedural_value(calm, 1, 42));
  EXPECT_NE(procedural_value(calm, 1, 42), procedural_value(other, 1, 42));
}

TEST(Process, ProceduralSceneGroupsAndSamples) {
  const auto s = test::pv_load(test::pv_procedural_scene(10));
  EXPECT_EQ(s->description.sensors.size(), 10u);
  ASSERT_EQ(s->description.groups.size(), 3u);  // 4 + 4 + 2
  EXPECT_EQ(s->description.groups[2].sensors.size(), 2u);
  EXPECT_EQ(s->stream.times.size(), 121u);  // 0..120 s every second
  EXPECT_DOUBLE_EQ(s->stream.value(1, 30), 86);
  for (const auto& g : s->description.groups) EXPECT_FALSE(anchor_outside_bounds(s->wire, g.anchor));
}

}  // namespace
}  // namespace fcv::processvis
