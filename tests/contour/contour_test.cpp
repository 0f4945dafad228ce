// Contour rendering (thesis ch. 3) in the two-level reference: the intensity of eq. (3.2)
// on analytic shapes, its projections, level lines, and the contour technique's variant.
#include "core/registry.h"
#include "tests/twolevel/twolevel_test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace fcv {
namespace {

using nlohmann::json;
using test::make_caster;
using test::make_volume;
using test::ray_through;

double logistic(double x) { return 1.0 / (1.0 + std::exp(-x)); }

// A ball of radius R with a soft edge of width w: |grad| peaks (1 / 4w) on the sphere r = R.
constexpr double kRadius = 12, kEdge = 1.2;
std::shared_ptr<Volume> soft_ball() {
  return make_volume({41, 41, 41}, [](const Eigen::Vector3d& p) { return logistic((kRadius - p.norm()) / kEdge); });
}

json contour_object(double exponent, const std::string& compositing = "mip", double lmip_threshold = 0.3) {
  return json::array({{{"label", 1},
                       {"contour",
                        {{"surfaceness", {0.0, 1 / (4 * kEdge)}},
                         {"surfaceness_units", "absolute"},
                         {"exponent", exponent},
                         {"compositing", compositing},
                         {"lmip_threshold", lmip_threshold}}}}});
}

// MIP of I along rays at impact distance b = 0 .. 18 from the centre of a ball.
std::vector<std::pair<double, double>> contour_profile(const std::shared_ptr<Volume>& volume, double exponent,
                                                       double surfaceness_hi) {
  json objects = contour_object(exponent);
  objects[0]["contour"]["surfaceness"] = {0.0, surfaceness_hi};
  const auto caster = make_caster({{"gradient", "central"}, {"objects", objects}}, volume,
                                  test::uniform_labels(volume->grid), LocalMode::Contour);
  std::vector<std::pair<double, double>> profile;
  for (double b = 0; b <= 18; b += 0.25)
    profile.push_back({b, caster.cast(ray_through({-30, b, 0.3}, {1, 0, 0})).representatives.at(0).value});
  return profile;
}

// Extent of the impact distances where I exceeds `fraction` of its peak.
double width_above(const std::vector<std::pair<double, double>>& profile, double fraction) {
  double peak = 0;
  for (const auto& [b, i] : profile) peak = std::max(peak, i);
  double width = 0;
  for (const auto& [b, i] : profile)
    if (i > fraction * peak) width += 0.25;
  return width;
}

TEST(ContourIntensity, PeaksWhereTheGradientIsPerpendicularToTheView) {
  ContourStyle c;
  c.surfaceness = {0.0, 1.0};
  c.relative = false;
  c.exponent = 4;
  const Eigen::Vector3d view(1, 0, 0);
  EXPECT_DOUBLE_EQ(contour_intensity(c, {0, 0.5, 0}, view), 0.5);     // perpendicular: I = g
  EXPECT_DOUBLE_EQ(contour_intensity(c, {-2, 0, 0}, view), 0.0);      // facing the viewer
  EXPECT_NEAR(contour_intensity(c, {1, 1, 0}, view), std::pow(1 - std::sqrt(0.5), 4), 1e-15);

  const auto profile = contour_profile(soft_ball(), 4, 1 / (4 * kEdge));
  const auto peak = *std::max_element(profile.begin(), profile.end(),
                                      [](const auto& a, const auto& b) { return a.second < b.second; });
  EXPECT_NEAR(peak.first, kRadius, 1.0) << "the silhouette of the ball";
  EXPECT_GT(peak.second, 0.8);
  for (const auto& [b, i] : profile)
    if (b < 0.5 * kRadius) {
      EXPECT_LT(i, 0.1) << "b = " << b << ": the ball's front faces the viewer";
    }
}

// A ball with a shell of constant gradient magnitude 1/5 between r = 9 and r = 14 (g = 1 in
// it): rays through the shell see a perpendicular gradient (I = 1); inside r < 9 only the
// shell's inner wall at an angle, I = s, which falls off faster for a larger exponent.
TEST(ContourIntensity, RaisingTheExponentNarrowsTheContour) {
  const auto shell = make_volume({41, 41, 41}, [](const Eigen::Vector3d& p) { return std::clamp((14 - p.norm()) / 5, 0.0, 1.0); });
  const auto n2 = contour_profile(shell, 2, 0.1), n8 = contour_profile(shell, 8, 0.1);
  const double wide = width_above(n2, 0.02), narrow = width_above(n8, 0.02);
  EXPECT_LT(narrow, wide - 2.0);
  EXPECT_GT(narrow, 5.0) << "the shell itself stays";
  double inner2 = 0, inner8 = 0;  // I inside the inner wall, b in [3, 7]
  for (std::size_t k = 0; k < n2.size(); ++k)
    if (n2[k].first >= 3 && n2[k].first <= 7) inner2 += n2[k].second, inner8 += n8[k].second;
  EXPECT_LT(inner8, 0.25 * inner2);
}

// Two walls perpendicular to x, the far one twice as steep: along an oblique ray, I has a
// local maximum at each wall, the larger at the far one.
std::shared_ptr<Volume> two_walls() {
  return make_volume({41, 41, 9}, [](const Eigen::Vector3d& p) {
    return 0.5 * logistic((p.x() + 6) / 1.5) + 1.0 * logistic((p.x() - 6) / 1.5);
  });
}

json wall_object(const std::string& compositing, double lmip_threshold = 0.1) {
  return json::array({{{"label", 1},
                       {"contour",
                        {{"surfaceness", {0.0, 1 / 6.0}},
                         {"surfaceness_units", "absolute"},
                         {"exponent", 1},
                         {"compositing", compositing},
                         {"lmip_threshold", lmip_threshold},
                         {"depth_cue", 0.8}}}}});
}

TEST(ContourProjection, LmipReturnsTheFirstLocalMaximumNotTheGlobalOne) {
  const auto volume = two_walls();
  const Ray ray = ray_through({-20, -20, 0.2}, {1, 1, 0});
  auto wall_x = [&](const Representative& r) { return ray.origin.x() + r.t_hit * ray.dir.x(); };
  const auto lmip = make_caster({{"objects", wall_object("lmip")}}, volume, test::uniform_labels(volume->grid),
                                LocalMode::Contour);
  const auto mip = make_caster({{"objects", wall_object("mip")}}, volume, test::uniform_labels(volume->grid),
                               LocalMode::Contour);
  const Representative first = lmip.cast(ray).representatives.at(0), global = mip.cast(ray).representatives.at(0);
  const double s = 1 - std::sqrt(0.5);  // (1 - |n.V|)^1 for the 45 degree ray
  EXPECT_NEAR(wall_x(first), -6, 0.6);
  EXPECT_NEAR(first.value, 0.5 * s, 0.03);
  EXPECT_NEAR(wall_x(global), 6, 0.6);
  EXPECT_NEAR(global.value, s, 0.03);
}

TEST(ContourProjection, DepthCueingWeakensTheFarContour) {
  // Equal walls: plain MIP sees the same intensity at both; depth cueing prefers the near one.
  const auto volume = make_volume({41, 41, 9}, [](const Eigen::Vector3d& p) {
    return logistic((p.x() + 6) / 1.5) + logistic((p.x() - 6) / 1.5);
  });
  const Ray ray = ray_through({-20, -20, 0.2}, {1, 1, 0});
  const auto cued = make_caster({{"objects", wall_object("mip-depth")}}, volume, test::uniform_labels(volume->grid),
                                LocalMode::Contour);
  const auto plain = make_caster({{"objects", wall_object("mip")}}, volume, test::uniform_labels(volume->grid),
                                 LocalMode::Contour);
  const Representative c = cued.cast(ray).representatives.at(0), p = plain.cast(ray).representatives.at(0);
  EXPECT_NEAR(ray.origin.x() + c.t_hit * ray.dir.x(), -6, 0.6);
  EXPECT_LT(c.value, p.value);
}

TEST(ContourLevelLines, SeparateChannelThatScaleZeroSwitchesOff) {
  const auto volume = soft_ball();
  auto with_levels = [&](double scale) {
    json objects = contour_object(4);
    objects[0]["color"] = {1, 1, 1};
    objects[0]["contour"]["level_lines"] = {{"axis", "z"}, {"every", 5}, {"color", {0, 0, 1}}, {"scale", scale}};
    return make_caster({{"objects", objects}}, volume, test::uniform_labels(volume->grid), LocalMode::Contour);
  };
  json plain_objects = contour_object(4);
  plain_objects[0]["color"] = {1, 1, 1};
  const auto none = make_caster({{"objects", plain_objects}}, volume, test::uniform_labels(volume->grid),
                                LocalMode::Contour);
  // A ray in the level slab z = 0 (index z = 20 is a multiple of 5), crossing the ball's front.
  const Ray ray = ray_through({-30, 3, 0}, {1, 0, 0});
  const Rgba off = with_levels(0).cast(ray).pixel, on = with_levels(1).cast(ray).pixel, plain = none.cast(ray).pixel;
  EXPECT_LT((off - plain).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(on[2] - on[0], 0.3) << "the level channel's blue";
}

TEST(ContourBlend, OpacityModulatedBlendingIsFrontToBack) {
  const auto volume = soft_ball();
  json objects = contour_object(2, "blend");
  objects[0]["contour"]["blend_scale"] = 0.5;
  const auto caster = make_caster({{"objects", objects}}, volume, test::uniform_labels(volume->grid), LocalMode::Contour);
  const Rgba silhouette = caster.cast(ray_through({-30, kRadius, 0.3}, {1, 0, 0})).pixel;
  const Rgba centre = caster.cast(ray_through({-30, 0.2, 0.3}, {1, 0, 0})).pixel;
  EXPECT_GT(silhouette[3], 0.3);
  EXPECT_LT(silhouette[3], 1.0);
  EXPECT_LT(centre[3], 0.1 * silhouette[3]);
}

TEST(ContourScene, ObjectsDefaultToContourWithRegressionGradients) {
  const Scene contour = test::inline_scene({}, "contour");
  const TwoLevelScene c = parse_twolevel_scene(contour, LocalMode::Contour);
  EXPECT_EQ(c.gradient, GradientEstimator::LinearRegression);
  EXPECT_EQ(c.styles.at(0).mode, LocalMode::Contour);
  const Scene twolevel = test::inline_scene({});
  EXPECT_EQ(parse_twolevel_scene(twolevel, LocalMode::Dvr).gradient, GradientEstimator::CentralDifference);
}

TEST(ContourScene, ReferenceVariantRendersAProceduralVolume) {
  auto v = VariantRegistry::find("contour", "reference").create();
  v->prepare(test::inline_scene({{"dataset", "gaussian-blob:size=24,sigma=5"}, {"image", {21, 17}}}, "contour"),
             RenderSettings{2});
  const RenderOutput out = v->render();
  ASSERT_EQ(out.image.width, 21);
  float sum = 0, centre = out.image.rgba(10, 8)[3];  // the ray through the blob's centre
  for (float x : out.image.pixels) sum += x;
  EXPECT_GT(sum, 1.0f);
  EXPECT_LT(centre, 0.05f) << "along the central ray the gradient is parallel to the view: no contour";
}

}  // namespace
}  // namespace fcv

namespace fcv {
namespace {

// Every example scene of scenes/contour/ parses, loads its data and renders a non-empty image.
TEST(ContourExampleScenes, RenderNonEmpty) {
  const auto rendered = test::render_example_scenes("contour");
  EXPECT_GE(rendered.size(), 3u);
  for (const auto& [name, alpha] : rendered) EXPECT_GT(alpha, 40.0) << name;
}

}  // namespace
}  // namespace fcv
