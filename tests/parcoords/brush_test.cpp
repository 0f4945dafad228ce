// The brush language (core/brush.h): DOIs of hand-computed rows, names derived from parts, the
// angular brush's selected fraction on the procedural table against its closed form, the
// blocked evaluator against the row-wise reference, and every bad input naming file and field.
#include "core/brush.h"
#include "core/error.h"
#include "datasets/procedural.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace fcv::test {
namespace {

using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = 180.0 / 3.14159265358979323846;

// a, b numeric on [0, 10]; "name" a text column.
Table small_table() {
  Table t;
  t.name = "small";
  t.columns.push_back({"a", true, {0, 5, 10, 7, kNaN}, {}});
  t.columns.push_back({"b", true, {10, 0, 5, 7.5, 1}, {}});
  t.columns.push_back({"name", false, {}, {"r0", "r1", "r2", "r3", "r4"}});
  return t;
}

AxisView view_of(const Table& t, const json& scene) { return parse_axis_view(JsonFields(scene, "view.json"), t); }

std::vector<double> doi(const json& brushes, const Table& t, const AxisView& v) {
  const BrushSet b = parse_brushes(brushes, "brushes.json", t, v);
  std::vector<double> out;
  for (std::size_t r = 0; r < t.rows(); ++r) out.push_back(brush_doi_of_row(b, b.result, t, v, r));
  return out;
}

json one(const json& brush) { return {{"brushes", json::array({brush})}}; }

void expect_rows(const std::vector<double>& got, const std::vector<double>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-12) << "row " << i;
}

TEST(Brush, RangeBrushSharpAndSmooth) {
  const Table t = small_table();
  const AxisView v = default_axis_view(t);
  // a in [2, 6]: rows 0 5 10 7 NaN
  expect_rows(doi(one({{"type", "range"}, {"axis", "a"}, {"range", {2, 6}}}), t, v), {0, 1, 0, 0, 0});
  // widened by 100% of the width 4: linear falloff over 4 on each side
  expect_rows(doi(one({{"type", "range"}, {"axis", "a"}, {"range", {2, 6}}, {"smooth", 100}}), t, v), {0.5, 1, 0, 0.75, 0});
  // b in [0, 6], 50%: falloff 3
  expect_rows(doi(one({{"type", "range"}, {"axis", "b"}, {"range", {0, 6}}, {"smooth", 50}}), t, v), {0, 1, 1, 0.5, 1});
}

TEST(Brush, AngularBrushInTheNormalizedView) {
  const Table t = small_table();
  const AxisView v = default_axis_view(t);  // a, b on [0, 10] each
  // normalized a = 0, .5, 1, .7, NaN; b = 1, 0, .5, .75, .1; angle = atan(b - a)
  const std::vector<double> angle = {45, std::atan(-0.5) * kDeg, std::atan(-0.5) * kDeg, std::atan(0.05) * kDeg};
  EXPECT_NEAR(segment_angle_deg(0, 1), 45, 1e-12);
  expect_rows(doi(one({{"type", "angular"}, {"axes", {"a", "b"}}, {"angles", {0, 30}}}), t, v), {0, 0, 0, 1, 0});
  // 100% of the 30° width: falloff 30°
  expect_rows(doi(one({{"type", "angular"}, {"axes", {"a", "b"}}, {"angles", {0, 30}}, {"smooth", 100}}), t, v),
              {1 - 15.0 / 30, 1 + angle[1] / 30, 1 + angle[2] / 30, 1, 0});
  // the brush's axes name the gap in either order: the angle is the view's, left to right
  expect_rows(doi(one({{"type", "angular"}, {"axes", {"b", "a"}}, {"angles", {0, 30}}}), t, v), {0, 0, 0, 1, 0});
  // flipping b: b' = 0, 1, .5, .25 -> angles 0, atan(.5), atan(-.5), atan(-.45)
  const AxisView flipped = view_of(t, {{"axes", json::array({"a", {{"column", "b"}, {"flip", true}}})}});
  expect_rows(doi(one({{"type", "angular"}, {"axes", {"a", "b"}}, {"angles", {0, 30}}}), t, flipped), {1, 1, 0, 0, 0});
  // reordering the axes negates the angles: -45, 26.6, 26.6, -2.9
  const AxisView reordered = view_of(t, {{"axes", {"b", "a"}}});
  expect_rows(doi(one({{"type", "angular"}, {"axes", {"a", "b"}}, {"angles", {0, 30}}}), t, reordered), {0, 1, 1, 0, 0});
}

