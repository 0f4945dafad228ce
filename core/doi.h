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
// `falloff` (absolute value units) outside; falloff 0 gives a sharp brush.
double smooth_range_brush(double v, double lo, double hi, double falloff);

// A DOI value per data item, with the name of the brush that produced it.
struct DoiField {
  std::string name;
  std::vector<float> values;
};

// Element-wise combination; throws InputError if the sizes differ.
DoiField doi_and(const DoiField& a, const DoiField& b, FuzzyNorm n);
DoiField doi_or(const DoiField& a, const DoiField& b, FuzzyNorm n);

}  // namespace fcv
