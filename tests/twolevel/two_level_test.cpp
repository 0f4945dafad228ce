// The two levels: segments and representatives along a ray, the global modes, hidden objects,
// clipping planes, determinism, and bad input (issue: "Correctness tests", "Bad input").
#include "core/error.h"
#include "tests/common/input_error.h"
#include "core/registry.h"
#include "tests/twolevel/twolevel_test_util.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>

namespace fcv {
namespace {

using nlohmann::json;
using test::make_caster;
using test::make_labels;
using test::make_volume;
using test::ray_through;
using ::testing::HasSubstr;

// A 40 x 8 x 8 bar, along x: voxels 0-9 object A (label 1), 10-19 object B (label 2), 20-29 A
// again, 30-39 background; values rise along x. World x = index - 19.5.
struct Bar {
  std::shared_ptr<Volume> volume = make_volume({40, 8, 8}, [](const Eigen::Vector3d& p) { return 0.2 + 0.01 * (p.x() + 19.5); });
  LabelVolume labels = make_labels(volume->grid, [](const Eigen::Vector3d& p) {
    const double i = p.x() + 19.5;
    return std::uint16_t(i < 9.75 ? 1 : i < 19.75 ? 2 : i < 29.75 ? 1 : 0);
  });
  // Enters the box (index x = 0) at t = 10.5; index x = i at t = 10.5 + i.
  Ray ray = ray_through({-30, 0.2, 0.1}, {1, 0, 0});
  static double t_of_index(double i) { return 10.5 + i; }
};

json bar_objects(const std::string& mode_a, const std::string& mode_b, bool b_visible = true) {
  return json::array({{{"label", 1}, {"mode", mode_a}, {"color", {1, 0, 0}}, {"opacity", 0.6}},
                      {{"label", 2}, {"mode", mode_b}, {"color", {0, 1, 0}}, {"opacity", 0.5}, {"visible", b_visible}}});
}

// The bar's crossings in x-ray mode, by hand (thesis §2.4.1, value integration): the value
// 0.2 + 0.01 i is linear along the ray, so trilinear interpolation and the trapezoidal rule
// are exact, and each crossing's integral is that of a line over the segment's index range
// (world length = index length, unit spacing): A1 = [0, 9.5] (the field starts at the first
// voxel centre), B = [9.5, 19.5], A2 = [19.5, 29.5]. Representative opacity = opacity x
// xray_scale x integral, colour premultiplied; in double.
constexpr double kBarXrayScale = 0.1;
double bar_integral(double from, double to) { return 0.2 * (to - from) + 0.005 * (to * to - from * from); }
struct BarXray {
  double a1 = 0.6 * kBarXrayScale * bar_integral(0, 9.5);      // red, opacity 0.6
  double b = 0.5 * kBarXrayScale * bar_integral(9.5, 19.5);    // green, opacity 0.5
  double a2 = 0.6 * kBarXrayScale * bar_integral(19.5, 29.5);  // red
  // Front-to-back over (thesis §2.3.2): C = sum_i c_i prod_{j<i} (1 - a_j).
  Rgba over(bool b_drawn) const {
    const double behind_a1 = 1 - a1, behind_b = b_drawn ? 1 - b : 1.0;
    return {a1 + behind_a1 * behind_b * a2, b_drawn ? behind_a1 * b : 0.0, 0.0,
            1 - behind_a1 * behind_b * (1 - a2)};
  }
};
// Tolerance of a pixel against BarXray: the volume stores the values in float (relative error
// 2^-24 = 6e-8), so each integral (at most 4.45) is off by at most 3e-7, its representative
// opacity (x 0.06) by 2e-8; the rest is double arithmetic. 1e-6 leaves room for that and for
// the float transfer of the segment bounds, and is far below any compositing mistake (order,
// a missing (1 - a) factor, a hidden object drawn: 0.02 or more, BarXrayNegativeControls).
constexpr double kBarXrayTolerance = 1e-6;
json bar_xray_scene(bool b_visible) {
  return {{"objects", bar_objects("xray", "xray", b_visible)}, {"xray_scale", kBarXrayScale}};
}

TEST(TwoLevelSegments, RayThroughABAGivesThreeRepresentativesInOrder) {
  Bar bar;
  const auto caster = make_caster({{"objects", bar_objects("dvr", "mip")}}, bar.volume, bar.labels);
  const RayResult r = caster.cast(bar.ray);
  ASSERT_EQ(r.segments.size(), 4u);
  const std::uint16_t labels[] = {1, 2, 1, 0};
  const int styles[] = {0, 1, 0, -1};
  const double bounds[] = {0, 9.5, 19.5, 29.5, 39};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(r.segments[i].label, labels[i]);
    EXPECT_EQ(r.segments[i].style, styles[i]);
    EXPECT_NEAR(r.segments[i].t_enter, Bar::t_of_index(bounds[i]), 1e-9);
    EXPECT_NEAR(r.segments[i].t_exit, Bar::t_of_index(bounds[i + 1]), 1e-9);
  }
  ASSERT_EQ(r.representatives.size(), 3u);
  EXPECT_EQ(r.representatives[0].label, 1);
  EXPECT_EQ(r.representatives[1].label, 2);
  EXPECT_EQ(r.representatives[2].label, 1);
  EXPECT_LT(r.representatives[0].t_exit, r.representatives[1].t_enter + 1e-12);
  EXPECT_LT(r.representatives[1].t_exit, r.representatives[2].t_enter + 1e-12);
}

double max_difference(const Rgba& a, const Rgba& b) { return (a - b).cwiseAbs().maxCoeff(); }

TEST(TwoLevelGlobal, DvrCompositesRepresentativesFrontToBack) {
  Bar bar;
  const auto caster = make_caster(bar_xray_scene(true), bar.volume, bar.labels);
  const RayResult r = caster.cast(bar.ray);
  ASSERT_EQ(r.representatives.size(), 3u);
  const BarXray x;
  EXPECT_NEAR(r.representatives[0].rgba[3], x.a1, kBarXrayTolerance);
  EXPECT_NEAR(r.representatives[1].rgba[3], x.b, kBarXrayTolerance);
  EXPECT_NEAR(r.representatives[2].rgba[3], x.a2, kBarXrayTolerance);
  EXPECT_LT(max_difference(r.pixel, x.over(true)), kBarXrayTolerance) << r.pixel.transpose();
}

// The compositing mistakes the tolerance above must catch are far outside it: back-to-front
// order, a plain sum (no occlusion), the hidden case's answer.
TEST(TwoLevelGlobal, BarXrayNegativeControls) {
  const BarXray x;
  const Rgba right = x.over(true);
  const Rgba back_to_front(x.a2 + (1 - x.a2) * (1 - x.b) * x.a1, (1 - x.a2) * x.b, 0,
                           1 - (1 - x.a1) * (1 - x.b) * (1 - x.a2));
  const Rgba summed(x.a1 + x.a2, x.b, 0, x.a1 + x.b + x.a2);
  for (const Rgba& wrong : {back_to_front, summed, x.over(false)})
    EXPECT_GT(max_difference(wrong, right), 1e4 * kBarXrayTolerance) << wrong.transpose();
}

// MIP of MIP (thesis §2.3.2) over the bar's mip objects. Each representative is its segment's
// maximum, the value at the segment's far end (a linear field: exact, up to the float storage
// of the values, 6e-8 relative). The default mip transfer function is a ramp of opacity from 0
// to 1 over the data range [0.2, 0.59] in the object's colour, so the winner, A's second
// crossing (0.495), is red with opacity 0.6 x (0.495 - 0.2) / 0.39; the tolerance 1e-6 covers
// the float transfer function (2^-24 relative) and the float range.
TEST(TwoLevelGlobal, MipOfMipTakesTheLargestMaximumInItsObjectsColour) {
  Bar bar;
  const auto caster = make_caster({{"global", "mip"}, {"objects", bar_objects("mip", "mip")}}, bar.volume, bar.labels);
  const RayResult r = caster.cast(bar.ray);
  ASSERT_EQ(r.representatives.size(), 3u);
  EXPECT_NEAR(r.representatives[0].value, 0.2 + 0.01 * 9.5, 1e-7);
  EXPECT_NEAR(r.representatives[1].value, 0.2 + 0.01 * 19.5, 1e-7);
  EXPECT_NEAR(r.representatives[2].value, 0.2 + 0.01 * 29.5, 1e-7);
  auto mip_pixel = [](double maximum, const Eigen::Vector3d& colour, double opacity) {
    return premultiplied(colour, opacity * (maximum - 0.2) / 0.39);
  };
  const Rgba expected = mip_pixel(0.495, {1, 0, 0}, 0.6);
  EXPECT_LT(max_difference(r.pixel, expected), 1e-6) << r.pixel.transpose();
  // Negative controls: the front-most representative (A's first crossing) and B's in green,
  // which a wrong key or order would pick, are far outside the tolerance.
  EXPECT_GT(max_difference(mip_pixel(0.295, {1, 0, 0}, 0.6), expected), 0.1);
  EXPECT_GT(max_difference(mip_pixel(0.395, {0, 1, 0}, 0.5), expected), 0.1);
}

TEST(TwoLevelGlobal, CompositeGlobalByHand) {
  Representative a, b;
  a.rgba = {0.5, 0, 0, 0.5};
  a.intensity = 0.4;
  b.rgba = {0, 0.25, 0, 0.25};
  b.intensity = 0.9;
  const Rgba over = composite_global(GlobalMode::Dvr, {a, b});
  EXPECT_DOUBLE_EQ(over[0], 0.5);
  EXPECT_DOUBLE_EQ(over[1], 0.125);
  EXPECT_DOUBLE_EQ(over[3], 0.625);
  EXPECT_EQ(composite_global(GlobalMode::Mip, {a, b}), b.rgba);
  b.intensity = 0.4;  // equal: the front-most wins
  EXPECT_EQ(composite_global(GlobalMode::Mip, {a, b}), a.rgba);
}

// The hidden object B still ends A's first crossing and starts its second (two A
// representatives, not one over [0, 29.5]); the pixel is A1 over A2, by hand (BarXray).
TEST(TwoLevelObjects, HiddenObjectKeepsItsSegmentButGivesNoRepresentative) {
  Bar bar;
  const auto caster = make_caster(bar_xray_scene(false), bar.volume, bar.labels);
  const RayResult r = caster.cast(bar.ray);
  ASSERT_EQ(r.segments.size(), 4u);
  ASSERT_EQ(r.representatives.size(), 2u);
  EXPECT_EQ(r.representatives[0].label, 1);
  EXPECT_EQ(r.representatives[1].label, 1);
  EXPECT_NEAR(r.representatives[1].t_enter, Bar::t_of_index(19.5), 1e-9);
  const BarXray x;
  EXPECT_LT(max_difference(r.pixel, x.over(false)), kBarXrayTolerance) << r.pixel.transpose();
  // Negative control: B drawn after all (BarXrayNegativeControls: 0.02 or more away).
  EXPECT_GT(max_difference(r.pixel, x.over(true)), 1e4 * kBarXrayTolerance);
}

TEST(TwoLevelObjects, ObjectWithoutEntryIsNotDrawn) {
  Bar bar;
  const auto caster = make_caster({{"objects", json::array({{{"label", 2}, {"mode", "mip"}}})}}, bar.volume, bar.labels);
  const RayResult r = caster.cast(bar.ray);
  ASSERT_EQ(r.representatives.size(), 1u);
  EXPECT_EQ(r.representatives[0].label, 2);
}

TEST(TwoLevelClipping, DroppedPartEndsTheSegmentAtThePlane) {
  Bar bar;
  const json plane = {{"normal", {1, 0, 0}}, {"point", {25, 0, 0}}, {"objects", {1}}};
  const auto caster = make_caster({{"objects", bar_objects("dvr", "mip")}, {"clip_planes", {plane}}}, bar.volume, bar.labels);
  const RayResult r = caster.cast(bar.ray);
  ASSERT_EQ(r.representatives.size(), 3u);
  EXPECT_NEAR(r.representatives[2].t_exit, Bar::t_of_index(25), 1e-9);
  ASSERT_EQ(r.segments.size(), 5u);
  EXPECT_EQ(r.segments[3].style, -1);  // the dropped part
  EXPECT_NEAR(r.segments[3].t_enter, Bar::t_of_index(25), 1e-9);
  EXPECT_NEAR(r.segments[3].t_exit, Bar::t_of_index(29.5), 1e-9);
}

TEST(TwoLevelClipping, ClippedPartShownInAnotherMode) {
  Bar bar;
  const json plane = {{"normal", {1, 0, 0}}, {"point", {25, 0, 0}}, {"objects", {1}},
                      {"clipped", {{"mode", "mip"}, {"color", {0, 0, 1}}, {"opacity", 1}}}};
  const auto caster = make_caster({{"objects", bar_objects("dvr", "mip")}, {"clip_planes", {plane}}}, bar.volume, bar.labels);
  ASSERT_EQ(caster.scene().styles.size(), 3u);
  EXPECT_EQ(caster.scene().styles[2].mode, LocalMode::Mip);
  EXPECT_EQ(caster.scene().styles[2].clipped_from, 0);
  const RayResult r = caster.cast(bar.ray);
  ASSERT_EQ(r.representatives.size(), 4u);
  EXPECT_EQ(r.representatives[3].style, 2);
  EXPECT_EQ(r.representatives[3].label, 1);
  EXPECT_NEAR(r.representatives[3].t_enter, Bar::t_of_index(25), 1e-9);
  EXPECT_NEAR(r.representatives[3].value, 0.2 + 0.01 * 29.5, 1e-7);
  EXPECT_GT(r.representatives[3].rgba[2], 0);
  EXPECT_EQ(r.representatives[3].rgba[0], 0);
}

TEST(TwoLevelClipping, PlaneCutsOnlyTheObjectsItNames) {
  Bar bar;
  const json plane = {{"normal", {-1, 0, 0}}, {"point", {15, 0, 0}}, {"objects", {2}}};
  const auto caster = make_caster({{"objects", bar_objects("dvr", "mip")}, {"clip_planes", {plane}}}, bar.volume, bar.labels);
  const RayResult r = caster.cast(bar.ray);
  ASSERT_EQ(r.representatives.size(), 3u);
  EXPECT_NEAR(r.representatives[0].t_exit, Bar::t_of_index(9.5), 1e-9);     // A uncut
  EXPECT_NEAR(r.representatives[1].t_enter, Bar::t_of_index(15), 1e-9);     // B starts at the plane
  EXPECT_NEAR(r.representatives[2].t_enter, Bar::t_of_index(19.5), 1e-9);   // A uncut
}

// Three labelled balls in every mode, a clipping plane, modulation by distance and gradient;
// under global MIP (defined only over maxima, thesis §2.3.2) the balls are mip and lmip objects.
TwoLevelRayCaster every_mode_caster(LocalMode last_mode, const std::string& global) {
  auto volume = make_volume({36, 30, 28}, [](const Eigen::Vector3d& p) {
    return std::exp(-(p - Eigen::Vector3d(-6, 0, 0)).squaredNorm() / 40) +
           0.7 * std::exp(-(p - Eigen::Vector3d(7, 3, -2)).squaredNorm() / 25) + 0.01 * p.y();
  });
  LabelVolume labels = make_labels(volume->grid, [](const Eigen::Vector3d& p) {
    if ((p - Eigen::Vector3d(-6, 0, 0)).norm() < 6) return std::uint16_t(1);
    if ((p - Eigen::Vector3d(7, 3, -2)).norm() < 5) return std::uint16_t(2);
    return std::uint16_t(p.z() > 5 ? 3 : 0);
  });
  const bool mip = global == "mip";
  const json objects = json::array({
      {{"label", 1}, {"mode", mip ? "lmip" : "dvr"}, {"modulate", {{"by", "distance"}, {"to", 2}, {"range", {0, 12}}}}},
      {{"label", 2}, {"mode", mip ? "mip" : "surface"}, {"iso", 0.5},
       {"modulate", {{"by", "gradient"}, {"range", {0.0, 0.3}}}}},
      {{"label", 3}, {"mode", to_string(last_mode)}, {"opacity", 0.5}},
  });
  const json plane = {{"normal", {0, 1, 1}}, {"objects", {1, 3}}, {"clipped", {{"mode", mip ? "lmip" : "contour"}}}};
  return make_caster({{"global", global}, {"objects", objects}, {"clip_planes", {plane}}, {"step", 0.3}}, volume,
                     std::move(labels));
}

TEST(TwoLevelDeterminism, SameImageWithOneAndTwoThreads) {
  for (LocalMode mode : {LocalMode::Mip, LocalMode::Xray, LocalMode::Contour, LocalMode::Lmip}) {
    const auto caster = every_mode_caster(mode, mode == LocalMode::Mip ? "mip" : "dvr");
    for (Projection projection : {Projection::Orthographic, Projection::Perspective}) {
      CameraSpec spec;
      spec.azimuth_deg = 40;
      spec.elevation_deg = 25;
      spec.projection = projection;
      const Camera camera(spec, caster.volume().grid.bounding_radius(), 40, 32);
      const Image one = caster.render(camera, 1), two = caster.render(camera, 2);
      ASSERT_EQ(one.pixels.size(), two.pixels.size());
      EXPECT_EQ(std::memcmp(one.pixels.data(), two.pixels.data(), one.bytes()), 0) << to_string(mode);
      float sum = 0;
      for (float v : one.pixels) sum += v;
      EXPECT_GT(sum, 1.0f) << "the image is not empty";
    }
  }
}

// ---- bad input --------------------------------------------------------------------------

TEST(TwoLevelBadInput, UnknownModeNamesTheField) {
  const Scene s = test::inline_scene({{"objects", json::array({{{"label", 1}, {"mode", "sparkle"}}})}});
  const std::string e = input_error([&] { parse_twolevel_scene(s, LocalMode::Dvr); });
  EXPECT_THAT(e, HasSubstr("objects[0].mode"));
  EXPECT_THAT(e, HasSubstr("sparkle"));
}

// MIP of MIP with local modes that are not all maxima of one quantity (issue 11): the thesis
// defines it only "if all objects in the data-set are rendered by the use of MIP themselves"
// (§2.3.2); before, such scenes were accepted and compared a data value with an opacity.
TEST(TwoLevelBadInput, MipOfMipWithMixedLocalModes) {
  auto error_of = [](const json& fields, LocalMode default_mode = LocalMode::Dvr) {
    const Scene s = test::inline_scene(fields, default_mode == LocalMode::Contour ? "contour" : "twolevel");
    return input_error([&] { parse_twolevel_scene(s, default_mode); });
  };
  const json mip = {{"label", 1}, {"mode", "mip"}};
  // A dvr object among mip ones: named by its objects[i].mode, with what is expected.
  const std::string mixed =
      error_of({{"global", "mip"}, {"objects", json::array({mip, {{"label", 2}, {"mode", "dvr"}}})}});
  EXPECT_THAT(mixed, HasSubstr("test-scene.json: objects[1].mode"));
  EXPECT_THAT(mixed, HasSubstr("\"global\": \"mip\""));
  EXPECT_THAT(mixed, HasSubstr("mode mip or lmip"));
  EXPECT_THAT(mixed, HasSubstr("got mode dvr"));
  // Maxima of different quantities: a data value and a contour intensity.
  EXPECT_THAT(error_of({{"global", "mip"}, {"objects", json::array({mip, {{"label", 2}, {"mode", "contour"}}})}}),
              HasSubstr("objects[1].mode"));
  // Contours by blending have no maximum.
  EXPECT_THAT(error_of({{"global", "mip"},
                        {"objects", json::array({{{"label", 1}, {"contour", {{"compositing", "blend"}}}}})}},
                       LocalMode::Contour),
              HasSubstr("objects[0].contour.compositing"));
  // A clipped part in dvr, and objects made from the labels in the default dvr mode.
  const json dvr_part = {{"normal", {0, 0, 1}}, {"clipped", {{"mode", "dvr"}}}};
  EXPECT_THAT(error_of({{"global", "mip"}, {"objects", json::array({mip})}, {"clip_planes", {dvr_part}}}),
              HasSubstr("clip_planes[0].clipped.mode"));
  EXPECT_THAT(error_of({{"global", "mip"}}), HasSubstr("test-scene.json: global"));

  // Accepted: maxima of one quantity (hidden objects give no representative), and any mix
  // under global dvr.
  auto parses = [](const json& fields, LocalMode default_mode = LocalMode::Dvr) {
    const Scene s = test::inline_scene(fields, default_mode == LocalMode::Contour ? "contour" : "twolevel");
    return parse_twolevel_scene(s, default_mode).styles.size();
  };
  const json hidden_dvr = {{"label", 3}, {"mode", "dvr"}, {"visible", false}};
  EXPECT_EQ(parses({{"global", "mip"}, {"objects", json::array({mip, {{"label", 2}, {"mode", "lmip"}}, hidden_dvr})}}), 3u);
  EXPECT_EQ(parses({{"global", "mip"}, {"contour", {{"compositing", "mip-depth"}}}}, LocalMode::Contour), 1u);
  EXPECT_EQ(parses({{"global", "dvr"}, {"objects", json::array({mip, {{"label", 2}, {"mode", "dvr"}}})}}), 2u);
}

TEST(TwoLevelBadInput, ZeroOrNegativeStep) {
  for (double step : {0.0, -0.5}) {
    const Scene s = test::inline_scene({{"step", step}});
    EXPECT_THAT(input_error([&] { parse_twolevel_scene(s, LocalMode::Dvr); }), HasSubstr("step"));
  }
}

TEST(TwoLevelBadInput, OrthographicCameraInsideTheVolume) {
  const Scene s = test::inline_scene({{"camera", {{"projection", "orthographic"}, {"distance", 0.5}}}});
  EXPECT_THAT(input_error([&] { parse_twolevel_scene(s, LocalMode::Dvr); }), HasSubstr("camera.distance"));
  const Scene inside_perspective = test::inline_scene({{"camera", {{"projection", "perspective"}, {"distance", 0.5}}}});
  EXPECT_NO_THROW(parse_twolevel_scene(inside_perspective, LocalMode::Dvr));
}

TEST(TwoLevelBadInput, ImageSize) {
  for (const json& size : {json{0, 10}, json{20000, 10}})
    EXPECT_THAT(input_error([&] { test::inline_scene({{"image", size}}); }), HasSubstr("image"));
}

TEST(TwoLevelBadInput, UnknownFieldsOfAClipPlaneOrObject) {
  const Scene s = test::inline_scene({{"clip_planes", {{{"normal", {0, 0, 0}}}}}});
  EXPECT_THAT(input_error([&] { parse_twolevel_scene(s, LocalMode::Dvr); }), HasSubstr("clip_planes[0].normal"));
  const Scene twice = test::inline_scene({{"objects", json::array({{{"label", 1}}, {{"label", 1}}})}});
  EXPECT_THAT(input_error([&] { parse_twolevel_scene(twice, LocalMode::Dvr); }), HasSubstr("objects[1].label"));
}

std::unique_ptr<Variant> prepared(const json& fields) {
  auto v = VariantRegistry::find("twolevel", "reference").create();
  v->prepare(test::inline_scene(fields), RenderSettings{1});
  return v;
}

TEST(TwoLevelBadInput, LabelVolumeOfOtherDimensions) {
  const std::string e = input_error([] {
    prepared({{"dataset", "phantom-spheres:size=20"}, {"labels", "phantom-labels:size=16"}, {"image", {8, 8}}});
  });
  EXPECT_THAT(e, HasSubstr("labels"));
  EXPECT_THAT(e, HasSubstr("16x16x16"));
}

TEST(TwoLevelBadInput, AbsentLabelWarnsAndTheRestRenders) {
  testing::internal::CaptureStderr();
  auto v = prepared({{"dataset", "phantom-spheres:size=24"},
                     {"labels", "phantom-labels:size=24"},
                     {"image", {16, 16}},
                     {"objects", json::array({{{"label", 1}, {"mode", "mip"}}, {{"label", 9}, {"mode", "dvr"}}})}});
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_THAT(err, HasSubstr("objects[1].label"));
  EXPECT_THAT(err, HasSubstr("label 9"));
  const RenderOutput out = v->render();
  float alpha = 0;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) alpha += out.image.rgba(x, y)[3];
  EXPECT_GT(alpha, 0.5f);
  EXPECT_EQ(out.counters.at("rays"), 256);
}

}  // namespace
}  // namespace fcv

namespace fcv {
namespace {

// Every example scene of scenes/twolevel/ parses, loads its data and renders a non-empty image.
TEST(TwoLevelExampleScenes, RenderNonEmpty) {
  const auto rendered = test::render_example_scenes("twolevel");
  EXPECT_GE(rendered.size(), 4u);
  for (const auto& [name, alpha] : rendered) EXPECT_GT(alpha, 40.0) << name;
}

}  // namespace
}  // namespace fcv
