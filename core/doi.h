// Degree of interest (DOI) in [0,1] and the fuzzy logic that combines brushes
// (TECHNIQUES.md §3 and §4): min/max (Zadeh) and Lukasiewicz AND/OR.
#pragma once
#include <algorithm>
#include <string>
#include <vector>

namespace fcv {

enum class FuzzyNorm { MinMax, Lukasiewicz };

inline double fuzzy_and(double a, double b, FuzzyNorm n) {
  return n == FuzzyNorm::MinMax ? std::min(a, b) : std::max(0.0, a + b - 1.0);
}
inline double fuzzy_or(double a, double b, FuzzyNorm n) {
  return n == FuzzyNorm::MinMax ? std::max(a, b) : std::min(1.0, a + b);
}
inline double fuzzy_not(double a) { return 1.0 - a; }

// Smooth range brush (thesis ch. 4/5): 1 inside [lo, hi], falling linearly to 0 over
// `falloff` (absolute value units) outside; falloff 0 gives a sharp brush. Inline and written
// with selects only, so that the row-wise reference and the vectorized block evaluator
// (core/brush.h brush_doi) compile the one formula (the distance outside is lo - v below the
// range, v - hi above it: max of the two, since lo <= hi).
inline double smooth_range_brush(double v, double lo, double hi, double falloff) {
  // bitwise & and an unconditional division (by 1 when there is no falloff): no control flow
  const bool inside = (v >= lo) & (v <= hi);
  const double d = std::max(lo - v, v - hi);
  const double ramp = 1.0 - d / (falloff > 0 ? falloff : 1.0);
  const bool on_ramp = (falloff > 0) & (d < falloff);
  return inside ? 1.0 : (on_ramp ? ramp : 0.0);
}

// A DOI value per data item, with the name of the brush that produced it.
struct DoiField {
  std::string name;
  std::vector<float> values;
};

// Element-wise combination; throws InputError if the sizes differ.
DoiField doi_and(const DoiField& a, const DoiField& b, FuzzyNorm n);
DoiField doi_or(const DoiField& a, const DoiField& b, FuzzyNorm n);

}  // namespace fcv