TEST(Brush, CompositesWithBothNorms) {
  const Table t = small_table();
  const AxisView v = default_axis_view(t);
  const json ra = {{"name", "ra"}, {"type", "range"}, {"axis", "a"}, {"range", {2, 6}}, {"smooth", 100}};  // .5 1 0 .75 0
  const json rb = {{"name", "rb"}, {"type", "range"}, {"axis", "b"}, {"range", {0, 6}}, {"smooth", 50}};   // 0 1 1 .5 1
  auto with = [&](const json& top) { return json{{"brushes", json::array({ra, rb, top})}}; };
  expect_rows(doi(with({{"type", "and"}, {"of", {"ra", "rb"}}}), t, v), {0, 1, 0, 0.5, 0});
  expect_rows(doi(with({{"type", "and"}, {"norm", "lukasiewicz"}, {"of", {"ra", "rb"}}}), t, v), {0, 1, 0, 0.25, 0});
  expect_rows(doi(with({{"type", "or"}, {"of", {"ra", "rb"}}}), t, v), {0.5, 1, 1, 0.75, 1});
  expect_rows(doi(with({{"type", "or"}, {"norm", "lukasiewicz"}, {"of", {"ra", "rb"}}}), t, v), {0.5, 1, 1, 1, 1});
  expect_rows(doi(with({{"type", "not"}, {"of", {"ra"}}}), t, v), {0.5, 0, 1, 0.25, 1});
  // a forward reference and an inline brush
  const json fwd = {{"brushes", json::array({{{"type", "and"}, {"of", json::array({"late", {{"type", "range"}, {"axis", "b"}, {"range", {0, 6}}}})}},
                                             {{"name", "late"}, {"type", "range"}, {"axis", "a"}, {"range", {4, 8}}}})},
                    {"doi", "(late AND b in [0, 6])"}};
  expect_rows(doi(fwd, t, v), {0, 1, 0, 0, 0});
}

TEST(Brush, NamesDeriveFromParts) {
  const Table t = small_table();
  const AxisView v = default_axis_view(t);
  const json doc = {{"brushes", json::array({{{"type", "range"}, {"axis", "a"}, {"range", {2, 6}}, {"smooth", 10}},
                                             {{"type", "angular"}, {"axes", {"b", "a"}}, {"angles", {-10, 30}}},
                                             {{"name", "x"}, {"type", "range"}, {"axis", "b"}, {"range", {0, 1}}},
                                             {{"type", "and"}, {"norm", "lukasiewicz"}, {"of", json::array({"x", {{"type", "not"}, {"of", {"x"}}}})}},
                                             {{"type", "or"}, {"of", {"x"}}}})}};
  const BrushSet b = parse_brushes(doc, "n.json", t, v);
  ASSERT_EQ(b.named.size(), 5u);
  EXPECT_EQ(b.node(b.named[0]).name, "a in [2, 6] ~10%");
  EXPECT_EQ(b.node(b.named[1]).name, "angle(a, b) in [-10, 30]");
  EXPECT_EQ(b.node(b.named[2]).name, "x");
  EXPECT_EQ(b.node(b.named[3]).name, "(x AND_L NOT x)");
  EXPECT_EQ(b.node(b.named[4]).name, "(x)");
  EXPECT_EQ(b.result, b.named[4]);  // the last brush by default
}

