// Procedural data sets with known answers (registered by name in datasets/registry.h):
//   phantom-spheres   labelled spheres/ellipsoids of constant density (exact chords, surfaces)
//   gaussian-blob     a Gaussian bump (known maximum)
//   ramp              a linear ramp (exact gradients)
//   marschner-lobb    the Marschner-Lobb test signal (1994)
//   basins / basins-labels   basin-of-attraction volume of a 3D discrete dynamical system (thesis §2.4.2)
//   table             a table of chained correlations with analytic brush answers (ProceduralTable)
// Parameters come as "name:key=value,key=value"; unknown keys or bad values are InputErrors.
#pragma once
#include "core/dataset.h"
#include "datasets/registry.h"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace fcv {

using ProceduralParams = std::map<std::string, std::string>;

// "table:rows=N,dims=D,mix=w,seed=S,nan=f,text=0|1": columns x0..x{D-1} over rows i, with
// u_k(i) i.i.d. uniform on [0, 1) (splitmix64 of seed, k, i):
//   x0 = u_0,   x[k+1] = (1 - w) x[k] + w u_{k+1}   for even k (correlation +(1-w)/sqrt((1-w)^2+w^2) for k = 0),
//               x[k+1] = 1 - ((1 - w) x[k] + w u_{k+1})   for odd k (negatively correlated).
// Every value lies in [0, 1]. In the normalized view with axes spanning [0, 1], the segment
// between x0 and x1 has tan(theta) = x1 - x0 = w (u_1 - u_0): a triangular distribution on
// [-w, w], so an angular brush's selected fraction is known in closed form (tests/parcoords).
// nan=f blanks each cell with probability f (an independent stream; the chain uses the value
// before blanking); text=1 appends a text column "id" ("row<i>"). Stability cases: distinct=N
// makes row i repeat the chain of row i mod N (moved by jitter * (u - 1/2) per cell, an
// independent stream), constant=K sets the last K columns to 0.5 (a zero-range axis).
struct ProceduralTable {
  std::size_t rows = 10000;
  int dims = 8;
  double mix = 0.5;
  std::uint64_t seed = 1;
  double nan_fraction = 0;
  bool text = false;
  std::size_t distinct = 0;  // > 0: row i repeats the chain of row i mod distinct (saturation cases)
  double jitter = 0;         // ... moved by jitter * (u - 1/2), u uniform per cell
  int constant = 0;          // the last `constant` columns hold kConstantValue (zero range)
  static constexpr double kConstantValue = 0.5;
  std::string parameters;  // canonical "rows=...,dims=...,..."

  Table generate(const std::string& name) const;
  double uniform(int column, std::size_t row) const;  // u_column(row)
  double value_chain_start(std::size_t row) const;    // x0
  double value_chain_next(double x, int k, std::size_t row) const;  // x[k+1] from x = x[k]
};
ProceduralTable procedural_table_from_params(const ProceduralParams& params, const std::string& where = "");

// The uniform numbers of every procedural generator: a number in [0, 1) for (seed, stream,
// column, row), splitmix64 of the packed key, so that any element is computed on its own
// (parallel generation, results independent of the thread count).
double procedural_uniform(std::uint64_t seed, std::uint64_t stream, std::uint64_t column, std::uint64_t row);

// Registry entries of every procedural data set (with their default parameters).
std::vector<DatasetEntry> procedural_entries();
bool is_procedural(const std::string& name);
// Generates `name` with `params` (defaults for missing keys); `where` names the source in errors.
Dataset make_procedural(const std::string& name, const ProceduralParams& params, const std::string& where);

}  // namespace fcv
