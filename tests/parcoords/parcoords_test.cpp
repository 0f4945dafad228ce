// The parcoords technique: the frame's documented rules (drawing order, NaN cells skipped and
// counted, density tone map), the fast variants against the reference on fresh random tables
// (PSNR >= 35 dB, the target), and determinism over threads.
#include "core/error.h"
#include "core/metrics.h"
#include "core/registry.h"
#include "reference/parcoords/parcoords_scene.h"
#include "reference/parcoords/pick.h"
#include "tests/parcoords/parcoords_test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace fcv::test {
namespace {

using nlohmann::json;



TEST(Parcoords, DrawingOrderIsContextFirstThenByDoi) {
  const auto o = parcoords::drawing_order({0.5, 0, 1, 0, 0.25});
  EXPECT_EQ(o, (std::vector<std::size_t>{1, 3, 4, 0, 2}));
}

TEST(Parcoords, DensityToneMap) {
  parcoords::Style s;
  s.density_gain = 2;
  const auto v = parcoords::density_tone_map(s, 0.3, 0.6, 0.9, 1.5);
  EXPECT_NEAR(v[3], 1 - std::exp(-3.0), 1e-15);
  EXPECT_NEAR(v[0] / v[3], 0.2, 1e-15);  // mean colour kept
  EXPECT_EQ(parcoords::density_tone_map(s, 0, 0, 0, 0)[3], 0);
}

TEST(Parcoords, NanCellsAreSkippedAndCounted) {
  const auto clean = render_parcoords("reference", table_scene("table:rows=300,dims=4,seed=2", "over"));
  const auto holes = render_parcoords("reference", table_scene("table:rows=300,dims=4,seed=2,nan=0.1", "over"));
  EXPECT_EQ(clean.counters.at("nan_segments_skipped"), 0);
  EXPECT_EQ(clean.counters.at("segments_drawn"), 300 * 3);
  const double skipped = holes.counters.at("nan_segments_skipped");
  // P(a segment has a NaN end) = 1 - 0.9^2 = 0.19 of 900 segments
  EXPECT_GT(skipped, 0.12 * 900);
  EXPECT_LT(skipped, 0.26 * 900);
  EXPECT_EQ(holes.counters.at("segments_drawn") + skipped, 900);
  for (float p : holes.image.pixels) ASSERT_TRUE(std::isfinite(p));
}

double psnr(const RenderOutput& ref, const RenderOutput& test) {
  return compare_images(ref.image, test.image).psnr_db;
}

// Fast variants against the reference on fresh random tables (seeds not used elsewhere).
TEST(Parcoords, FastVariantsMeetTheTargetOnRandomTables) {
  for (int seed : {101, 202, 303}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const std::string table = "table:rows=1500,dims=5,mix=0.4,seed=" + std::to_string(seed);
    const auto over = table_scene(table, "over"), density = table_scene(table, "density");
    const auto ref_over = render_parcoords("reference", over), ref_density = render_parcoords("reference", density);
    EXPECT_GE(psnr(ref_over, render_parcoords("scanline", over, 2)), 35);
    EXPECT_GE(psnr(ref_density, render_parcoords("scanline", density, 2)), 35);
    EXPECT_GE(psnr(ref_density, render_parcoords("density-bins", density, 2)), 35);
    // negative control: the reference of another table is far from this one
    const auto other = render_parcoords("reference", table_scene(table + "1", "over"));
    EXPECT_LT(psnr(ref_over, other), 30);
  }
}

TEST(Parcoords, SameImageForOneAndTwoThreads) {
  for (const std::string v : {"reference", "scanline", "density-bins"}) {
    const auto scene = table_scene("table:rows=800,dims=6,seed=9", "density");
    const auto a = render_parcoords(v, scene, 1), b = render_parcoords(v, scene, 2);
    ASSERT_EQ(a.image.pixels.size(), b.image.pixels.size());
    EXPECT_EQ(std::memcmp(a.image.pixels.data(), b.image.pixels.data(), a.image.pixels.size() * sizeof(float)), 0) << v;
  }
}

TEST(Parcoords, DensityBinsRejectsOverScenes) {
  EXPECT_THROW(render_parcoords("density-bins", table_scene("table:rows=10,dims=3", "over")), InputError);
}

TEST(Parcoords, BadScenesNameTheField) {
  auto message = [](const json& scene) {
    try {
      render_parcoords("reference", scene);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  json s = table_scene("table:rows=10,dims=3", "over");
  s["axes"] = {"x0", "y9"};
  EXPECT_NE(message(s).find("test.json: axes[1]: unknown column 'y9'"), std::string::npos) << message(s);
  s = table_scene("table:rows=10,dims=3,text=1", "over");
  s["axes"] = {"x0", "id"};
  EXPECT_NE(message(s).find("text column"), std::string::npos) << message(s);
  s = table_scene("table:rows=10,dims=3", "over");
  s["brushes"]["brushes"][0]["axes"] = {"x0", "x2"};
  EXPECT_NE(message(s).find("brushes[0].axes"), std::string::npos) << message(s);
  s = table_scene("table:rows=10,dims=40", "over");
  s["image"] = {40, 40};
  EXPECT_NE(message(s).find("padding"), std::string::npos) << message(s);
  s = table_scene("neghip", "over");
  EXPECT_NE(message(s).find("expected a table"), std::string::npos) << message(s);
  EXPECT_EQ(message(table_scene("table:rows=10,dims=3", "over")), "accepted");  // negative control
}

}  // namespace
}  // namespace fcv::test

namespace fcv::test {
namespace {

// Detail on demand: the pixel at the middle of a row's segment picks that row (or one as close).
TEST(Parcoords, PickFindsThePolylineUnderAPixel) {
  json j = table_scene("table:rows=40,dims=3,seed=4,text=1", "over");
  j["technique"] = "parcoords";
  const auto s = parcoords::load_parcoords_scene(Scene::parse(j, "pick.json"), 1);
  const auto doi = parcoords::scene_doi(s, 1);
  for (std::size_t r : {3u, 17u, 31u}) {
    const double xm = 0.5 * (s.layout.axis_x[1] + s.layout.axis_x[2]);
    const double ym = 0.5 * (s.layout.pixel_y(s.y(1, r)) + s.layout.pixel_y(s.y(2, r)));
    const auto p = parcoords::pick_row(s, doi, int(xm), int(ym));
    ASSERT_TRUE(p.has_value());
    EXPECT_EQ(p->gap, 1);
    EXPECT_LE(p->distance, 0.75);  // the row's own segment passes within half a pixel diagonal
    const json v = parcoords::pick_json(s, *p);
    EXPECT_EQ(v["values"]["id"], "row" + std::to_string(p->row));  // text columns too
    EXPECT_EQ(v["values"]["x1"].get<double>(), s.table->columns[1].values[p->row]);
  }
  // negative control: a corner pixel above every line is far from all of them
  const auto far = parcoords::pick_row(s, doi, s.layout.axis_x[1] + 2, 0);
  ASSERT_TRUE(far.has_value());
  EXPECT_GT(far->distance, 5);
}

}  // namespace
}  // namespace fcv::test
