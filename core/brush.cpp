// The brush language and its evaluator (core/brush.h; TECHNIQUES.md §3, §4).
// No trapping maths in this file (before every include, so that the inline per-value functions
// of core/doi.h and core/brush.h compile with it too): lets the compiler if-convert the
// comparisons of the brush formulas and vectorize the block evaluator's loops. It changes no
// value (only whether a comparison or division may be evaluated speculatively), so the row-wise
// reference, also here, and every other file including the headers compute the same bits.
// (GCC only: clang has no per-file optimize pragma and warns about it; the fuzz build uses clang.)
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("no-trapping-math")
#endif
#include "core/brush.h"

#include "core/error.h"
#include "core/parallel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

namespace fcv {

namespace {

std::string format_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

std::string column_names(const Table& t) {
  std::string s;
  for (const auto& c : t.columns) s += (s.empty() ? "" : ", ") + c.name;
  return s;
}

// The numeric column `name`; InputError naming `f`'s file and `key` when unknown or text.
std::size_t numeric_column(const Table& t, const std::string& name, const JsonFields& f, const std::string& key) {
  for (std::size_t i = 0; i < t.columns.size(); ++i) {
    if (t.columns[i].name != name) continue;
    if (!t.columns[i].numeric) f.fail(key, "column '" + name + "' is a text column; a numeric axis or brush needs a numeric one");
    return i;
  }
  f.fail(key, "unknown column '" + name + "' (columns: " + column_names(t) + ")");
}

// Finite min and max of a column (NaN, NaN when it has no finite value).
std::array<double, 2> finite_range(const Column& c) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : c.values)
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (lo > hi) return {0.0, 0.0};  // no finite value: a constant (empty) axis
  return {lo, hi};
}

}  // namespace

int AxisView::gap_between(std::size_t a, std::size_t b) const {
  for (std::size_t i = 0; i + 1 < axes.size(); ++i)
    if ((axes[i].column == a && axes[i + 1].column == b) || (axes[i].column == b && axes[i + 1].column == a)) return int(i);
  return -1;
}

AxisView default_axis_view(const Table& table) {
  AxisView v;
  for (std::size_t i = 0; i < table.columns.size(); ++i) {
    if (!table.columns[i].numeric) continue;
    AxisMapping m;
    m.column = i;
    m.name = table.columns[i].name;
    const auto r = finite_range(table.columns[i]);
    m.lo = r[0];
    m.hi = r[1];
    v.axes.push_back(m);
  }
  return v;
}

AxisView parse_axis_view(const JsonFields& scene, const Table& table) {
  AxisView view;
  std::vector<bool> own_range;
  if (!scene.has("axes")) {
    view = default_axis_view(table);
    own_range.assign(view.axes.size(), false);
  } else {
    const auto& list = scene.json().at("axes");
    if (!list.is_array()) scene.fail("axes", "expected an array of column names or {\"column\": ...} objects");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string key = "axes[" + std::to_string(i) + "]";
      AxisMapping m;
      bool has_range = false;
      if (list[i].is_string()) {
        m.name = list[i].get<std::string>();
        m.column = numeric_column(table, m.name, scene, key);
      } else if (list[i].is_object()) {
        const JsonFields a(list[i], scene.file(), scene.field(key));
        a.warn_unknown({"column", "flip", "scale", "pan", "range"});
        m.name = a.string("column");
        m.column = numeric_column(table, m.name, a, "column");
        m.flip = a.boolean("flip", false);
        m.scale = a.number("scale", 1.0);
        if (m.scale <= 0) a.fail("scale", "expected a number > 0 (use \"flip\" to reverse an axis)");
        m.pan = a.number("pan", 0.0);
        if (a.has("range")) {
          const auto r = a.numbers("range", 2);
          if (!(r[0] < r[1])) a.fail("range", "expected [lo, hi] with lo < hi");
          m.lo = r[0];
          m.hi = r[1];
          has_range = true;
        }
      } else {
        scene.fail(key, "expected a column name or {\"column\": ...}");
      }
      view.axes.push_back(m);
      own_range.push_back(has_range);
    }
  }
  if (view.axes.size() < 2)
    scene.fail("axes", "expected at least 2 numeric axes, got " + std::to_string(view.axes.size()) + " (columns: " + column_names(table) + ")");
  const std::string mode = scene.choice("mapping", {"minmax", "common-zero", "common-range"}, "minmax");
  view.mode = mode == "minmax" ? AxisRangeMode::MinMax : mode == "common-zero" ? AxisRangeMode::CommonZero : AxisRangeMode::CommonRange;

  std::vector<std::array<double, 2>> ranges;
  for (const auto& a : view.axes) ranges.push_back(finite_range(table.columns[a.column]));
  double common_lo = ranges[0][0], common_hi = ranges[0][1], h = 0;
  for (const auto& r : ranges) {
    common_lo = std::min(common_lo, r[0]);
    common_hi = std::max(common_hi, r[1]);
    const double neg = std::max(0.0, -r[0]), pos = std::max(0.0, r[1]);
    if (neg + pos > 0) h = std::max(h, neg / (neg + pos));
  }
  for (std::size_t i = 0; i < view.axes.size(); ++i) {
    if (own_range[i]) continue;
    AxisMapping& a = view.axes[i];
    if (view.mode == AxisRangeMode::MinMax) {
      a.lo = ranges[i][0];
      a.hi = ranges[i][1];
    } else if (view.mode == AxisRangeMode::CommonRange) {
      a.lo = common_lo;
      a.hi = common_hi;
    } else {
      const double neg = std::max(0.0, -ranges[i][0]), pos = std::max(0.0, ranges[i][1]);
      double s = 0;
      if (h > 0) s = std::max(s, neg / h);
      if (h < 1) s = std::max(s, pos / (1 - h));
      a.lo = -h * s;
      a.hi = (1 - h) * s;
    }
  }
  return view;
}

