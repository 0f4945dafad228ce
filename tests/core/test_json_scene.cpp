// JSON access (core/json_fields.h) and scene files (core/scene.h, CONTRACT.md "Scene files"):
// syntax errors point at file:line:column, validation errors name the field.
#include "core/error.h"
#include "tests/common/input_error.h"
#include "core/files.h"
#include "core/json_fields.h"
#include "core/scene.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

using namespace fcv;
using ::testing::HasSubstr;
using ::testing::StartsWith;

namespace {

// A valid scene with one field replaced (or removed, for a null value).
nlohmann::json scene_with(const std::string& key, const nlohmann::json& value) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "technique": "twolevel", "dataset": "neghip",
    "camera": {"azimuth": 30, "elevation": 20, "zoom": 1.5, "projection": "perspective"},
    "image": [320, 240], "budget": {"psnr_db_min": 30}})");
  if (value.is_null()) j.erase(key);
  else j[key] = value;
  return j;
}

std::string scene_error(const nlohmann::json& j) {
  return input_error([&] { Scene::parse(j, "scenes/x.json"); });
}

}  // namespace

TEST(Json, MalformedTextReportsLineAndColumn) {
  // The offending '}' is on line 3, column 8 (1-based).
  const std::string text = "{\n  \"a\": 1,\n  \"b\": }\n";
  const std::string msg = input_error([&] { parse_json(text, "scene.json"); });
  EXPECT_THAT(msg, StartsWith("scene.json:3:8: malformed JSON"));
  // Error on the first line, first column.
  EXPECT_THAT(input_error([] { parse_json("]", "f.json"); }), StartsWith("f.json:1:1:"));
  // Unterminated document: the position is at the end.
  EXPECT_THAT(input_error([] { parse_json("{\"a\": [1, 2", "g.json"); }), StartsWith("g.json:1:"));
  EXPECT_EQ(parse_json("{\"a\": [1, 2]}", "ok.json")["a"][1], 2);
}

TEST(Json, FieldsNameFileAndPath) {
  const nlohmann::json j = nlohmann::json::parse(R"({"camera": {"zoom": -1, "n": 2.5, "s": 3}, "list": [1, {"x": 1}]})");
  const JsonFields f(j, "s.json");
  const JsonFields cam = f.child("camera");
  EXPECT_EQ(cam.field("zoom"), "camera.zoom");
  EXPECT_THAT(input_error([&] { cam.number("zoom", std::nullopt, 0.0); }), StartsWith("s.json: camera.zoom: expected a number >= 0"));
  EXPECT_THAT(input_error([&] { cam.integer("n"); }), HasSubstr("camera.n: expected an integer"));
  EXPECT_THAT(input_error([&] { cam.string("s"); }), HasSubstr("camera.s: expected a string"));
  EXPECT_THAT(input_error([&] { cam.number("missing"); }), HasSubstr("camera.missing: missing required field"));
  EXPECT_EQ(cam.number("missing", 4.0), 4.0);
  EXPECT_THAT(input_error([&] { f.array("list"); }), HasSubstr("list[0]: expected an object"));
  EXPECT_THAT(input_error([&] { f.child("list"); }), HasSubstr("list: expected an object"));
  EXPECT_THAT(input_error([&] { f.numbers("list", 2); }), HasSubstr("list: expected finite numbers"));
  EXPECT_THAT(input_error([&] { cam.choice("s", {"a", "b"}, "a"); }), HasSubstr("camera.s"));
}

TEST(Scene, ValidSceneParses) {
  const Scene s = Scene::parse(scene_with("labels", {{"path", "labels.nhdr"}}), "scenes/x.json");
  EXPECT_EQ(s.technique, "twolevel");
  EXPECT_EQ(s.dataset.name, "neghip");
  EXPECT_EQ(s.width, 320);
  EXPECT_EQ(s.height, 240);
  EXPECT_EQ(s.camera.azimuth_deg, 30);
  EXPECT_EQ(s.camera.elevation_deg, 20);
  EXPECT_EQ(s.camera.zoom, 1.5);
  EXPECT_EQ(s.camera.projection, Projection::Perspective);
  ASSERT_TRUE(s.labels && s.labels->source);
  // Relative paths are relative to the scene file.
  EXPECT_EQ(s.labels->source->path, std::filesystem::path("scenes") / "labels.nhdr");
  EXPECT_EQ(s.budget["psnr_db_min"], 30);
  // Defaults.
  const Scene d = Scene::parse(nlohmann::json{{"technique", "rbf"}, {"dataset", {{"path", "/abs/a.vtk"}}}}, "y.json");
  EXPECT_EQ(d.width, 512);
  EXPECT_EQ(d.camera.zoom, 1);
  EXPECT_EQ(d.camera.projection, Projection::Orthographic);
  EXPECT_EQ(d.dataset.path, std::filesystem::path("/abs/a.vtk"));
  EXPECT_FALSE(d.labels);
}

