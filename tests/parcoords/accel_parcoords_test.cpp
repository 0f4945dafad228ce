// The fast parcoords paths of issue 15: the vectorized block brush evaluator against the
// row-wise reference on random tables (bound: bit-identical, both call the same inline maths),
// the shared arc tangent against std::atan, the column-by-column density drawing against its
// analytic column areas and the exact reference, the incremental flip (two gaps redrawn, image
// bit for bit the scanline's, repeatable), and the progressive variant's preview and final image.
#include "accelerated/parcoords/density_engine.h"
#include "core/brush.h"
#include "core/metrics.h"
#include "core/registry.h"
#include "datasets/procedural.h"
#include "reference/parcoords/parcoords_scene.h"
#include "tests/parcoords/parcoords_test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

namespace fcv::test {
namespace {

using nlohmann::json;


TEST(ParcoordsAccel, BrushAtanWithinTwoUlpOfStdAtan) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    const double x = i < 100000 ? 3 * u(rng) : std::ldexp(u(rng), int(rng() % 60) - 30);
    const double ref = std::atan(x);
    worst = std::max(worst, std::abs(brush_atan(x) - ref) / std::max(std::abs(ref), 1e-300));
  }
  EXPECT_LE(worst, 4.5e-16);  // 2 ulp
  EXPECT_EQ(brush_atan(0.0), 0.0);
  EXPECT_DOUBLE_EQ(brush_atan(1.0), std::atan(1.0));
  EXPECT_TRUE(std::isnan(brush_atan(std::nan(""))));
  EXPECT_NEAR(brush_atan(1e300), std::atan(1e300), 1e-16);
  EXPECT_GT(std::abs(brush_atan(0.5) - 0.5), 0.03);  // negative control: not the identity
}

// Random tables and random brush trees: the block evaluator equals the row-wise reference bit
// for bit at 1 and 2 threads.
TEST(ParcoordsAccel, BlockBrushEvaluatorEqualsReferenceOnRandomTables) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 6; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const std::string nan = trial % 2 ? "0.03" : "0";
    const Dataset ds = make_procedural("table", {{"rows", std::to_string(3000 + 1111 * trial)}, {"dims", "5"}, {"nan", nan}, {"seed", std::to_string(40 + trial)}}, "test");
    const Table& t = *ds.table();
    json axes = json::array();
    for (int a = 0; a < 5; ++a)
      axes.push_back({{"column", "x" + std::to_string(a)}, {"flip", u(rng) < 0.4}, {"scale", 0.5 + u(rng)}, {"pan", 0.2 * (u(rng) - 0.5)}});
    const AxisView v = parse_axis_view(JsonFields(json{{"axes", axes}}, "view.json"), t);
    auto range = [&](int k) {
      const double lo = u(rng) * 0.8;
      return json{{"name", "r" + std::to_string(k)}, {"type", "range"}, {"axis", "x" + std::to_string(int(rng() % 5))},
                  {"range", {lo, lo + 0.05 + 0.3 * u(rng)}}, {"smooth", k == 0 ? 0.0 : 60 * u(rng)}};
    };
    auto angular = [&](int k) {
      const int g = int(rng() % 4);
      const double t0 = -60 + 80 * u(rng);
      return json{{"name", "g" + std::to_string(k)}, {"type", "angular"}, {"axes", {"x" + std::to_string(g), "x" + std::to_string(g + 1)}},
                  {"angles", {t0, std::min(89.0, t0 + 5 + 30 * u(rng))}}, {"smooth", k == 0 ? 0.0 : 50 * u(rng)}};
    };
    const std::string n1 = trial % 3 ? "lukasiewicz" : "minmax", n2 = trial % 2 ? "minmax" : "lukasiewicz";
    const json doc = {{"brushes", json::array({range(0), range(1), angular(0), angular(1),
                                               {{"name", "a"}, {"type", "and"}, {"norm", n1}, {"of", {"r0", "g1", "r1"}}},
                                               {{"name", "o"}, {"type", "or"}, {"norm", n2}, {"of", json::array({"a", "g0", {{"type", "not"}, {"of", {"r1"}}}})}}})}};
    const BrushSet b = parse_brushes(doc, "random.json", t, v);
    std::size_t fractional = 0;
    for (int node : b.named) {
      const auto one = brush_doi(b, t, v, 1, node), two = brush_doi(b, t, v, 2, node);
      for (std::size_t r = 0; r < t.rows(); ++r) {
        const double ref = brush_doi_of_row(b, node, t, v, r);
        ASSERT_EQ(std::memcmp(&one[r], &ref, sizeof ref), 0) << "node " << b.node(node).name << " row " << r << ": " << one[r] << " vs " << ref;
        ASSERT_EQ(std::memcmp(&two[r], &ref, sizeof ref), 0) << "row " << r;
        fractional += ref > 0 && ref < 1;
      }
    }
    EXPECT_GT(fractional, t.rows() / 50);  // the trial exercises the smooth parts
  }
}