// ---- brushes

int BrushSet::find(const std::string& name) const {
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].name == name) return int(i);
  return -1;
}

namespace {

struct BrushParser {
  const std::string& file;
  const Table& table;
  const AxisView& view;
  const nlohmann::json& list;
  BrushSet out;
  std::map<std::string, std::size_t> entry_of_name;  // explicit names -> list index
  std::vector<int> built;                            // list index -> node (-1 not yet)
  std::vector<bool> visiting;

  int build_entry(std::size_t i) {
    const JsonFields f(list[i], file, "brushes[" + std::to_string(i) + "]");
    if (built[i] >= 0) return built[i];
    if (visiting[i]) f.fail("of", "cyclic composite: brush '" + list[i].value("name", std::string("?")) + "' contains itself");
    visiting[i] = true;
    const int n = build(f);
    visiting[i] = false;
    built[i] = n;
    return n;
  }

  int add(BrushNode n) {
    out.nodes.push_back(std::move(n));
    return int(out.nodes.size() - 1);
  }

  // A lasso brush (brush.h's grammar): its two columns, its polygon and the normalized view.
  void build_lasso(const JsonFields& f, BrushNode& n) {
    n.kind = BrushKind::Lasso;
    const double smooth = f.number("smooth", 0.0);
    if (smooth < 0) f.fail("smooth", "expected a widening percentage >= 0, got " + format_number(smooth));
    if (!f.has("axes") || !f.json().at("axes").is_array() || f.json().at("axes").size() != 2 || !f.json().at("axes")[0].is_string() ||
        !f.json().at("axes")[1].is_string())
      f.fail("axes", "expected two column names [X, Y]");
    const std::string x = f.json().at("axes")[0].get<std::string>(), y = f.json().at("axes")[1].get<std::string>();
    n.column = numeric_column(table, x, f, "axes");
    n.column_y = numeric_column(table, y, f, "axes");
    if (!f.has("polygon") || !f.json().at("polygon").is_array()) f.fail("polygon", "expected an array of [x, y] vertices");
    const auto& poly = f.json().at("polygon");
    if (poly.size() < 3) f.fail("polygon", "expected at least 3 vertices [x, y], got " + std::to_string(poly.size()));
    LassoPolygon& l = n.lasso;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const std::string key = "polygon[" + std::to_string(i) + "]";
      const auto& p = poly[i];
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) f.fail(key, "expected a vertex [x, y] of two numbers");
      const double px = p[0].get<double>(), py = p[1].get<double>();
      if (!std::isfinite(px) || !std::isfinite(py)) f.fail(key, "expected finite coordinates, got [" + format_number(px) + ", " + format_number(py) + "]");
      l.vertices.push_back({px, py});
    }
    double x_max = l.vertices[0][0], y_max = l.vertices[0][1];
    l.x_min = x_max;
    l.y_min = y_max;
    for (const auto& p : l.vertices) {
      l.x_min = std::min(l.x_min, p[0]);
      x_max = std::max(x_max, p[0]);
      l.y_min = std::min(l.y_min, p[1]);
      y_max = std::max(y_max, p[1]);
    }
    l.x_extent = x_max - l.x_min;
    l.y_extent = y_max - l.y_min;
    if (!(l.x_extent > 0) || !(l.y_extent > 0))
      f.fail("polygon", "the polygon's bounding box has no " + std::string(l.x_extent > 0 ? "height" : "width") + " (it encloses no area)");
    for (const auto& p : l.vertices) {
      l.u.push_back((p[0] - l.x_min) / l.x_extent);
      l.v.push_back((p[1] - l.y_min) / l.y_extent);
    }
    l.falloff = smooth / 100.0 * std::sqrt(2.0);
    n.name = "lasso(" + x + ", " + y + ") of " + std::to_string(poly.size()) + " vertices" + (smooth > 0 ? " ~" + format_number(smooth) + "%" : "");
  }

  int build(const JsonFields& f) {
    if (!f.json().is_object()) throw InputError(file + ": " + f.path() + ": expected a brush object");
    f.warn_unknown({"name", "type", "axis", "range", "axes", "angles", "smooth", "of", "norm", "polygon"});
    const std::string type = f.choice("type", {"range", "angular", "and", "or", "not", "lasso"});
    BrushNode n;
    if (type == "lasso") {
      build_lasso(f, n);
    } else if (type == "range" || type == "angular") {
      const double smooth = f.number("smooth", 0.0);
      if (smooth < 0) f.fail("smooth", "expected a widening percentage >= 0, got " + format_number(smooth));
      const std::string suffix = smooth > 0 ? " ~" + format_number(smooth) + "%" : "";
      if (type == "range") {
        n.kind = BrushKind::Range;
        const std::string axis = f.string("axis");
        n.column = numeric_column(table, axis, f, "axis");
        const auto r = f.numbers("range", 2);
        if (!(r[0] <= r[1])) f.fail("range", "expected [lo, hi] with lo <= hi");
        n.lo = r[0];
        n.hi = r[1];
        n.name = axis + " in [" + format_number(r[0]) + ", " + format_number(r[1]) + "]" + suffix;
      } else {
        n.kind = BrushKind::Angular;
        if (!f.has("axes") || !f.json().at("axes").is_array() || f.json().at("axes").size() != 2 || !f.json().at("axes")[0].is_string() ||
            !f.json().at("axes")[1].is_string())
          f.fail("axes", "expected two column names [A, B]");
        const std::string a = f.json().at("axes")[0].get<std::string>(), b = f.json().at("axes")[1].get<std::string>();
        const std::size_t ca = numeric_column(table, a, f, "axes"), cb = numeric_column(table, b, f, "axes");
        n.gap = view.gap_between(ca, cb);
        if (n.gap < 0) {
          std::string order;
          for (const auto& ax : view.axes) order += (order.empty() ? "" : ", ") + ax.name;
          f.fail("axes", "an angular brush needs two adjacent axes; '" + a + "' and '" + b + "' are not adjacent in the view (axes: " + order + ")");
        }
        const auto t = f.numbers("angles", 2);
        if (!(t[0] > -90 && t[1] < 90 && t[0] <= t[1])) f.fail("angles", "expected [t0, t1] degrees with -90 < t0 <= t1 < 90");
        n.lo = t[0];
        n.hi = t[1];
        n.name = "angle(" + view.axes[std::size_t(n.gap)].name + ", " + view.axes[std::size_t(n.gap) + 1].name + ") in [" + format_number(t[0]) +
                 ", " + format_number(t[1]) + "]" + suffix;
      }
      n.falloff = smooth / 100.0 * (n.hi - n.lo);
    } else {
      n.kind = type == "and" ? BrushKind::And : type == "or" ? BrushKind::Or : BrushKind::Not;
      if (type != "not") n.norm = f.choice("norm", {"minmax", "lukasiewicz"}, "minmax") == "minmax" ? FuzzyNorm::MinMax : FuzzyNorm::Lukasiewicz;
      if (!f.has("of") || !f.json().at("of").is_array()) f.fail("of", "expected an array of brush names or brush objects");
      const auto& of = f.json().at("of");
      if (of.empty()) f.fail("of", "empty composite: expected at least one brush");
      if (type == "not" && of.size() != 1) f.fail("of", "expected exactly one brush to negate, got " + std::to_string(of.size()));
      for (std::size_t k = 0; k < of.size(); ++k) {
        const std::string key = "of[" + std::to_string(k) + "]";
        if (of[k].is_string()) {
          const std::string ref = of[k].get<std::string>();
          auto it = entry_of_name.find(ref);
          if (it == entry_of_name.end()) f.fail(key, "unknown brush '" + ref + "' (a composite names brushes of the list by their \"name\")");
          n.children.push_back(build_entry(it->second));
        } else if (of[k].is_object()) {
          n.children.push_back(build(JsonFields(of[k], file, f.field(key))));
        } else {
          f.fail(key, "expected a brush name or a brush object");
        }
      }
      if (n.kind == BrushKind::Not) {
        n.name = "NOT " + out.node(n.children[0]).name;
      } else {
        const std::string op = std::string(n.kind == BrushKind::And ? " AND" : " OR") + (n.norm == FuzzyNorm::Lukasiewicz ? "_L " : " ");
        n.name = "(";
        for (std::size_t k = 0; k < n.children.size(); ++k) n.name += (k ? op : "") + out.node(n.children[k]).name;
        n.name += ")";
      }
    }
    if (f.has("name")) {
      n.name = f.string("name");
      if (n.name.empty()) f.fail("name", "expected a non-empty name");
    }
    return add(std::move(n));
  }
};

}  // namespace

