// 3D anchoring (anchoring.h): the procedural plant's named parts and their centres, anchors on
// named parts, the projection (the model's centre lands at the image centre; a rotation moves
// the anchors but never the instruments' sizes), and the warning for anchors outside the model.
#include "datasets/procedural_meshes.h"
#include "reference/processvis/anchoring.h"
#include "tests/processvis/processvis_test_util.h"

#include <gtest/gtest.h>

namespace fcv::processvis {
namespace {

TEST(Anchoring, PlantPartsAreNamedWithTheirCentres) {
  const Mesh plant = make_procedural_plant({{"tanks", "3"}, {"pumps", "2"}}, "test", nullptr);
  const WireFrame w = wire_frame_of(plant, "plant");
  // tanks 0..2, the column, 2 pumps, 3 tank pipes and the header
  EXPECT_EQ(w.part_names, (std::vector<std::string>{"tank0", "tank1", "tank2", "column0", "pump0", "pump1", "pipe0", "pipe1", "pipe2",
                                                    "pipe3"}));
  // tank1: cylinder of radius 1, height 3 at (3, 0, 0): centre (3, 0, 1.5)
  const Eigen::Vector3d t1 = w.part_centres[std::size_t(find_part(w, "tank1"))];
  EXPECT_NEAR((t1 - Eigen::Vector3d(3, 0, 1.5)).norm(), 0, 1e-12);
  // the column at x = 3 * 3 + 1 = 10, height 8
  const Eigen::Vector3d c = w.part_centres[std::size_t(find_part(w, "column0"))];
  EXPECT_NEAR((c - Eigen::Vector3d(10, 0, 4)).norm(), 0, 1e-12);
  // pump p at x = 3 (T - 1) (p + 1) / (P + 1): pump0 at 2, y = -3, z = 0.4
  const Eigen::Vector3d p0 = w.part_centres[std::size_t(find_part(w, "pump0"))];
  EXPECT_NEAR((p0 - Eigen::Vector3d(2, -3, 0.4)).norm(), 0, 1e-12);
  EXPECT_EQ(find_part(w, "tank9"), -1);
  EXPECT_EQ(w.segments.size(), plant.cell_count());
}

TEST(Anchoring, ModelCentreProjectsToTheImageCentreAndRotationMovesAnchors) {
  auto j = test::pv_procedural_scene(8);
  j["frames"] = 3;
  j["rotate_deg_per_frame"] = 30;
  const auto s = test::pv_load(j);
  const Eigen::Vector2d c = project_point(frame_camera(*s, 0), s->wire, s->wire.centre);
  EXPECT_NEAR(c.x(), 320, 1e-9);
  EXPECT_NEAR(c.y(), 180, 1e-9);
  const FrameState f0 = frame_state(*s, 0), f2 = frame_state(*s, 2);
  ASSERT_EQ(f0.problem.items.size(), f2.problem.items.size());
  double moved = 0;
  for (std::size_t i = 0; i < f0.problem.items.size(); ++i) {
    moved += std::hypot(f2.problem.items[i].anchor_x - f0.problem.items[i].anchor_x, f2.problem.items[i].anchor_y - f0.problem.items[i].anchor_y);
    EXPECT_EQ(f0.problem.items[i].width, f2.problem.items[i].width);  // instruments are not projected
  }
  EXPECT_GT(moved, 10.0);
}

TEST(Anchoring, NamedAnchorsAndAnchorsOutsideTheModelWarn) {
  const auto dir = test::pv_temp_dir("anchoring");
  test::pv_write(dir / "d.json", R"({"sensors": [
      {"id": "L1", "range": [0, 10], "anchor": "tank1"},
      {"id": "T9", "range": [0, 10], "anchor": [500, 0, 0]}]})");
  test::pv_write(dir / "s.csv", "time,L1,T9\n0,1,2\n1,2,3\n");
  nlohmann::json j = test::pv_procedural_scene();
  j["process"] = {{"description", (dir / "d.json").string()}, {"stream", (dir / "s.csv").string()}};
  testing::internal::CaptureStderr();
  const auto s = test::pv_load(j);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("sensors[1].anchor"), std::string::npos) << err;
  EXPECT_EQ(err.find("sensors[0]"), std::string::npos) << err;
  EXPECT_NEAR((s->description.sensors[0].anchor - Eigen::Vector3d(3, 0, 1.5)).norm(), 0, 1e-12);
  test::pv_write(dir / "d.json", R"({"sensors": [{"id": "L1", "range": [0, 10], "anchor": "tank99"}]})");
  test::pv_write(dir / "s.csv", "time,L1\n0,1\n");
  try {
    test::pv_load(j);
    FAIL() << "unknown part accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sensors[0].anchor"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("tank99"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fcv::processvis
