// The SDOF cameras (reference/sdof/cameras.h, thesis §6.3.3 eq. 6.1-6.4) against the thin-lens
// model worked by hand: the image distance from 1/f = 1/z + 1/z_image and the circle of
// confusion from similar triangles, for a few numbers; round trips b -> z -> b and
// b -> z_focus -> b on random values; and the impossible cases.
#include "core/error.h"
#include "reference/sdof/cameras.h"
#include "reference/sdof/sdof_scene.h"

#include <gtest/gtest.h>

#include <random>

namespace fcv::sdof::camera_test {

// A 50 mm lens at f/1 (D = f = 0.05 m) focused at 2 m; 10^4 pixels per metre of image plane.
const ThinLens kLens{0.05, 0.05, 1.0e4};
constexpr double kFocus = 2.0;
const std::string kWhere = "test";

// The circle of confusion by the thin-lens construction, independent of cameras.cpp: image
// distances v = 1 / (1/f - 1/z), the cone of base D converging at v cut by the plane at v_focus.
double construction_blur_px(const ThinLens& lens, double z, double z_focus) {
  const double f = lens.focal_length;
  const double v = 1.0 / (1.0 / f - 1.0 / z), v_focus = 1.0 / (1.0 / f - 1.0 / z_focus);
  return lens.pixels_per_unit * lens.diameter * std::abs(v - v_focus) / v;
}

TEST(SdofCamera, Equation61ByHand) {
  // z = 4 m: D f |z - z_f| / (z (z_f - f)) = 0.0025 * 2 / (4 * 1.95) = 0.005 / 7.8 m,
  // 6.41025641... px; the construction: v = 0.2/3.95, v_f = 0.1/1.95.
  const double by_hand = 1.0e4 * 0.005 / 7.8;
  EXPECT_NEAR(blur_at_depth(kLens, 4.0, kFocus, kWhere), by_hand, 1e-12);
  EXPECT_NEAR(construction_blur_px(kLens, 4.0, kFocus), by_hand, 1e-9);
  EXPECT_EQ(blur_at_depth(kLens, kFocus, kFocus, kWhere), 0.0);  // in focus: sharp
  for (double z : {0.3, 1.0, 1.5, 2.5, 10.0, 100.0})
    EXPECT_NEAR(blur_at_depth(kLens, z, kFocus, kWhere), construction_blur_px(kLens, z, kFocus), 1e-9) << "z = " << z;
}

TEST(SdofCamera, Equation62ByHandBothBranches) {
  // b = 6.41025641 px is k = b/p (z_f - f) / (D f) = 0.5: behind z = 2 / 0.5 = 4, in front
  // z = 2 / 1.5 = 4/3, and both have that blur.
  const double b = 1.0e4 * 0.005 / 7.8;
  EXPECT_NEAR(depth_for_blur(kLens, b, kFocus, FocusSide::Behind, kWhere), 4.0, 1e-12);
  EXPECT_NEAR(depth_for_blur(kLens, b, kFocus, FocusSide::Front, kWhere), 4.0 / 3.0, 1e-12);
  EXPECT_NEAR(construction_blur_px(kLens, 4.0 / 3.0, kFocus), b, 1e-9);
  EXPECT_EQ(depth_for_blur(kLens, 0.0, kFocus, FocusSide::Behind, kWhere), kFocus);
  // The perspective rescale that cancels the depth effect: the object at 4 m is drawn twice as big.
  EXPECT_EQ(perspective_rescale(4.0, kFocus), 2.0);
}

TEST(SdofCamera, Equation64ByHandBothBranches) {
  // A point at z = 4 m with b = 6.41 px: a = b/p z / (D f) = 1.0256...; focusing in front of it,
  // z_f = (z + a f) / (1 + a) = 2 (the 2D camera's setting); focusing behind it,
  // z_f = (z - a f) / (1 - a) needs a < 1: impossible.
  const double b = 1.0e4 * 0.005 / 7.8;
  EXPECT_NEAR(focus_for_blur(kLens, b, 4.0, FocusSide::Behind, kWhere), 2.0, 1e-12);
  EXPECT_THROW(focus_for_blur(kLens, b, 4.0, FocusSide::Front, kWhere), InputError);
  // A smaller blur is possible both ways: b = 2 px at z = 4: a = 2e-4 * 4 / 0.0025 = 0.32,
  // z_f = (4 - 0.016) / 0.68 behind the point.
  EXPECT_NEAR(focus_for_blur(kLens, 2.0, 4.0, FocusSide::Front, kWhere), 3.984 / 0.68, 1e-12);
  EXPECT_NEAR(construction_blur_px(kLens, 4.0, 3.984 / 0.68), 2.0, 1e-9);
  EXPECT_EQ(focus_for_blur(kLens, 0.0, 4.0, FocusSide::Behind, kWhere), 4.0);
}

TEST(SdofCamera, RoundTripsOnRandomValues) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const ThinLens lens{0.01 + 0.1 * unit(rng), 0.02 + 0.1 * unit(rng), 1e3 + 1e5 * unit(rng)};
    const double f = lens.focal_length;
    const double z_focus = f * (1.5 + 50 * unit(rng));
    // behind: the reachable blurs are below p D f / (z_f - f)
    const double b_max_behind = lens.pixels_per_unit * lens.diameter * f / (z_focus - f);
    const double b = b_max_behind * 0.999 * unit(rng);
    for (FocusSide side : {FocusSide::Behind, FocusSide::Front}) {
      double z = 0;
      try {
        z = depth_for_blur(lens, b, z_focus, side, kWhere);
      } catch (const InputError&) {
        continue;  // in front: too close to f for this blur
      }
      EXPECT_NEAR(blur_at_depth(lens, z, z_focus, kWhere), b, 1e-9 * (1 + b)) << "i = " << i;
      EXPECT_EQ(z > z_focus, side == FocusSide::Behind && b > 0);
    }
    const double z = f * (1.5 + 50 * unit(rng));
    const double zf = focus_for_blur(lens, b, z, FocusSide::Behind, kWhere);
    EXPECT_NEAR(blur_at_depth(lens, z, zf, kWhere), b, 1e-9 * (1 + b)) << "i = " << i;
    EXPECT_LE(zf, z);
  }
}