BrushSet parse_brushes(const nlohmann::json& doc, const std::string& file, const Table& table, const AxisView& view, const std::string& doi) {
  const JsonFields top(doc, file);
  if (!doc.is_object() || !doc.contains("brushes") || !doc.at("brushes").is_array())
    throw InputError(file + ": brushes: expected {\"brushes\": [brush, ...]}");
  const auto& list = doc.at("brushes");
  if (list.empty()) top.fail("brushes", "expected at least one brush");
  BrushParser p{file, table, view, list, BrushSet{file, {}, {}, -1}, {}, std::vector<int>(list.size(), -1), std::vector<bool>(list.size(), false)};
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (!list[i].is_object()) top.fail("brushes[" + std::to_string(i) + "]", "expected a brush object");
    if (list[i].contains("name") && list[i]["name"].is_string()) {
      const std::string name = list[i]["name"].get<std::string>();
      if (!p.entry_of_name.emplace(name, i).second)
        top.fail("brushes[" + std::to_string(i) + "].name", "brush name '" + name + "' given twice");
    }
  }
  for (std::size_t i = 0; i < list.size(); ++i) p.out.named.push_back(p.build_entry(i));
  const std::string wanted = doi.empty() ? top.string("doi", "") : doi;
  if (wanted.empty()) {
    p.out.result = p.out.named.back();
  } else {
    for (int n : p.out.named)
      if (p.out.node(n).name == wanted) p.out.result = n;
    if (p.out.result < 0) {
      std::string names;
      for (int n : p.out.named) names += (names.empty() ? "" : ", ") + std::string("'") + p.out.node(n).name + "'";
      top.fail("doi", "no brush named '" + wanted + "' (brushes: " + names + ")");
    }
  }
  return p.out;
}

