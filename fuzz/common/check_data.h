// "A valid object": what a reader returned is checked for the invariants fcv's types promise
// (sizes agree, samples finite, mesh indices in range); a violation aborts (a fuzz finding).
#pragma once
#include "core/dataset.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <variant>

namespace fcv::fuzz {

[[noreturn]] inline void invalid(const char* what) {
  std::fprintf(stderr, "fcv-fuzz: the reader returned an invalid object: %s\n", what);
  std::abort();
}

inline void check_grid(const Grid& g) {
  for (int a = 0; a < 3; ++a) {
    if (g.dims[a] <= 0) invalid("grid size not positive");
    if (!(std::isfinite(g.spacing[a]) && g.spacing[a] > 0)) invalid("grid spacing not a positive number");
    if (!std::isfinite(g.origin[a])) invalid("grid origin not finite");
  }
}

inline void check_data(const Data& data) {
  if (const auto* v = std::get_if<Volume>(&data)) {
    check_grid(v->grid);
    if (v->values.size() != v->grid.voxel_count()) invalid("volume: values != voxel count");
    for (float x : v->values)
      if (!std::isfinite(x)) invalid("volume: non-finite sample");
    if (!(v->range[0] <= v->range[1])) invalid("volume: range");
  } else if (const auto* l = std::get_if<LabelVolume>(&data)) {
    check_grid(l->grid);
    if (l->labels.size() != l->grid.voxel_count()) invalid("labels: labels != voxel count");
  } else if (const auto* m = std::get_if<Mesh>(&data)) {
    try {
      m->validate("fuzz");
    } catch (...) {
      invalid("mesh: Mesh::validate rejects what the reader returned");
    }
  } else if (const auto* t = std::get_if<Table>(&data)) {
    for (const auto& c : t->columns)
      if (c.size() != t->rows()) invalid("table: ragged columns");
  }
}

}  // namespace fcv::fuzz
