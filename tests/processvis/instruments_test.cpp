// Instrument geometry against hand-computed positions (instruments.h): bar heights, needle angles
// and tips, scale ticks, history marks by age, label placement without overlap, numeric formats;
// and the display list's rasterization against exact areas.
#include "reference/processvis/instruments.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace fcv::processvis {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

TEST(Instruments, BarTopIsLinearInTheValueAndClamped) {
  // scale [0, 100], bar from y = 110 (bottom) to y = 10 (top): 25 -> 85, 100 -> 10, 150 -> 10, -5 -> 110
  EXPECT_DOUBLE_EQ(bar_top_y(25, 0, 100, 110, 10), 85);
  EXPECT_DOUBLE_EQ(bar_top_y(100, 0, 100, 110, 10), 10);
  EXPECT_DOUBLE_EQ(bar_top_y(150, 0, 100, 110, 10), 10);
  EXPECT_DOUBLE_EQ(bar_top_y(-5, 0, 100, 110, 10), 110);
  EXPECT_DOUBLE_EQ(scale_fraction(30, 20, 70), 0.2);
}

TEST(Instruments, GaugeNeedleSweeps270DegreesOpenAtTheBottom) {
  EXPECT_NEAR(gauge_angle(0, 0, 100), -135 * kDeg, 1e-12);
  EXPECT_NEAR(gauge_angle(50, 0, 100), 0, 1e-12);
  EXPECT_NEAR(gauge_angle(100, 0, 100), 135 * kDeg, 1e-12);
  EXPECT_NEAR(gauge_angle(75, 0, 100), 67.5 * kDeg, 1e-12);
  // tip at radius 10 from (50, 50): straight up at mid-scale, to the right at 2/3 of the sweep
  const auto up = gauge_point(50, 50, 10, gauge_angle(50, 0, 100));
  EXPECT_NEAR(up.x, 50, 1e-12);
  EXPECT_NEAR(up.y, 40, 1e-12);
  const auto right = gauge_point(50, 50, 10, 90 * kDeg);
  EXPECT_NEAR(right.x, 60, 1e-12);
  EXPECT_NEAR(right.y, 50, 1e-12);
  const auto low = gauge_point(0, 0, 2, gauge_angle(0, 0, 100));  // -135 deg: lower left
  EXPECT_NEAR(low.x, -std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(low.y, std::sqrt(2.0), 1e-12);
}

TEST(Instruments, ScaleTicksAreNiceSteps) {
  EXPECT_EQ(scale_ticks(0, 100, 6), (std::vector<double>{0, 20, 40, 60, 80, 100}));
  EXPECT_EQ(scale_ticks(0, 100, 5), (std::vector<double>{0, 50, 100}));
  EXPECT_EQ(scale_ticks(-7, 7, 4), (std::vector<double>{-5, 0, 5}));
  const auto t = scale_ticks(0.12, 0.5, 5);
  ASSERT_EQ(t.size(), 4u);  // step 0.1: 0.2 .. 0.5
  EXPECT_NEAR(t.front(), 0.2, 1e-12);
  EXPECT_NEAR(t.back(), 0.5, 1e-12);
  EXPECT_TRUE(scale_ticks(5, 5, 5).empty());
}

TEST(Instruments, HistoryMarksShrinkAndFadeWithAge) {
  // three past values, newest first: lengths 3/4, 2/4, 1/4 of 12 px, opacity the same fractions
  const auto m = history_marks({40, 30, 20}, 12);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_DOUBLE_EQ(m[0].value, 40);
  EXPECT_DOUBLE_EQ(m[0].length, 9);
  EXPECT_DOUBLE_EQ(m[1].length, 6);
  EXPECT_DOUBLE_EQ(m[2].length, 3);
  EXPECT_DOUBLE_EQ(m[0].opacity, 0.75);
  EXPECT_DOUBLE_EQ(m[2].opacity, 0.25);
  for (std::size_t k = 1; k < m.size(); ++k) EXPECT_LT(m[k].length, m[k - 1].length);  // newer is longer
}

TEST(Instruments, LabelsFollowTheirValuesAndNeverOverlap) {
  // well apart: exactly at the desired centres
  EXPECT_EQ(place_labels({20, 50, 80}, 10, 0, 100), (std::vector<double>{20, 50, 80}));
  // three at 50 with height 10: pushed to 50, 60, 70 in input order
  const auto y = place_labels({50, 50, 50}, 10, 0, 100);
  EXPECT_EQ(y, (std::vector<double>{50, 60, 70}));
  // near the bottom edge: pushed back up inside [5, 95]
  const auto b = place_labels({94, 96, 90}, 10, 0, 100);
  EXPECT_DOUBLE_EQ(b[1], 95);
  EXPECT_DOUBLE_EQ(b[0], 85);
  EXPECT_DOUBLE_EQ(b[2], 75);
  // random: sorted order kept, gaps >= h
  std::vector<double> d;
  for (int i = 0; i < 9; ++i) d.push_back(std::fmod(37.0 * i, 100.0));
  auto p = place_labels(d, 10, 0, 100);
  std::sort(p.begin(), p.end());
  for (std::size_t k = 1; k < p.size(); ++k) EXPECT_GE(p[k] - p[k - 1], 10 - 1e-9);
  EXPECT_GE(p.front(), 5 - 1e-9);
  EXPECT_LE(p.back(), 95 + 1e-9);
}

TEST(Instruments, NumericFormats) {
  EXPECT_EQ(format_numeric(12.345, NumericBase::Decimal, 1), "12.3");
  EXPECT_EQ(format_numeric(31, NumericBase::Hex, 0), "0x1F");
  EXPECT_EQ(format_numeric(10.6, NumericBase::Binary, 0), "0b1011");
  EXPECT_EQ(format_numeric(-255, NumericBase::Hex, 0), "-0xFF");
  EXPECT_EQ(format_numeric(0, NumericBase::Binary, 0), "0b0");
}

TEST(Instruments, RunningAverageOverTheWindow) {
  EXPECT_DOUBLE_EQ(running_average(10, {20, 30, 40, 1000}, 4), 25);
  EXPECT_DOUBLE_EQ(running_average(10, {}, 4), 10);
}

TEST(Instruments, BoxRasterizesToItsExactAreaAtAnyThreadCount) {
  DrawList l;
  l.box(10.25, 3.5, 150.75, 20.0, {1, 1, 1, 1});  // crosses slab boundaries at 64 and 128
  Image a(200, 30), b(200, 30);
  rasterize(l, a, 1);
  rasterize(l, b, 2);
  double sum = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) sum += a.at(x, y)[3];
  EXPECT_NEAR(sum, 140.5 * 16.5, 1e-3);
  EXPECT_EQ(a.pixels, b.pixels);
  EXPECT_FLOAT_EQ(a.at(64, 10)[3], 1.0f);
  EXPECT_FLOAT_EQ(a.at(10, 10)[3], 0.75f);
}