BrushSet load_brushes(const std::filesystem::path& path, const Table& table, const AxisView& view, const std::string& doi) {
  return parse_brushes(read_json_file(path), path.string(), table, view, doi);
}

// ---- evaluation

double lasso_brush_doi(double x, double y, const LassoPolygon& l) {
  if (std::isnan(x) || std::isnan(y)) return 0.0;
  const double u = (x - l.x_min) / l.x_extent, v = (y - l.y_min) / l.y_extent;
  // Beyond the unit box widened by the falloff the distance to the polygon is >= f: DOI 0.
  if (!(u >= -l.falloff && u <= 1.0 + l.falloff && v >= -l.falloff && v <= 1.0 + l.falloff)) return 0.0;
  const std::size_t count = l.u.size();
  bool inside = false;  // even-odd rule: crossings of the ray from (u, v) towards +u
  for (std::size_t i = 0, j = count - 1; i < count; j = i++) {
    const double ui = l.u[i], vi = l.v[i], uj = l.u[j], vj = l.v[j];
    if ((vi > v) != (vj > v) && u < ui + (uj - ui) * (v - vi) / (vj - vi)) inside = !inside;
  }
  if (inside) return 1.0;
  double d2 = std::numeric_limits<double>::infinity();  // squared distance to the nearest edge
  for (std::size_t i = 0, j = count - 1; i < count; j = i++) {
    const double eu = l.u[i] - l.u[j], ev = l.v[i] - l.v[j], pu = u - l.u[j], pv = v - l.v[j];
    const double length2 = eu * eu + ev * ev;
    const double t = length2 > 0 ? std::clamp((pu * eu + pv * ev) / length2, 0.0, 1.0) : 0.0;
    const double du = pu - t * eu, dv = pv - t * ev;
    d2 = std::min(d2, du * du + dv * dv);
  }
  if (d2 == 0) return 1.0;  // on the boundary: inside, as the range brush's closed interval
  const double d = std::sqrt(d2);
  return l.falloff > 0 && d < l.falloff ? 1.0 - d / l.falloff : 0.0;
}