TEST(SdofCamera, ImpossibleParametersThrow) {
  EXPECT_THROW(check_lens(ThinLens{0.05, 0.0, 1.0}, kWhere), InputError);
  EXPECT_THROW(check_lens(ThinLens{-1.0, 0.05, 1.0}, kWhere), InputError);
  EXPECT_THROW(check_lens(ThinLens{0.05, 0.05, 0.0}, kWhere), InputError);
  EXPECT_NO_THROW(check_lens(kLens, kWhere));
  EXPECT_THROW(blur_at_depth(kLens, 0.05, kFocus, kWhere), InputError);  // z <= f
  EXPECT_THROW(blur_at_depth(kLens, 1.0, 0.01, kWhere), InputError);     // z_focus <= f
  // Behind the focus plane the blur stays below p D f / (z_f - f) = 12.82 px.
  EXPECT_THROW(depth_for_blur(kLens, 12.9, kFocus, FocusSide::Behind, kWhere), InputError);
  EXPECT_NO_THROW(depth_for_blur(kLens, 12.8, kFocus, FocusSide::Behind, kWhere));
  EXPECT_THROW(depth_for_blur(kLens, -1.0, kFocus, FocusSide::Front, kWhere), InputError);
  try {
    depth_for_blur(kLens, 20.0, kFocus, FocusSide::Behind, "scene.json: objects[3]");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scene.json: objects[3]"), std::string::npos) << e.what();
  }
}

nlohmann::json lens_scene(const nlohmann::json& lens) {
  return {{"technique", "sdof"}, {"dataset", "shapes"}, {"application", "shapes"}, {"image", {32, 16}}, {"count", 0},
          {"blur", {{"threshold", 0.5}, {"step", 2.0}, {"max", 10.0}}},
          {"objects", {{{"at", {2, 2}}, {"size", {4, 4}}, {"relevance", 0.0}, {"depth", 4.0}},
                       {{"at", {10, 2}}, {"size", {4, 4}}, {"relevance", 1.0}, {"depth", 3.0}}}},
          {"lens", lens}};
}

std::string scene_error(const nlohmann::json& j) {
  try {
    load_sdof_scene(Scene::parse(j, "cam.json"), 1);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SdofCamera, SceneLenses) {
  // 2d: the r = 0 object (b = 10 px) is placed at depth_for_blur(10), the sharp one at the focus.
  const nlohmann::json lens2d = {{"model", "2d"}, {"diameter", 0.05}, {"focal_length", 0.05}, {"pixels_per_unit", 1e4}, {"focus", 2.0}};
  SdofScene s = load_sdof_scene(Scene::parse(lens_scene(lens2d), "cam.json"), 1);
  EXPECT_NEAR(s.frame.objects[0].depth, depth_for_blur(kLens, 10.0, kFocus, FocusSide::Behind, kWhere), 1e-12);
  EXPECT_EQ(s.frame.objects[1].depth, kFocus);
  EXPECT_NEAR(s.details["objects"][0]["rescale"].get<double>(), s.frame.objects[0].depth / kFocus, 1e-12);
  // 3d: focus distances from the objects' own depths; the sharp object is focused on.
  nlohmann::json lens3d = lens2d;
  lens3d["model"] = "3d";
  lens3d.erase("focus");
  s = load_sdof_scene(Scene::parse(lens_scene(lens3d), "cam.json"), 1);
  EXPECT_NEAR(s.details["objects"][0]["focus"].get<double>(), focus_for_blur(kLens, 10.0, 4.0, FocusSide::Behind, kWhere), 1e-12);
  EXPECT_EQ(s.details["objects"][1]["focus"].get<double>(), 3.0);
  // Errors name the file and the field or the object.
  nlohmann::json bad = lens2d;
  bad["focal_length"] = 0.0;
  EXPECT_NE(scene_error(lens_scene(bad)).find("cam.json: lens.focal_length"), std::string::npos);
  bad = lens2d;
  bad["diameter"] = -1.0;
  EXPECT_NE(scene_error(lens_scene(bad)).find("cam.json: lens.diameter"), std::string::npos);
  bad = lens2d;
  bad["focus"] = 0.04;
  EXPECT_NE(scene_error(lens_scene(bad)).find("cam.json: lens.focus"), std::string::npos);
  bad = lens2d;
  bad["diameter"] = 0.001;  // 0.26 px at most behind the focus: b = 10 impossible
  EXPECT_NE(scene_error(lens_scene(bad)).find("cam.json: objects[0]"), std::string::npos);
  nlohmann::json no_depth = lens_scene(lens3d);
  no_depth["objects"][1].erase("depth");
  EXPECT_NE(scene_error(no_depth).find("cam.json: objects[1]"), std::string::npos);
}

}  // namespace fcv::sdof::camera_test