// One line in one gap, drawn by the column loop: each interior column holds the line's exact
// area w sqrt(1 + s^2) (s the height change per column), centred on the line.
TEST(ParcoordsAccel, DensityColumnsHoldTheLinesArea) {
  json j = {{"technique", "parcoords"}, {"dataset", "table:rows=1,dims=2"}, {"image", {100, 120}}, {"padding", 10}, {"blend", "density"},
            {"line_width", 1.5}};
  const auto s = parcoords::load_parcoords_scene(Scene::parse(j, "one.json"), 1);
  const std::vector<std::vector<float>> ys = {{30.3f}, {95.8f}};
  parcoords::DensityRows rows{{0.25f}, {0.5f}};
  std::vector<float> acc(100 * 120 * 2, 0.0f);
  const auto st = parcoords::draw_density(s, ys, rows, 1, 1.0f, 1.0f, {}, acc, 1);
  EXPECT_EQ(st.bins, 1);
  const int x0 = s.layout.axis_x[0], x1 = s.layout.axis_x[1];
  const double slope = (95.8 - 30.3) / (x1 - x0), area = 1.5 * std::sqrt(1 + slope * slope);
  for (int px = x0; px < x1; ++px) {
    double w0 = 0, w1 = 0, m = 0;
    for (int py = 0; py < 120; ++py) {
      w0 += acc[(std::size_t(py) * 100 + std::size_t(px)) * 2];
      w1 += acc[(std::size_t(py) * 100 + std::size_t(px)) * 2 + 1];
      m += (py + 0.5) * acc[(std::size_t(py) * 100 + std::size_t(px)) * 2];
    }
    EXPECT_NEAR(w0, 0.25 * area, 1e-4 * area) << "column " << px;
    EXPECT_NEAR(w1, 0.5 * area, 1e-4 * area) << "column " << px;
    // the pixel-centre centroid of the box's pixel coverages: within 0.05 px of the line's centre
    EXPECT_NEAR(m / w0, 30.3 + (95.8 - 30.3) * (px + 0.5 - x0) / (x1 - x0), 0.05) << "column " << px;
  }
  for (int px = 0; px < x0; ++px)
    for (int py = 0; py < 120; ++py) ASSERT_EQ(acc[(std::size_t(py) * 100 + std::size_t(px)) * 2], 0.0f);  // outside the gap
}


// Many rows: the automatic bins grow past one pixel, and the frame still meets 35 dB against the
// float scanline drawing every segment (the exact reference would take minutes here).
TEST(ParcoordsAccel, CoarseAutoBinsMeetTheBudgetOnManyRows) {
  json s = table_scene("table:rows=600000,dims=3,mix=0.5,seed=8", "density");
  s["image"] = {320, 240};
  s["density_gain"] = 0.05;
  const auto fast = render_parcoords("density-bins", s, 2), ref = render_parcoords("scanline", s, 2);
  EXPECT_GT(fast.counters.at("bin_px"), 1.5);
  EXPECT_LT(fast.counters.at("bins_drawn"), 0.25 * 600000 * 2);
  EXPECT_GE(compare_images(ref.image, fast.image).psnr_db, 35);
  // negative control: one coarse bin per 40 pixels is visibly wrong
  s["density_bins"] = 6;
  EXPECT_LT(compare_images(ref.image, render_parcoords("density-bins", s, 2).image).psnr_db, 35);
}