namespace {

// The DOI of a leaf brush for one row (TECHNIQUES.md §4: smooth range and angular brushes).
inline double leaf_doi(const BrushNode& n, const Table& table, const AxisView& view, std::size_t row) {
  if (n.kind == BrushKind::Lasso) return lasso_brush_doi(table.columns[n.column].values[row], table.columns[n.column_y].values[row], n.lasso);
  double x;
  if (n.kind == BrushKind::Range) {
    x = table.columns[n.column].values[row];
  } else {
    const AxisMapping& l = view.axes[std::size_t(n.gap)];
    const AxisMapping& r = view.axes[std::size_t(n.gap) + 1];
    x = segment_angle_deg(l.normalized(table.columns[l.column].values[row]), r.normalized(table.columns[r.column].values[row]));
  }
  return std::isnan(x) ? 0.0 : smooth_range_brush(x, n.lo, n.hi, n.falloff);
}

// Combines children's DOIs left to right with the node's operator (core/doi.h).
inline double combine(const BrushNode& n, double acc, double next) {
  return n.kind == BrushKind::And ? fuzzy_and(acc, next, n.norm) : fuzzy_or(acc, next, n.norm);
}

}  // namespace

double brush_doi_of_row(const BrushSet& b, int node, const Table& table, const AxisView& view, std::size_t row) {
  const BrushNode& n = b.node(node);
  switch (n.kind) {
    case BrushKind::Range:
    case BrushKind::Angular:
    case BrushKind::Lasso:
      return leaf_doi(n, table, view, row);
    case BrushKind::Not:
      return fuzzy_not(brush_doi_of_row(b, n.children[0], table, view, row));
    default: {
      double acc = brush_doi_of_row(b, n.children[0], table, view, row);
      for (std::size_t k = 1; k < n.children.size(); ++k) acc = combine(n, acc, brush_doi_of_row(b, n.children[k], table, view, row));
      return acc;
    }
  }
}

namespace {

// One leaf over a block of `count` rows from r0, reading the columns directly; the loops are
// branch-free so that the compiler vectorizes them, and they call the reference's inline
// per-value functions (leaf_doi's formula split into its steps, value for value the same).
// Every parameter by value (kept in registers: the loops vectorize).
void range_block(const double* __restrict x, std::size_t count, double* __restrict v, double lo, double hi, double f) {
  for (std::size_t k = 0; k < count; ++k) {
    const double d = smooth_range_brush(x[k], lo, hi, f);
    v[k] = x[k] != x[k] ? 0.0 : d;
  }
}

template <bool kLeftFlip, bool kRightFlip>
void angular_block(const double* __restrict xl, const double* __restrict xr, std::size_t count, double* __restrict v, double l_lo, double l_hi,
                   double l_scale, double l_pan, double r_lo, double r_hi, double r_scale, double r_pan, double lo, double hi, double f) {
  for (std::size_t k = 0; k < count; ++k) {
    const double theta = segment_angle_deg(axis_normalized(xl[k], l_lo, l_hi, kLeftFlip, l_scale, l_pan),
                                           axis_normalized(xr[k], r_lo, r_hi, kRightFlip, r_scale, r_pan));
    const double d = smooth_range_brush(theta, lo, hi, f);
    v[k] = theta != theta ? 0.0 : d;
  }
}

void leaf_block(const BrushNode& n, const Table& table, const AxisView& view, std::size_t r0, std::size_t count, double* v) {
  if (n.kind == BrushKind::Lasso) {  // per row (a loop over the polygon's edges): the reference's one function
    const double* x = table.columns[n.column].values.data() + r0;
    const double* y = table.columns[n.column_y].values.data() + r0;
    for (std::size_t k = 0; k < count; ++k) v[k] = lasso_brush_doi(x[k], y[k], n.lasso);
    return;
  }
  if (n.kind == BrushKind::Range) return range_block(table.columns[n.column].values.data() + r0, count, v, n.lo, n.hi, n.falloff);
  const AxisMapping& l = view.axes[std::size_t(n.gap)];
  const AxisMapping& r = view.axes[std::size_t(n.gap) + 1];
  const double* xl = table.columns[l.column].values.data() + r0;
  const double* xr = table.columns[r.column].values.data() + r0;
  // the flips as template arguments (constants in the loop)
  auto run = [&](auto fn) { fn(xl, xr, count, v, l.lo, l.hi, l.scale, l.pan, r.lo, r.hi, r.scale, r.pan, n.lo, n.hi, n.falloff); };
  if (l.flip && r.flip) run(angular_block<true, true>);
  else if (l.flip) run(angular_block<true, false>);
  else if (r.flip) run(angular_block<false, true>);
  else run(angular_block<false, false>);
}

}  // namespace

