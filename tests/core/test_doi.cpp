// Degree of interest (core/doi.h): the fuzzy norms' truth tables (Zadeh min/max, thesis ch. 4;
// Lukasiewicz, thesis ch. 5 / TECHNIQUES.md §4) and the smooth brush falloff.
#include "core/doi.h"
#include "core/error.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

using namespace fcv;

TEST(Doi, CrispTruthTablesAgreeForBothNorms) {
  for (auto n : {FuzzyNorm::MinMax, FuzzyNorm::Lukasiewicz}) {
    EXPECT_EQ(fuzzy_and(0, 0, n), 0);
    EXPECT_EQ(fuzzy_and(0, 1, n), 0);
    EXPECT_EQ(fuzzy_and(1, 0, n), 0);
    EXPECT_EQ(fuzzy_and(1, 1, n), 1);
    EXPECT_EQ(fuzzy_or(0, 0, n), 0);
    EXPECT_EQ(fuzzy_or(0, 1, n), 1);
    EXPECT_EQ(fuzzy_or(1, 0, n), 1);
    EXPECT_EQ(fuzzy_or(1, 1, n), 1);
  }
  EXPECT_EQ(fuzzy_not(0), 1);
  EXPECT_EQ(fuzzy_not(1), 0);
  EXPECT_EQ(fuzzy_not(0.25), 0.75);
}

TEST(Doi, FuzzyTruthTables) {
  const double v[] = {0, 0.25, 0.5, 0.75, 1};
  for (double a : v)
    for (double b : v) {
      EXPECT_DOUBLE_EQ(fuzzy_and(a, b, FuzzyNorm::MinMax), std::min(a, b));
      EXPECT_DOUBLE_EQ(fuzzy_or(a, b, FuzzyNorm::MinMax), std::max(a, b));
      EXPECT_DOUBLE_EQ(fuzzy_and(a, b, FuzzyNorm::Lukasiewicz), std::max(0.0, a + b - 1));
      EXPECT_DOUBLE_EQ(fuzzy_or(a, b, FuzzyNorm::Lukasiewicz), std::min(1.0, a + b));
      // Lukasiewicz AND never exceeds min, OR never falls below max; De Morgan holds for both.
      EXPECT_LE(fuzzy_and(a, b, FuzzyNorm::Lukasiewicz), std::min(a, b));
      EXPECT_GE(fuzzy_or(a, b, FuzzyNorm::Lukasiewicz), std::max(a, b));
      for (auto n : {FuzzyNorm::MinMax, FuzzyNorm::Lukasiewicz})
        EXPECT_NEAR(fuzzy_not(fuzzy_and(a, b, n)), fuzzy_or(fuzzy_not(a), fuzzy_not(b), n), 1e-15);
    }
  // Hand values that tell the norms apart.
  EXPECT_DOUBLE_EQ(fuzzy_and(0.5, 0.5, FuzzyNorm::Lukasiewicz), 0);
  EXPECT_DOUBLE_EQ(fuzzy_and(0.75, 0.5, FuzzyNorm::Lukasiewicz), 0.25);
  EXPECT_DOUBLE_EQ(fuzzy_or(0.25, 0.5, FuzzyNorm::Lukasiewicz), 0.75);
  EXPECT_DOUBLE_EQ(fuzzy_or(0.75, 0.5, FuzzyNorm::Lukasiewicz), 1);
}

TEST(Doi, SmoothBrushFalloff) {
  // Range [10, 20], falloff 4: 1 inside, linear to 0 at 6 and 24.
  EXPECT_EQ(smooth_range_brush(10, 10, 20, 4), 1);
  EXPECT_EQ(smooth_range_brush(15, 10, 20, 4), 1);
  EXPECT_EQ(smooth_range_brush(20, 10, 20, 4), 1);
  EXPECT_DOUBLE_EQ(smooth_range_brush(9, 10, 20, 4), 0.75);
  EXPECT_DOUBLE_EQ(smooth_range_brush(8, 10, 20, 4), 0.5);
  EXPECT_DOUBLE_EQ(smooth_range_brush(23, 10, 20, 4), 0.25);
  EXPECT_EQ(smooth_range_brush(6, 10, 20, 4), 0);
  EXPECT_EQ(smooth_range_brush(24, 10, 20, 4), 0);
  EXPECT_EQ(smooth_range_brush(-100, 10, 20, 4), 0);
  EXPECT_EQ(smooth_range_brush(1e9, 10, 20, 4), 0);
  // Falloff 0: a sharp brush.
  EXPECT_EQ(smooth_range_brush(9.999, 10, 20, 0), 0);
  EXPECT_EQ(smooth_range_brush(10, 10, 20, 0), 1);
  EXPECT_EQ(smooth_range_brush(20.001, 10, 20, 0), 0);
  // Monotone falling away from the range on both sides.
  double prev = 1;
  for (double x = 20; x <= 25; x += 0.125) {
    const double d = smooth_range_brush(x, 10, 20, 4);
    EXPECT_LE(d, prev);
    EXPECT_GE(d, 0);
    prev = d;
  }
}

TEST(Doi, FieldCombination) {
  const DoiField a{"speed", {0, 0.5, 1, 0.75}}, b{"pressure", {1, 0.5, 0.25, 0.75}};
  const DoiField m = doi_and(a, b, FuzzyNorm::MinMax);
  EXPECT_EQ(m.name, "(speed AND pressure)");
  EXPECT_EQ(m.values, (std::vector<float>{0, 0.5f, 0.25f, 0.75f}));
  const DoiField l = doi_and(a, b, FuzzyNorm::Lukasiewicz);
  EXPECT_EQ(l.values, (std::vector<float>{0, 0, 0.25f, 0.5f}));
  const DoiField o = doi_or(a, b, FuzzyNorm::Lukasiewicz);
  EXPECT_EQ(o.name, "(speed OR pressure)");
  EXPECT_EQ(o.values, (std::vector<float>{1, 1, 1, 1}));
  EXPECT_EQ(doi_or(a, b, FuzzyNorm::MinMax).values, (std::vector<float>{1, 0.5f, 1, 0.75f}));
  // Nested names compose.
  EXPECT_EQ(doi_or(m, a, FuzzyNorm::MinMax).name, "((speed AND pressure) OR speed)");
  const DoiField short_one{"x", {1, 0}};
  EXPECT_THROW(doi_and(a, short_one, FuzzyNorm::MinMax), InputError);
}