// P(alpha a + beta u <= t) for a, u independent uniform on [0, 1], alpha, beta > 0 (the
// trapezoidal distribution of a sum of two uniforms).
double sum_of_uniforms_cdf(double alpha, double beta, double t) {
  auto r2 = [](double x) { return x > 0 ? x * x : 0.0; };
  return (r2(t) - r2(t - alpha) - r2(t - beta) + r2(t - alpha - beta)) / (2 * alpha * beta);
}

TEST(Brush, AngularFractionMatchesTheProceduralTablesClosedForm) {
  const std::size_t rows = 200000;
  const Dataset ds = make_procedural("table", {{"rows", std::to_string(rows)}, {"dims", "3"}, {"mix", "0.5"}, {"seed", "3"}}, "test");
  const Table& t = *ds.table();
  const json unit = {{"column", "x0"}, {"range", {0, 1}}};
  auto fraction = [&](const json& scene, double t0, double t1) {
    const AxisView v = view_of(t, scene);
    const auto d = brush_doi(parse_brushes(one({{"type", "angular"}, {"axes", {"x0", "x1"}}, {"angles", {t0, t1}}}), "b.json", t, v), t, v, 2);
    double s = 0;
    for (double x : d) s += x;
    return s / double(rows);
  };
  const double tol = 5 * std::sqrt(0.25 / double(rows));  // five standard errors of a fraction
  // tan(theta) = x1 - x0 = 0.5 u1 - 0.5 x0 = -0.5 + 0.5 u1 + 0.5 (1 - x0)
  const json plain = {{"axes", json::array({unit, {{"column", "x1"}, {"range", {0, 1}}}})}};
  auto p_plain = [](double t0, double t1) {
    return sum_of_uniforms_cdf(0.5, 0.5, std::tan(t1 / kDeg) + 0.5) - sum_of_uniforms_cdf(0.5, 0.5, std::tan(t0 / kDeg) + 0.5);
  };
  EXPECT_NEAR(p_plain(0, 20), 0.5 - 0.5 * (1 - std::tan(20 / kDeg) / 0.5) * (1 - std::tan(20 / kDeg) / 0.5), 1e-12);  // triangular form
  for (auto [t0, t1] : {std::pair{0.0, 20.0}, {-10.0, 10.0}, {-25.0, -5.0}, {-60.0, 60.0}}) EXPECT_NEAR(fraction(plain, t0, t1), p_plain(t0, t1), tol) << t0;
  // flipping x1: tan = 1 - x1 - x0 = 1 - 1.5 x0 - 0.5 u1 = -1 + 1.5 (1 - x0) + 0.5 (1 - u1)
  const json flip = {{"axes", json::array({unit, {{"column", "x1"}, {"range", {0, 1}}, {"flip", true}}})}};
  auto p_flip = [](double t0, double t1) {
    return sum_of_uniforms_cdf(1.5, 0.5, std::tan(t1 / kDeg) + 1) - sum_of_uniforms_cdf(1.5, 0.5, std::tan(t0 / kDeg) + 1);
  };
  EXPECT_NEAR(fraction(flip, 0, 20), p_flip(0, 20), tol);
  EXPECT_NEAR(fraction(flip, -40, 0), p_flip(-40, 0), tol);
  // negative control: the flip changes the answer by far more than the tolerance
  EXPECT_GT(std::abs(p_flip(0, 20) - p_plain(0, 20)), 20 * tol);
  EXPECT_GT(std::abs(fraction(flip, 0, 20) - p_plain(0, 20)), 10 * tol);
}