std::vector<double> brush_doi(const BrushSet& b, const Table& table, const AxisView& view, int threads, int node) {
  if (node < 0) node = b.result;
  const std::size_t rows = table.rows();
  std::vector<double> out(rows);
  // The nodes the result depends on, in the set's topological order (children first).
  std::vector<bool> needed(b.nodes.size(), false);
  needed[std::size_t(node)] = true;
  for (int i = node; i >= 0; --i)
    if (needed[std::size_t(i)])
      for (int c : b.node(i).children) needed[std::size_t(c)] = true;
  std::vector<int> slot(std::size_t(node) + 1, -1);  // node -> its block buffer
  int slots = 0;
  for (int i = 0; i <= node; ++i)
    if (needed[std::size_t(i)]) slot[std::size_t(i)] = slots++;
  constexpr std::size_t kBlock = 512, kChunk = 1 << 16;
  const std::size_t chunks = (rows + kChunk - 1) / kChunk;
  parallel_for(0, chunks, threads, [&](std::size_t ch) {
    std::vector<double> buf(std::size_t(slots) * kBlock);
    for (std::size_t r0 = ch * kChunk; r0 < std::min(rows, (ch + 1) * kChunk); r0 += kBlock) {
      const std::size_t count = std::min(kBlock, rows - r0);
      for (int i = 0; i <= node; ++i) {
        if (!needed[std::size_t(i)]) continue;
        const BrushNode& n = b.node(i);
        double* __restrict v = i == node ? out.data() + r0 : buf.data() + std::size_t(slot[std::size_t(i)]) * kBlock;
        auto child = [&](std::size_t c) -> const double* {
          const int ci = n.children[c];
          return buf.data() + std::size_t(slot[std::size_t(ci)]) * kBlock;
        };
        if (n.kind == BrushKind::Range || n.kind == BrushKind::Angular || n.kind == BrushKind::Lasso) {
          leaf_block(n, table, view, r0, count, v);
        } else if (n.kind == BrushKind::Not) {
          const double* c = child(0);
          for (std::size_t k = 0; k < count; ++k) v[k] = fuzzy_not(c[k]);
        } else {
          const double* c0 = child(0);
          if (v != c0) std::copy(c0, c0 + count, v);
          const bool and_ = n.kind == BrushKind::And, minmax = n.norm == FuzzyNorm::MinMax;
          for (std::size_t c = 1; c < n.children.size(); ++c) {
            const double* __restrict w = child(c);
            if (and_ && minmax)
              for (std::size_t k = 0; k < count; ++k) v[k] = fuzzy_and(v[k], w[k], FuzzyNorm::MinMax);
            else if (and_)
              for (std::size_t k = 0; k < count; ++k) v[k] = fuzzy_and(v[k], w[k], FuzzyNorm::Lukasiewicz);
            else if (minmax)
              for (std::size_t k = 0; k < count; ++k) v[k] = fuzzy_or(v[k], w[k], FuzzyNorm::MinMax);
            else
              for (std::size_t k = 0; k < count; ++k) v[k] = fuzzy_or(v[k], w[k], FuzzyNorm::Lukasiewicz);
          }
        }
      }
    }
  });
  return out;
}

}  // namespace fcv
