// The brush language (TECHNIQUES.md §3 "feature definition language", §4 "extended brushing";
// thesis ch. 5): a named list of brushes over a table's columns whose result is a DOI column in
// [0, 1] per row. The per-value maths (smooth range brush, fuzzy norms) is core/doi.h; this file
// parses brush files, resolves names, and evaluates the tree.
//
//   range     {"type": "range", "axis": COLUMN, "range": [lo, hi], "smooth": P}
//             1 inside [lo, hi], widened by P % of (hi - lo) on each side with a linear falloff to 0.
//   angular   {"type": "angular", "axes": [A, B], "angles": [t0, t1], "smooth": P}
//             A and B adjacent in the view (AxisView); the row's segment angle between them,
//             theta = atan(y_right - y_left) in degrees, measured left to right in the normalized
//             view (gap width 1, axis height 1, after mapping, flip, scale and pan): 1 inside
//             [t0, t1], widened by P % of (t1 - t0) on each side. -90 < t0 <= t1 < 90.
//   lasso     {"type": "lasso", "axes": [X, Y], "polygon": [[x, y], ...], "smooth": P}
//             the brushing of a scatterplot of columns X and Y (thesis §4.2, SimVis' linked
//             views): a polygon of >= 3 vertices in the columns' values. The test runs in the
//             lasso's normalized view u = (x - x_min) / (x_max - x_min), v = (y - y_min) / (y_max - y_min),
//             with [x_min, x_max] x [y_min, y_max] the polygon's own bounding box (so the
//             falloff does not depend on the units of X and Y; a polygon whose box has no width or
//             no height is refused): 1 inside the polygon (even-odd rule) or on its boundary;
//             outside, at distance d (in u, v) from the nearest edge, 1 - d / f for d < f and 0
//             beyond, with f = P % of the normalized box's diagonal, P / 100 * sqrt(2).
//             A rectangle is not a kind of its own: it is {"type": "and", "of": [range on X,
//             range on Y]}, whose smooth edges fall off per axis (min of the two ramps) rather
//             than by the Euclidean distance of a lasso.
//   and, or   {"type": "and", "of": [BRUSH, ...], "norm": "minmax" | "lukasiewicz"}
//   not       {"type": "not", "of": [BRUSH]}
// BRUSH in "of" is the name of another brush of the list (forward references allowed) or an
// inline brush object. Every brush has an optional "name"; without one its name is derived
// from its parts: "Weight in [2000, 3000]", "angle(MPG, Weight) in [-10, 30]",
// "lasso(Weight, MPG) of 5 vertices", "~20%" appended
// when smooth, "(a AND b)" (min/max), "(a AND_L b)" (Lukasiewicz), "NOT a".
// A NaN cell gives DOI 0 for a range, angular or lasso brush that reads it.
//
// A brush file is {"brushes": [...], "doi": NAME}; "doi" names the brush whose DOI is the result
// (default: the last of the list).
#pragma once
#include "core/doi.h"
#include "core/json_fields.h"
#include "core/table.h"

#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace fcv {

// How one axis of a parallel-coordinates view places a column's values: the normalized axis
// coordinate y in [0, 1] (0 bottom, 1 top of the axis) is
//   t = (v - lo) / (hi - lo)     (0.5 when hi == lo: a constant column sits mid-axis)
//   t' = flip ? 1 - t : t
//   y = 0.5 + (t' - 0.5) * scale + pan
// NaN stays NaN (a missing cell).
struct AxisMapping {
  std::size_t column = 0;  // index into Table::columns (numeric)
  std::string name;        // the column's name
  double lo = 0, hi = 1;   // value range mapped onto the axis
  bool flip = false;
  double scale = 1, pan = 0;
  // Inline (axis_normalized below): the row-wise reference and the block evaluator share this one formula.
  double normalized(double v) const;
};

// AxisMapping::normalized with the mapping's fields as arguments (the block evaluator's loops
// keep them in registers).
inline double axis_normalized(double v, double lo, double hi, bool flip, double scale, double pan) {
  const double t_lin = (v - lo) / (hi > lo ? hi - lo : 1.0);  // unconditional: no control flow in a vectorized loop
  const double t = hi > lo ? t_lin : (v != v ? v : 0.5);
  const double tf = flip ? 1.0 - t : t;
  return 0.5 + (tf - 0.5) * scale + pan;
}
inline double AxisMapping::normalized(double v) const { return axis_normalized(v, lo, hi, flip, scale, pan); }

enum class AxisRangeMode { MinMax, CommonZero, CommonRange };

// The axes of a view, left to right (an axis may be omitted or repeated: deleted, duplicated).
struct AxisView {
  std::vector<AxisMapping> axes;
  AxisRangeMode mode = AxisRangeMode::MinMax;
  // Index of the left axis of the first gap joining columns a and b (either order), or -1.
  int gap_between(std::size_t column_a, std::size_t column_b) const;
};

// The view of a scene document: "axes" (column names or {"column", "flip", "scale", "pan",
// "range": [lo, hi]} objects; default: every numeric column in table order) and "mapping":
//   "minmax"       (default) each axis spans its column's finite min..max;
//   "common-zero"  zero at the same height h on every axis: h = max over axes of
//                  neg/(neg + pos) (neg = max(0, -min), pos = max(0, max)); each axis spans
//                  [-h s, (1-h) s] with s = max(neg / h, pos / (1 - h)) (0/0 terms dropped);
//   "common-range" every axis spans the min..max over all shown columns.
// An axis's own "range" replaces the mapping's for that axis. Throws InputError naming the
// file and field: unknown column, text column on a numeric axis, fewer than 2 axes.
AxisView parse_axis_view(const JsonFields& scene, const Table& table);
// Every numeric column in table order, per-axis min-max.
AxisView default_axis_view(const Table& table);