TEST(Brush, BlockedEvaluatorEqualsRowWiseBitForBit) {
  const Dataset ds = make_procedural("table", {{"rows", "20000"}, {"dims", "4"}, {"nan", "0.02"}, {"seed", "11"}}, "test");
  const Table& t = *ds.table();
  const AxisView v = view_of(t, {{"axes", json::array({"x0", {{"column", "x1"}, {"flip", true}, {"scale", 0.8}, {"pan", 0.1}}, "x2", "x3"})}});
  const json doc = {{"brushes", json::array({{{"name", "r"}, {"type", "range"}, {"axis", "x2"}, {"range", {0.3, 0.6}}, {"smooth", 40}},
                                             {{"name", "g"}, {"type", "angular"}, {"axes", {"x0", "x1"}}, {"angles", {-20, 35}}, {"smooth", 30}},
                                             {{"name", "h"}, {"type", "range"}, {"axis", "x3"}, {"range", {0.1, 0.5}}, {"smooth", 20}},
                                             {{"type", "or"}, {"norm", "lukasiewicz"},
                                              {"of", json::array({{{"type", "and"}, {"norm", "lukasiewicz"}, {"of", {"r", "g"}}}, {{"type", "not"}, {"of", {"h"}}}})}}})}};
  const BrushSet b = parse_brushes(doc, "b.json", t, v);
  const auto one_thread = brush_doi(b, t, v, 1), two_threads = brush_doi(b, t, v, 2);
  std::size_t fractional = 0;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const double ref = brush_doi_of_row(b, b.result, t, v, r);
    ASSERT_EQ(one_thread[r], ref) << "row " << r;
    ASSERT_EQ(two_threads[r], ref) << "row " << r;
    ASSERT_GE(ref, 0.0);
    ASSERT_LE(ref, 1.0);
    fractional += ref > 0 && ref < 1;
  }
  EXPECT_GT(fractional, t.rows() / 20);  // the case exercises the smooth parts
  // negative control: another node's column differs
  EXPECT_NE(brush_doi(b, t, v, 1, b.find("r")), one_thread);
}

TEST(Brush, MappingsPlaceAxes) {
  Table t;
  t.columns.push_back({"p", true, {2, 4, 10}, {}});
  t.columns.push_back({"q", true, {-5, 0, 5}, {}});
  const AxisView mm = view_of(t, json::object());
  EXPECT_EQ(mm.axes[0].lo, 2);
  EXPECT_EQ(mm.axes[0].hi, 10);
  // common zero: h = max(0, 5/10) = 0.5; p spans [-10, 10] (s = max(0, 10/0.5)), q [-5, 5]
  const AxisView cz = view_of(t, {{"mapping", "common-zero"}});
  EXPECT_DOUBLE_EQ(cz.axes[0].normalized(0), 0.5);
  EXPECT_DOUBLE_EQ(cz.axes[1].normalized(0), 0.5);
  EXPECT_DOUBLE_EQ(cz.axes[0].normalized(10), 1);
  EXPECT_DOUBLE_EQ(cz.axes[1].normalized(-5), 0);
  const AxisView cr = view_of(t, {{"mapping", "common-range"}});
  EXPECT_EQ(cr.axes[0].lo, -5);
  EXPECT_EQ(cr.axes[1].hi, 10);
  // a constant column sits mid-axis; NaN stays NaN
  Table c;
  c.columns.push_back({"k", true, {3, 3}, {}});
  c.columns.push_back({"m", true, {1, kNaN}, {}});
  const AxisView cv = view_of(c, json::object());
  EXPECT_EQ(cv.axes[0].normalized(3), 0.5);
  EXPECT_TRUE(std::isnan(cv.axes[1].normalized(kNaN)));
}

// Bad input: InputError whose message names the file, the field and what was expected.
void expect_bad(const json& doc, const std::string& field, const std::string& what) {
  const Table t = small_table();
  const AxisView v = default_axis_view(t);
  try {
    parse_brushes(doc, "bad_brushes.json", t, v);
    ADD_FAILURE() << "accepted " << doc.dump();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad_brushes.json"), std::string::npos) << m;
    EXPECT_NE(m.find(field), std::string::npos) << m;
    EXPECT_NE(m.find(what), std::string::npos) << m;
  }
}

