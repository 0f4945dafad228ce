// The scatterplot view (reference/flowfc/scatterplot.h): a point's disc at its hand-computed
// pixel with the disc's exact area, the DOI colour and drawing order (high DOI on top), the
// brushes' outlines where their regions lie, and bad fields naming file and field.
#include "core/brush.h"
#include "core/error.h"
#include "reference/flowfc/scatterplot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace fcv::test::scatterplot_test {
namespace {

using nlohmann::json;
using flowfc::ScatterplotView;
constexpr double kPi = 3.14159265358979323846;

// x and y on [0, 10]; "label" a text column.
Table points(std::vector<double> x, std::vector<double> y) {
  Table t;
  t.name = "points";
  t.columns.push_back({"x", true, std::move(x), {}});
  t.columns.push_back({"y", true, std::move(y), {}});
  std::vector<std::string> labels(t.columns[0].values.size(), "p");
  t.columns.push_back({"label", false, {}, labels});
  return t;
}

ScatterplotView view_of(const Table& t, const json& scene, int w = 200, int h = 200) {
  return flowfc::parse_scatterplot(JsonFields(scene, "scene.json"), t, w, h);
}

const json kUnitRanges = {{"scatterplot", {{"x", "x"}, {"y", "y"}, {"x_range", {0, 10}}, {"y_range", {0, 10}}}}};

TEST(Scatterplot, PointLandsOnItsHandComputedPixelWithTheDiscsArea) {
  const Table t = points({5}, {2.5});
  const ScatterplotView v = view_of(t, kUnitRanges);
  const auto l = flowfc::scatterplot_layout(v);
  // 200 x 200: frame [26, 192] x [14, 178] (13 %, 4 %, 7 %, 11 % margins), inset 3 px
  EXPECT_EQ(l.left, 26);
  EXPECT_EQ(l.right, 192);
  EXPECT_EQ(l.top, 14);
  EXPECT_EQ(l.bottom, 178);
  // x: 26 + 3 + 0.5 (192 - 26 - 6) = 109; y: 178 - 3 - 0.25 (178 - 14 - 6) = 135.5
  const auto p = flowfc::scatterplot_pixel(v, l, 5, 2.5);
  EXPECT_DOUBLE_EQ(p[0], 109);
  EXPECT_DOUBLE_EQ(p[1], 135.5);
  const Image img = flowfc::render_scatterplot_reference(v, t, {1.0}, nullptr);
  const auto red = flowfc::scatterplot_colour(1);
  // the pixel [108, 109] x [135, 136] lies within the octagon's inradius (1.95 px): fully covered
  for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(img.at(108, 135)[c], red[std::size_t(c)]) << "channel " << c;
  EXPECT_FLOAT_EQ(img.at(108, 135)[3], 1.0f);
  // 5 px away: the black background
  EXPECT_FLOAT_EQ(img.at(114, 135)[0], 0.0f);
  EXPECT_FLOAT_EQ(img.at(108, 141)[0], 0.0f);
  // the disc's coverage summed over its window is the disc's area pi r^2 (the octagon of that area)
  double area = 0;
  for (int y = 128; y < 144; ++y)
    for (int x = 101; x < 117; ++x) area += img.at(x, y)[0] / red[0];
  EXPECT_NEAR(area, kPi * flowfc::kScatterplotPointRadius * flowfc::kScatterplotPointRadius, 1e-4);
}

TEST(Scatterplot, HighDoiIsDrawnOnTopWhateverTheRowOrder) {
  const auto red = flowfc::scatterplot_colour(1), grey = flowfc::scatterplot_colour(0);
  EXPECT_NEAR(flowfc::scatterplot_colour(0.5)[0], 0.5 * (red[0] + grey[0]), 1e-6);
  EXPECT_GT(red[0], grey[0]);
  EXPECT_LT(red[1], grey[1]);
  // two points at one place, the focus first in the table, then last
  for (const bool focus_first : {true, false}) {
    const Table t = points({5, 5}, {2.5, 2.5});
    const std::vector<double> doi = focus_first ? std::vector<double>{1, 0} : std::vector<double>{0, 1};
    const Image img = flowfc::render_scatterplot_reference(view_of(t, kUnitRanges), t, doi, nullptr);
    EXPECT_FLOAT_EQ(img.at(108, 135)[0], red[0]) << "focus first: " << focus_first;
    EXPECT_FLOAT_EQ(img.at(108, 135)[1], red[1]) << "focus first: " << focus_first;
  }
  // negative control: both in context
  const Table t = points({5, 5}, {2.5, 2.5});
  const Image img = flowfc::render_scatterplot_reference(view_of(t, kUnitRanges), t, {0, 0}, nullptr);
  EXPECT_FLOAT_EQ(img.at(108, 135)[0], grey[0]);
}

TEST(Scatterplot, BrushRegionsAreOutlined) {
  const Table t = points({1}, {1});
  const ScatterplotView v = view_of(t, kUnitRanges);
  const auto l = flowfc::scatterplot_layout(v);
  const AxisView axes = default_axis_view(t);
  // a lasso triangle on (x, y) and a range brush on x
  const json doc = {{"brushes", json::array({{{"name", "l"}, {"type", "lasso"}, {"axes", {"x", "y"}}, {"polygon", {{2, 2}, {8, 2}, {2, 8}}}},
                                             {{"name", "r"}, {"type", "range"}, {"axis", "x"}, {"range", {9, 9.5}}},
                                             {{"type", "or"}, {"of", {"l", "r"}}}})}};
  const BrushSet b = parse_brushes(doc, "b.json", t, axes);
  const Image img = flowfc::render_scatterplot_reference(v, t, {0}, &b);
  const Image none = flowfc::render_scatterplot_reference(v, t, {0}, nullptr);
  auto lit = [](const Image& im, double x, double y) { return im.at(int(std::floor(x)), int(std::floor(y)))[1] > 0.3f; };
  // the lasso's bottom edge y = 2 at x = 5, the range's line x = 9 at y = 5: outline colour (green > 0.3)
  const auto edge = flowfc::scatterplot_pixel(v, l, 5, 2), line = flowfc::scatterplot_pixel(v, l, 9, 5);
  const auto inside = flowfc::scatterplot_pixel(v, l, 3, 3);
  EXPECT_TRUE(lit(img, edge[0], edge[1]));
  EXPECT_TRUE(lit(img, line[0], line[1]));
  EXPECT_FALSE(lit(img, inside[0], inside[1]));
  // negative control: without brushes nothing is there
  EXPECT_FALSE(lit(none, edge[0], edge[1]));
  EXPECT_FALSE(lit(none, line[0], line[1]));
  // a lasso on (y, x) is drawn swapped: its edge x = 2 (as y) shows where y = 2 ... at x = 5 again
  const json swapped = {{"brushes", json::array({{{"type", "lasso"}, {"axes", {"y", "x"}}, {"polygon", {{2, 2}, {8, 2}, {2, 8}}}}})}};
  const BrushSet bs = parse_brushes(swapped, "s.json", t, axes);
  const Image img_s = flowfc::render_scatterplot_reference(v, t, {0}, &bs);
  const auto swapped_edge = flowfc::scatterplot_pixel(v, l, 2, 5);  // the edge y' = 2 is x = 2
  EXPECT_TRUE(lit(img_s, swapped_edge[0], swapped_edge[1]));
}

TEST(Scatterplot, DefaultsAndBadFieldsNameFileAndField) {
  const Table t = points({1, 3, 7}, {-2, 4, 4});
  const ScatterplotView v = view_of(t, json::object());
  EXPECT_EQ(v.x_name, "x");
  EXPECT_EQ(v.y_name, "y");
  EXPECT_EQ(v.x_lo, 1);
  EXPECT_EQ(v.x_hi, 7);
  EXPECT_EQ(v.y_lo, -2);
  EXPECT_EQ(v.y_hi, 4);
  auto expect_bad = [&](const json& scene, const std::string& field, const std::string& what, int w = 200) {
    try {
      view_of(t, scene, w, 200);
      ADD_FAILURE() << "accepted " << scene.dump();
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("scene.json"), std::string::npos) << m;
      EXPECT_NE(m.find(field), std::string::npos) << m;
      EXPECT_NE(m.find(what), std::string::npos) << m;
    }
  };
  expect_bad({{"scatterplot", {{"x", "nope"}}}}, "scatterplot.x", "unknown column 'nope'");
  expect_bad({{"scatterplot", {{"y", "label"}}}}, "scatterplot.y", "text column");
  expect_bad({{"scatterplot", {{"x_range", {3, 3}}}}}, "scatterplot.x_range", "lo < hi");
  expect_bad(json::object(), "image", "at least 64", 32);
}

}  // namespace
}  // namespace fcv::test::scatterplot_test