TEST(Instruments, EveryInstrumentTypeDrawsInsideItsBox) {
  SensorSpec s;
  s.id = "t";
  s.range_min = 20;
  s.range_max = 80;
  s.scale_min = 0;
  s.scale_max = 100;
  for (const auto& name : instrument_type_names()) {
    LodLevel level;
    level.type = instrument_type_from_name(name);
    level.history = 3;
    const auto size = default_instrument_size(level.type, 2);
    InstrumentView v;
    v.level = &level;
    v.caption = name;
    for (double value : {50.0, 90.0}) {
      SensorView sv;
      sv.spec = &s;
      sv.value = sv.average = value;
      sv.history = {45, 40, 35};
      sv.trace = {{-10, 40}, {-5, 60}, {0, value}};
      v.sensors.push_back(sv);
    }
    DrawList l;
    const Box box{"b", 20, 10, 20 + size[0], 10 + size[1]};
    draw_instrument(l, box, v, 11);
    ASSERT_FALSE(l.ops().empty()) << name;
    Image img(int(box.x1) + 40, int(box.y1) + 40);
    rasterize(l, img, 1);
    double inside = 0, outside = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) (x >= box.x0 - 1 && x < box.x1 + 1 && y >= box.y0 - 1 && y < box.y1 + 1 ? inside : outside) += img.at(x, y)[3];
    EXPECT_GT(inside, 0) << name;
    EXPECT_EQ(outside, 0) << name;
  }
}

}  // namespace
}  // namespace fcv::processvis