TEST(Brush, BadInputNamesFileAndField) {
  expect_bad(one({{"type", "range"}, {"axis", "weight"}, {"range", {0, 1}}}), "brushes[0].axis", "unknown column 'weight'");
  expect_bad(one({{"type", "range"}, {"axis", "name"}, {"range", {0, 1}}}), "brushes[0].axis", "text column");
  expect_bad(one({{"type", "range"}, {"axis", "a"}, {"range", {0, 1}}, {"smooth", -5}}), "brushes[0].smooth", ">= 0");
  expect_bad(one({{"type", "angular"}, {"axes", {"a", "b"}}, {"angles", {-90, 10}}}), "brushes[0].angles", "-90 < t0");
  expect_bad(one({{"type", "angular"}, {"axes", {"a", "b"}}, {"angles", {10, 95}}}), "brushes[0].angles", "< 90");
  expect_bad(one({{"type", "and"}, {"of", json::array()}}), "brushes[0].of", "empty composite");
  expect_bad(one({{"type", "and"}, {"of", {"nobody"}}}), "brushes[0].of[0]", "unknown brush 'nobody'");
  expect_bad({{"brushes", json::array({{{"name", "p"}, {"type", "and"}, {"of", {"q"}}}, {{"name", "q"}, {"type", "or"}, {"of", {"p"}}}})}},
             "brushes[", "cyclic composite");
  expect_bad(one({{"name", "self"}, {"type", "not"}, {"of", {"self"}}}), "brushes[0]", "cyclic composite");
  expect_bad({{"brushes", json::array()}}, "brushes", "at least one brush");
  expect_bad({{"brushes", json::array({{{"type", "range"}, {"axis", "a"}, {"range", {0, 1}}}})}, {"doi", "zz"}}, "doi", "no brush named 'zz'");
  // non-adjacent axes: a, b, a2 view where the brush names a and a2
  Table t = small_table();
  t.columns.push_back({"c", true, {1, 2, 3, 4, 5}, {}});
  const AxisView v = view_of(t, {{"axes", {"a", "b", "c"}}});
  try {
    parse_brushes(one({{"type", "angular"}, {"axes", {"a", "c"}}, {"angles", {0, 10}}}), "bad_brushes.json", t, v);
    ADD_FAILURE() << "accepted an angular brush between non-adjacent axes";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad_brushes.json: brushes[0].axes: an angular brush needs two adjacent axes"), std::string::npos) << e.what();
  }
  // the view: a text column on an axis, an unknown column, too few axes
  EXPECT_THROW(view_of(t, {{"axes", {"a", "name"}}}), InputError);
  EXPECT_THROW(view_of(t, {{"axes", {"a", "nope"}}}), InputError);
  EXPECT_THROW(view_of(t, {{"axes", {"a"}}}), InputError);
  // negative control: a good brush is accepted
  EXPECT_NO_THROW(parse_brushes(one({{"type", "angular"}, {"axes", {"a", "b"}}, {"angles", {0, 10}}}), "good.json", t, v));
}

TEST(ProceduralTable, ChainAndParameters) {
  const Dataset ds = make_procedural("table:rows=1000,dims=4,mix=0.25,text=1", {}, "test");
  const Table& t = *ds.table();
  ASSERT_EQ(t.columns.size(), 5u);
  EXPECT_EQ(t.columns[4].name, "id");
  EXPECT_FALSE(t.columns[4].numeric);
  EXPECT_EQ(t.columns[4].text[7], "row7");
  const ProceduralTable p = procedural_table_from_params({{"rows", "1000"}, {"dims", "4"}, {"mix", "0.25"}, {"text", "1"}});
  for (std::size_t r = 0; r < 1000; r += 97) {
    EXPECT_EQ(t.columns[0].values[r], p.uniform(0, r));
    EXPECT_DOUBLE_EQ(t.columns[1].values[r], 0.75 * t.columns[0].values[r] + 0.25 * p.uniform(1, r));
    EXPECT_DOUBLE_EQ(t.columns[2].values[r], 1 - (0.75 * t.columns[1].values[r] + 0.25 * p.uniform(2, r)));
  }
  EXPECT_EQ(ds.name, "table:rows=1000,dims=4,mix=0.25,seed=1,nan=0,text=1,distinct=0,jitter=0,constant=0");
  EXPECT_THROW(make_procedural("table:rows=0", {}, "test"), InputError);
  EXPECT_THROW(make_procedural("table:dim=3", {}, "test"), InputError);
  EXPECT_THROW(make_procedural("table:mix=2", {}, "test"), InputError);
}