TEST(ParcoordsAccel, IncrementalFlipRedrawsTwoGapsAndEqualsTheFullFrame) {
  for (const std::string blend : {"over", "density"}) {
    SCOPED_TRACE(blend);
    json s = table_scene("table:rows=2000,dims=6,seed=31,nan=0.01", blend);
    s["axes"] = json::array({"x0", "x1", "x2", {{"column", "x3"}, {"flip", true}}, "x4", "x5"});
    const auto inc = render_parcoords("incremental", s, 2), again = render_parcoords("incremental", s, 1), full = render_parcoords("scanline", s, 1);
    EXPECT_TRUE(same_pixels(inc.image, full.image));
    EXPECT_TRUE(same_pixels(again.image, inc.image));
    EXPECT_EQ(inc.counters.at("flipped_axis"), 3);
    EXPECT_EQ(inc.counters.at("gap_rasterizations"), 2);
    EXPECT_EQ(inc.counters.at("full_frame_gaps"), 5);
    EXPECT_LE(inc.counters.at("segments_drawn"), 2 * 2000);
    // negative control: the cached state before the flip is a different image
    json before = s;
    before["axes"][3]["flip"] = false;
    EXPECT_FALSE(same_pixels(render_parcoords("scanline", before, 1).image, inc.image));
    // the first axis flipped: one gap
    json first = s;
    first["axes"] = json::array({{{"column", "x0"}, {"flip", true}}, "x1", "x2", "x3", "x4", "x5"});
    const auto one = render_parcoords("incremental", first, 2);
    EXPECT_EQ(one.counters.at("gap_rasterizations"), 1);
    EXPECT_TRUE(same_pixels(one.image, render_parcoords("scanline", first, 1).image));
    // flipping x2, an axis of the angular brush's gap: the DOI changes, every gap is redrawn
    json angular = s;
    angular["axes"] = json::array({"x0", "x1", {{"column", "x2"}, {"flip", true}}, "x3", "x4", "x5"});
    const auto all = render_parcoords("incremental", angular, 2);
    EXPECT_EQ(all.counters.at("gap_rasterizations"), 5);
    EXPECT_TRUE(same_pixels(all.image, render_parcoords("scanline", angular, 1).image));
  }
}

TEST(ParcoordsAccel, ProgressivePreviewThenTheQualityImage) {
  json d = table_scene("table:rows=70000,dims=4,mix=0.5,seed=12", "density");
  d["density_gain"] = 0.3;
  const auto pd = render_parcoords("progressive", d, 2);
  EXPECT_TRUE(same_pixels(pd.image, render_parcoords("density-bins", d, 1).image));
  EXPECT_EQ(pd.counters.at("preview_rows"), 8750);  // every 8th row
  EXPECT_GT(pd.counters.at("preview_psnr_db"), 20);
  EXPECT_LT(pd.counters.at("preview_psnr_db"), 999);
  EXPECT_GE(pd.counters.at("preview_ms"), 0);
  EXPECT_LE(pd.counters.at("preview_ms"), pd.counters.at("final_ms"));
  json o = table_scene("table:rows=70000,dims=4,mix=0.5,seed=12", "over");
  const auto po = render_parcoords("progressive", o, 2);
  EXPECT_TRUE(same_pixels(po.image, render_parcoords("scanline", o, 1).image));
  EXPECT_LT(po.counters.at("preview_psnr_db"), 999);
}

}  // namespace
}  // namespace fcv::test
