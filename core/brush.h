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
//   and, or   {"type": "and", "of": [BRUSH, ...], "norm": "minmax" | "lukasiewicz"}
//   not       {"type": "not", "of": [BRUSH]}
// BRUSH in "of" is the name of another brush of the list (forward references allowed) or an
// inline brush object. Every brush has an optional "name"; without one its name is derived
// from its parts: "Weight in [2000, 3000]", "angle(MPG, Weight) in [-10, 30]", "~20%" appended
// when smooth, "(a AND b)" (min/max), "(a AND_L b)" (Lukasiewicz), "NOT a".
// A NaN cell gives DOI 0 for a range or angular brush that reads it.
//
// A brush file is {"brushes": [...], "doi": NAME}; "doi" names the brush whose DOI is the result
// (default: the last of the list).
#pragma once
#include "core/doi.h"
#include "core/json_fields.h"
#include "core/table.h"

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
  double normalized(double v) const;
};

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

enum class BrushKind { Range, Angular, And, Or, Not };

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

// The segment angle (degrees) between normalized axis coordinates y_left and y_right in the
// normalized view (gap width 1): atan(y_right - y_left). NaN if either is NaN.
double segment_angle_deg(double y_left, double y_right);

// Reference: the DOI of one row, evaluating the tree recursively in double.
double brush_doi_of_row(const BrushSet& brushes, int node, const Table& table, const AxisView& view, std::size_t row);
// The DOI column of `node` (default: the result) over every row: blocks of rows in parallel, the
// tree evaluated node by node over a block with the same per-value functions as the reference,
// so the result equals brush_doi_of_row bit for bit, for any thread count.
std::vector<double> brush_doi(const BrushSet& brushes, const Table& table, const AxisView& view, int threads, int node = -1);

}  // namespace fcv