// ---- the lasso brush (brush.h's grammar: even-odd inside, Euclidean falloff in the polygon's
// normalized bounding box, f = P % of sqrt(2))

// x, y: an interior point, a vertex, a point on an edge, two points off the hypotenuse, a far
// point, NaN in either column.
Table lasso_table() {
  Table t;
  t.name = "lasso";
  t.columns.push_back({"x", true, {2, 0, 5, 10, 7, 20, kNaN, 3}, {}});
  t.columns.push_back({"y", true, {2, 10, 0, 5, 7.5, 20, 1, kNaN}, {}});
  return t;
}

json lasso(const json& polygon, double smooth) {
  return one({{"type", "lasso"}, {"axes", {"x", "y"}}, {"polygon", polygon}, {"smooth", smooth}});
}

TEST(Brush, LassoInsideOnTheBoundaryAndOnTheRamp) {
  const Table t = lasso_table();
  const AxisView v = default_axis_view(t);
  const json triangle = {{0, 0}, {10, 0}, {0, 10}};  // u + v <= 1 in the normalized box [0, 10]^2
  expect_rows(doi(lasso(triangle, 0), t, v), {1, 1, 1, 0, 0, 0, 0, 0});
  // smooth 50: f = 0.5 sqrt(2); (10, 5) lies 0.5 / sqrt(2) from the hypotenuse (DOI 1/2), (7, 7.5)
  // 0.45 / sqrt(2) (DOI 0.55); (20, 20) far beyond f
  expect_rows(doi(lasso(triangle, 50), t, v), {1, 1, 1, 0.5, 0.55, 0, 0, 0});
  // the normalization is per axis by the polygon's box: the triangle stretched 10x along y
  // (box [0, 10] x [0, 100]) with the points stretched alike gives the same DOIs
  Table tall = t;
  for (double& y : tall.columns[1].values) y *= 10;
  expect_rows(doi(lasso({{0, 0}, {10, 0}, {0, 100}}, 50), tall, default_axis_view(tall)), {1, 1, 1, 0.5, 0.55, 0, 0, 0});
  // the name derives from its parts
  const BrushSet b = parse_brushes(lasso(triangle, 50), "l.json", t, v);
  EXPECT_EQ(b.node(b.result).name, "lasso(x, y) of 3 vertices ~50%");
}

TEST(Brush, LassoEvenOddRuleOnConcaveAndSelfIntersectingPolygons) {
  Table t;
  // an L: (2, 8) in its upright bar, (7, 7) in the notch, 3 (0.3 normalized) from the two notch edges
  t.columns.push_back({"x", true, {2, 7, 8}, {}});
  t.columns.push_back({"y", true, {8, 7, 2}, {}});
  const AxisView v = default_axis_view(t);
  const json l_shape = {{0, 0}, {10, 0}, {10, 4}, {4, 4}, {4, 10}, {0, 10}};
  expect_rows(doi(lasso(l_shape, 0), t, v), {1, 0, 1});
  expect_rows(doi(lasso(l_shape, 50), t, v), {1, 1 - 0.3 / (0.5 * std::sqrt(2.0)), 1});
  // a pentagram: its tips are inside, its central pentagon is crossed twice (even-odd: outside)
  json star = json::array();
  const double kPi = 3.14159265358979323846;
  for (int k = 0; k < 5; ++k) star.push_back({std::cos(kPi / 2 + k * 4 * kPi / 5), std::sin(kPi / 2 + k * 4 * kPi / 5)});
  Table s;
  s.columns.push_back({"x", true, {0, 0}, {}});
  s.columns.push_back({"y", true, {0, 0.8}, {}});  // the centre, a point in the top tip
  expect_rows(doi(lasso(star, 0), s, default_axis_view(s)), {0, 1});
}