TEST(Scene, ThresholdLabels) {
  const Scene s = Scene::parse(scene_with("labels", {{"threshold", {{0, 10}, {10.5, 255}}}}), "x.json");
  ASSERT_TRUE(s.labels);
  EXPECT_FALSE(s.labels->source);
  ASSERT_EQ(s.labels->thresholds.size(), 2u);
  EXPECT_EQ(s.labels->thresholds[1][0], 10.5);
  EXPECT_THAT(scene_error(scene_with("labels", {{"threshold", {{5, 1}}}})), HasSubstr("labels.threshold[0]"));
  EXPECT_THAT(scene_error(scene_with("labels", {{"threshold", nlohmann::json::array()}})), HasSubstr("labels.threshold"));
}

TEST(Scene, ImageSizeValidation) {
  for (const auto& bad : {nlohmann::json{0, 512}, nlohmann::json{512, 0}, nlohmann::json{16385, 16},
                          nlohmann::json{100.5, 100}, nlohmann::json{-4, 4}, nlohmann::json{512}, nlohmann::json("512")}) {
    const std::string msg = scene_error(scene_with("image", bad));
    EXPECT_THAT(msg, StartsWith("scenes/x.json: image:")) << bad.dump();
  }
  EXPECT_EQ(Scene::parse(scene_with("image", {16384, 1}), "x.json").width, 16384);
}

TEST(Scene, CameraValidation) {
  auto camera = [](const nlohmann::json& c) { return scene_error(scene_with("camera", c)); };
  EXPECT_THAT(camera({{"zoom", 0}}), HasSubstr("camera.zoom"));
  EXPECT_THAT(camera({{"zoom", -2}}), HasSubstr("camera.zoom"));
  EXPECT_THAT(camera({{"zoom", "big"}}), HasSubstr("camera.zoom"));
  EXPECT_THAT(camera({{"projection", "fisheye"}}), HasSubstr("camera.projection"));
  EXPECT_THAT(camera({{"projection", "fisheye"}}), HasSubstr("orthographic|perspective"));
  EXPECT_THAT(camera({{"elevation", 91}}), HasSubstr("camera.elevation"));
  EXPECT_THAT(camera({{"fov", 180}}), HasSubstr("camera.fov"));
  EXPECT_THAT(camera({{"distance", -1}}), HasSubstr("camera.distance"));
  EXPECT_THAT(scene_error(scene_with("camera", 5)), HasSubstr("camera: expected an object"));
}

TEST(Scene, RequiredFieldsAndTypes) {
  EXPECT_THAT(scene_error(scene_with("technique", nullptr)), HasSubstr("technique: missing required field"));
  EXPECT_THAT(scene_error(scene_with("technique", 3)), HasSubstr("technique: expected a string"));
  EXPECT_THAT(scene_error(scene_with("dataset", nullptr)), HasSubstr("dataset: missing required field"));
  EXPECT_THAT(scene_error(scene_with("dataset", "")), HasSubstr("dataset"));
  EXPECT_THAT(scene_error(scene_with("dataset", 7)), HasSubstr("dataset: expected a data set name"));
  EXPECT_THAT(scene_error(scene_with("budget", {{"psnr_db_min", "high"}})), HasSubstr("budget.psnr_db_min"));
  EXPECT_THAT(scene_error(nlohmann::json::array()), HasSubstr("scenes/x.json"));
}

TEST(Scene, LoadFromFileReportsSyntaxPosition) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(FCV_TEST_TMP) / "core_scene";
  fs::create_directories(dir);
  const fs::path file = dir / "broken.json";
  write_text_atomically(file, "{\"technique\": \"twolevel\",\n \"dataset\": \"neghip\",,\n}");
  EXPECT_THAT(input_error([&] { Scene::load(file); }), StartsWith(file.string() + ":2:22:"));
  EXPECT_THAT(input_error([&] { Scene::load(dir / "absent.json"); }), HasSubstr("no such file"));
}