enum class BrushKind { Range, Angular, And, Or, Not, Lasso };

// A lasso brush's polygon: the vertices in the columns' values (for drawing it) and in the
// lasso's normalized view (brush.h's grammar: the polygon's bounding box mapped to [0, 1]^2).
struct LassoPolygon {
  std::vector<std::array<double, 2>> vertices;  // (x, y) in the values of the two columns
  double x_min = 0, x_extent = 1, y_min = 0, y_extent = 1;  // the bounding box, extents > 0
  std::vector<double> u, v;                     // the vertices normalized: (x - x_min) / x_extent, ...
  double falloff = 0;                           // f in normalized units (P / 100 * sqrt(2))
};

// The DOI of the point (x, y) (values of the lasso's two columns) for a lasso brush: the
// grammar's rule above; 0 if x or y is NaN. One function, compiled once (out of line, in
// brush.cpp), that both the row-wise reference and the block evaluator call, so that both give
// the same bits whatever the compiler does to the calling loops.
double lasso_brush_doi(double x, double y, const LassoPolygon& lasso);

struct BrushNode {
  BrushKind kind = BrushKind::Range;
  std::string name;
  // range: the column and its range; angular: the gap (left axis index in the view) and angles
  std::size_t column = 0;
  int gap = -1;
  double lo = 0, hi = 0;     // range: values; angular: degrees
  double falloff = 0;        // widening on each side, in the units of lo/hi
  FuzzyNorm norm = FuzzyNorm::MinMax;
  std::vector<int> children;  // indices into BrushSet::nodes, each before this node
  // lasso: the columns X (`column`) and Y (`column_y`) and the polygon
  std::size_t column_y = 0;
  LassoPolygon lasso;
};

struct BrushSet {
  std::string file;              // where the brushes came from (for messages)
  std::vector<BrushNode> nodes;  // children before parents (a topological order)
  std::vector<int> named;        // the brush list's entries, in file order
  int result = -1;               // the node whose DOI is the result ("doi")
  const BrushNode& node(int i) const { return nodes[std::size_t(i)]; }
  int find(const std::string& name) const;  // -1 if none
};

// Parses a brush document (see above). `file` names the source in errors; `doi` (if not empty)
// overrides the document's "doi". Throws InputError naming the file and the field.
BrushSet parse_brushes(const nlohmann::json& doc, const std::string& file, const Table& table, const AxisView& view,
                       const std::string& doi = "");
BrushSet load_brushes(const std::filesystem::path& path, const Table& table, const AxisView& view, const std::string& doi = "");

// Arc tangent in double written with selects only (Cephes atan: the argument reduced to
// |x| <= 0.66 by atan(x) = pi/2 + atan(-1/x) above tan(3 pi/8) and pi/4 + atan((x-1)/(x+1))
// above 0.66, then a 4/5 rational approximation; within 2 ulp of std::atan), so that the
// compiler vectorizes it over a block of rows and the row-wise reference computes the very
// same bits. NaN stays NaN.
inline double brush_atan(double x) {
  constexpr double kT3P8 = 2.41421356237309504880, kPio2 = 1.57079632679489661923, kPio4 = 0.785398163397448309616;
  constexpr double kMoreBits = 6.123233995736765886130e-17;
  const double ax = x < 0 ? -x : x;
  const bool big = ax > kT3P8, mid = !big & (ax > 0.66);
  const double num = big ? -1.0 : (mid ? ax - 1.0 : ax), den = big ? ax : (mid ? ax + 1.0 : 1.0);
  const double r = num / den;
  const double base = big ? kPio2 : (mid ? kPio4 : 0.0), more = big ? kMoreBits : (mid ? 0.5 * kMoreBits : 0.0);
  const double z = r * r;
  const double p = (((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z - 7.500855792314704667340e1) * z -
                    1.228866684490136173410e2) * z - 6.485021904942025371773e1;
  const double q = ((((z + 2.485846490142306297962e1) * z + 1.650270098316988542046e2) * z + 4.328810604912902668951e2) * z +
                    4.853903996359136964868e2) * z + 1.945506571482613964425e2;
  const double a = base + ((r * (z * p / q) + r) + more);
  return x < 0 ? -a : a;
}

// The segment angle (degrees) between normalized axis coordinates y_left and y_right in the
// normalized view (gap width 1): atan(y_right - y_left) by brush_atan. NaN if either is NaN.
inline double segment_angle_deg(double y_left, double y_right) { return brush_atan(y_right - y_left) * (180.0 / 3.14159265358979323846); }

// Reference: the DOI of one row, evaluating the tree recursively in double.
double brush_doi_of_row(const BrushSet& brushes, int node, const Table& table, const AxisView& view, std::size_t row);
// The DOI column of `node` (default: the result) over every row: chunks of rows in parallel;
// in each chunk, blocks of 512 rows (in L1) with the tree evaluated node by node, one tight
// loop per node over the block (the leaves read the table's double columns directly, the
// composites combine their children's blocks; the compiler vectorizes the loops). The same
// inline per-value functions as the reference (AxisMapping::normalized, segment_angle_deg,
// smooth_range_brush, fuzzy_and/or/not), so the result equals brush_doi_of_row bit for bit,
// for any thread count.
std::vector<double> brush_doi(const BrushSet& brushes, const Table& table, const AxisView& view, int threads, int node = -1);

}  // namespace fcv