TEST(Brush, LassoBlockedEvaluatorEqualsRowWiseBitForBit) {
  const Dataset ds = make_procedural("table", {{"rows", "30000"}, {"dims", "3"}, {"nan", "0.02"}, {"seed", "5"}}, "test");
  const Table& t = *ds.table();
  const AxisView v = default_axis_view(t);
  const json doc = {{"brushes", json::array({{{"name", "l"}, {"type", "lasso"}, {"axes", {"x0", "x2"}},
                                              {"polygon", {{0.2, 0.1}, {0.9, 0.3}, {0.5, 0.5}, {0.8, 0.9}, {0.1, 0.7}}}, {"smooth", 15}},
                                             {{"name", "r"}, {"type", "range"}, {"axis", "x1"}, {"range", {0.2, 0.7}}, {"smooth", 30}},
                                             {{"type", "and"}, {"norm", "lukasiewicz"}, {"of", {"l", "r"}}}})}};
  const BrushSet b = parse_brushes(doc, "b.json", t, v);
  const auto one_thread = brush_doi(b, t, v, 1), two_threads = brush_doi(b, t, v, 2);
  const auto lasso_only = brush_doi(b, t, v, 2, b.find("l"));
  std::size_t fractional = 0, inside = 0;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    ASSERT_EQ(one_thread[r], brush_doi_of_row(b, b.result, t, v, r)) << "row " << r;
    ASSERT_EQ(two_threads[r], one_thread[r]) << "row " << r;
    ASSERT_EQ(lasso_only[r], brush_doi_of_row(b, b.find("l"), t, v, r)) << "row " << r;
    fractional += lasso_only[r] > 0 && lasso_only[r] < 1;
    inside += lasso_only[r] == 1;
  }
  EXPECT_GT(fractional, t.rows() / 50);  // the ramp is exercised
  EXPECT_GT(inside, t.rows() / 20);
}

TEST(Brush, LassoBadInputNamesFileAndField) {
  const json two = {{0, 0}, {1, 1}};
  expect_bad(one({{"type", "lasso"}, {"axes", {"a", "b"}}, {"polygon", two}}), "brushes[0].polygon", "at least 3 vertices");
  expect_bad(one({{"type", "lasso"}, {"axes", {"a", "weight"}}, {"polygon", {{0, 0}, {1, 0}, {0, 1}}}}), "brushes[0].axes", "unknown column 'weight'");
  expect_bad(one({{"type", "lasso"}, {"axes", {"a", "name"}}, {"polygon", {{0, 0}, {1, 0}, {0, 1}}}}), "brushes[0].axes", "text column");
  expect_bad(one({{"type", "lasso"}, {"axes", {"a"}}, {"polygon", {{0, 0}, {1, 0}, {0, 1}}}}), "brushes[0].axes", "two column names");
  expect_bad(one({{"type", "lasso"}, {"axes", {"a", "b"}}, {"polygon", {{0, 0}, {1, kNaN}, {0, 1}}}}), "brushes[0].polygon[1]", "finite");
  expect_bad(one({{"type", "lasso"}, {"axes", {"a", "b"}}, {"polygon", {{0, 0}, {1, 0}, {"x", 1}}}}), "brushes[0].polygon[2]", "two numbers");
  expect_bad(one({{"type", "lasso"}, {"axes", {"a", "b"}}, {"polygon", {{0, 0}, {1, 0}, {2, 0}}}}), "brushes[0].polygon", "no height");
  expect_bad(one({{"type", "lasso"}, {"axes", {"a", "b"}}, {"polygon", {{0, 0}, {1, 0}, {0, 1}}}, {"smooth", -1}}), "brushes[0].smooth", ">= 0");
  // negative control: the same lasso with three good vertices is accepted
  const Table t = small_table();
  EXPECT_NO_THROW(parse_brushes(one({{"type", "lasso"}, {"axes", {"a", "b"}}, {"polygon", {{0, 0}, {1, 0}, {0, 1}}}}), "good.json", t, default_axis_view(t)));
}

}  // namespace
}  // namespace fcv::test
