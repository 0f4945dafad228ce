#include "core/doi.h"

#include "core/error.h"

namespace fcv {

template <class Op>
static DoiField combine(const DoiField& a, const DoiField& b, const char* op, Op f) {
  if (a.values.size() != b.values.size())
    throw InputError("DOI '" + a.name + "' " + op + " '" + b.name + "': sizes differ (" + std::to_string(a.values.size()) +
                     " and " + std::to_string(b.values.size()) + ")");
  DoiField out{"(" + a.name + " " + op + " " + b.name + ")", std::vector<float>(a.values.size())};
  for (std::size_t i = 0; i < a.values.size(); ++i) out.values[i] = float(f(a.values[i], b.values[i]));
  return out;
}

DoiField doi_and(const DoiField& a, const DoiField& b, FuzzyNorm n) {
  return combine(a, b, "AND", [n](double x, double y) { return fuzzy_and(x, y, n); });
}
DoiField doi_or(const DoiField& a, const DoiField& b, FuzzyNorm n) {
  return combine(a, b, "OR", [n](double x, double y) { return fuzzy_or(x, y, n); });
}

}  // namespace fcv
