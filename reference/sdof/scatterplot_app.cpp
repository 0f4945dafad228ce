// The "scatterplot" application (applications.h; thesis §6.5.2, SDOF in a scatterplot linked
// to other views): a table's two numeric columns as dots, each row one object whose relevance
// is the row's DOI, with the axes (lines, ticks, labels, column names) one sharp object (r = 1)
// drawn first. Fields:
//   "dataset"                      a table (e.g. "cars")
//   "x", "y": column names         numeric columns
//   "radius": px                   the dots' radius (default 3); exact disc coverage (app_drawing.h)
//   "color": [r, g, b, a]          the dots' colour (default dark blue, a = 0.9)
//   relevance, one of (default: every row 1):
//   "brushes": file | {...}        a parcoords brush file (core/brush.h) evaluated on the same
//                                  table, in the view of "axes" / "mapping" (as a parcoords scene:
//                                  an angular brush needs its two axes adjacent), "doi" the brush
//   "doi_rows": file.csv           a per-row DOI column as `fcv render <parcoords scene> --out x.csv`
//                                  writes it: the column "doi_column" (default "doi"), one value per
//                                  table row, in [0, 1]
// Rows with NaN in x or y (cars has missing MPG and horsepower) are left out; how many is in
// the axes object's name ("axes (N rows without x or y left out)").
#include "core/brush.h"
#include "core/error.h"
#include "datasets/readers.h"
#include "datasets/registry.h"
#include "reference/sdof/app_drawing.h"
#include "reference/sdof/app_inputs.h"
#include "reference/sdof/applications.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace fcv::sdof {

namespace scatterplot_detail {

constexpr double kDefaultRadius = 3.0, kMaxRadius = 256.0;
constexpr double kMarginLeft = 64, kMarginBottom = 48, kMarginTop = 16, kMarginRight = 20;  // pixels around the plot
constexpr int kTargetTicks = 6;          // about this many ticks per axis
constexpr double kTickLength = 5, kAxisWidth = 1.25;
constexpr int kTickFontSize = 12, kTitleFontSize = 14;
constexpr int kLabelGap = 3;     // pixels between a tick and its label
constexpr int kTitleInset = 6;   // pixels from the frame's bottom edge (x title) and the plot's corner (y title)
constexpr draw::Rgba kAxisColour{0.15f, 0.15f, 0.15f, 1.0f}, kDefaultDotColour{0.12f, 0.3f, 0.72f, 0.9f};
constexpr draw::Rgba kPaper{1.0f, 1.0f, 1.0f, 1.0f};

// A "nice" axis: ticks every step (1, 2 or 5 times a power of ten) covering [lo, hi].
struct NiceAxis {
  double lo = 0, hi = 1, step = 1;
};
NiceAxis nice_axis(double lo, double hi) {
  if (!(hi > lo)) {
    lo -= 0.5;
    hi += 0.5;
  }
  const double raw = (hi - lo) / kTargetTicks, magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * magnitude >= raw) {
      step = m * magnitude;
      break;
    }
  return {std::floor(lo / step) * step, std::ceil(hi / step) * step, step};
}

std::string tick_label(double v, double step) {
  char buf[32];
  const int decimals = std::max(0, -int(std::floor(std::log10(step) + 1e-9)));
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::abs(v) < 0.5 * step * 1e-9 ? 0.0 : v);
  return buf;
}

const Column& numeric_column(const JsonFields& f, const std::string& key, const Table& t) {
  const std::string name = f.string(key);
  const Column* c = t.find(name);
  if (!c) {
    std::string known;
    for (const auto& col : t.columns) known += (known.empty() ? "" : ", ") + col.name;
    f.fail(key, "no column \"" + name + "\" in " + t.name + " (columns: " + known + ")");
  }
  if (!c->numeric) f.fail(key, "column \"" + name + "\" is text, expected a numeric column");
  return *c;
}

std::vector<double> row_relevance(const Scene& scene, const JsonFields& f, const Table& table) {
  if (f.has("brushes") && f.has("doi_rows")) f.fail("doi_rows", "give either \"brushes\" or \"doi_rows\", not both");
  if (f.has("brushes")) {
    const AxisView view = parse_axis_view(f, table);
    const std::string doi = f.string("doi", "");
    const auto& b = scene.json.at("brushes");
    BrushSet brushes;
    if (b.is_object()) brushes = parse_brushes(b, f.file() + ": brushes", table, view, doi);
    else brushes = load_brushes(input_file(scene, f, "brushes"), table, view, doi);
    return brush_doi(brushes, table, view, 1);
  }
  if (f.has("doi_rows")) {
    const auto path = input_file(scene, f, "doi_rows");
    const std::string column = f.string("doi_column", "doi");
    const Table rows = read_csv(path, {column});
    const Column* c = rows.find(column);
    if (!c) f.fail("doi_column", "no column \"" + column + "\" in " + path.string());
    if (c->values.size() != table.rows())
      f.fail("doi_rows", path.string() + " has " + std::to_string(c->values.size()) + " rows, the table " +
                             std::to_string(table.rows()));
    for (std::size_t i = 0; i < c->values.size(); ++i)
      if (!(c->values[i] >= 0 && c->values[i] <= 1))
        fail_input(path.string(), "line " + std::to_string(i + 2) + ": column \"" + column + "\": expected a DOI in [0, 1]");
    return c->values;
  }
  return std::vector<double>(table.rows(), 1.0);
}

draw::Rgba colour_field(const JsonFields& f, const std::string& key, const draw::Rgba& fallback) {
  if (!f.has(key)) return fallback;
  const auto v = f.numbers(key, 4);
  for (double c : v)
    if (!(c >= 0 && c <= 1)) f.fail(key, "expected [r, g, b, a] in [0, 1]");
  return {float(v[0]), float(v[1]), float(v[2]), float(v[3])};
}

struct Plot {
  double left, top, right, bottom;  // the plot area in frame pixels
  NiceAxis ax, ay;
  double px(double v) const { return left + (v - ax.lo) / (ax.hi - ax.lo) * (right - left); }
  double py(double v) const { return bottom - (v - ay.lo) / (ay.hi - ay.lo) * (bottom - top); }
};

Object axes_object(const Plot& p, const std::string& x_name, const std::string& y_name, std::size_t skipped, int width, int height) {
  draw::Layer layer(draw::PixelBox{0, 0, width, height});
  draw::Mask lines(layer.box);
  draw::cover_line(lines, {p.left, p.bottom}, {p.right, p.bottom}, kAxisWidth);
  draw::cover_line(lines, {p.left, p.bottom}, {p.left, p.top}, kAxisWidth);
  const double eps = 1e-9;
  for (double v = p.ax.lo; v <= p.ax.hi + eps * p.ax.step; v += p.ax.step) {
    const double x = p.px(v);
    draw::cover_line(lines, {x, p.bottom}, {x, p.bottom + kTickLength}, kAxisWidth);
    const TextLayer t = render_text_layer(tick_label(v, p.ax.step), kTickFontSize, kAxisColour);
    draw::paint_text(layer, t, int(std::lround(x)) - t.layer.width / 2 - t.dx, int(std::lround(p.bottom + kTickLength)) + kLabelGap - t.dy);
  }
  for (double v = p.ay.lo; v <= p.ay.hi + eps * p.ay.step; v += p.ay.step) {
    const double y = p.py(v);
    draw::cover_line(lines, {p.left - kTickLength, y}, {p.left, y}, kAxisWidth);
    const TextLayer t = render_text_layer(tick_label(v, p.ay.step), kTickFontSize, kAxisColour);
    draw::paint_text(layer, t, int(std::lround(p.left - kTickLength)) - kLabelGap - t.layer.width - t.dx, int(std::lround(y)) - t.layer.height / 2 - t.dy);
  }
  draw::paint(layer, lines, kAxisColour);
  const TextLayer xt = render_text_layer(x_name, kTitleFontSize, kAxisColour);
  draw::paint_text(layer, xt, int(0.5 * (p.left + p.right)) - xt.layer.width / 2 - xt.dx, height - kTitleInset);
  const TextLayer yt = render_text_layer(y_name, kTitleFontSize, kAxisColour);
  draw::paint_text(layer, yt, int(p.left) + kTitleInset, int(p.top) - yt.dy);
  std::string name = "axes";
  if (skipped > 0) name += " (" + std::to_string(skipped) + " rows without x or y left out)";
  return draw::make_object(name, 1.0, std::move(layer));
}

Frame build_scatterplot(const Scene& scene, int /*threads*/) {
  const JsonFields f = scene.fields();
  const auto dataset = load_dataset_cached(scene.dataset);
  const Table* table = dataset->table();
  if (!table) f.fail("dataset", "expected a table (e.g. cars), got a " + std::string(dataset->kind()));
  const Column& xc = numeric_column(f, "x", *table);
  const Column& yc = numeric_column(f, "y", *table);
  const double radius = f.number("radius", kDefaultRadius, 0.0, kMaxRadius);
  const draw::Rgba dot_colour = colour_field(f, "color", kDefaultDotColour);
  const std::vector<double> relevance = row_relevance(scene, f, *table);

  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  std::size_t skipped = 0;
  for (std::size_t r = 0; r < table->rows(); ++r) {
    if (!std::isfinite(xc.values[r]) || !std::isfinite(yc.values[r])) {
      ++skipped;
      continue;
    }
    x_lo = std::min(x_lo, xc.values[r]), x_hi = std::max(x_hi, xc.values[r]);
    y_lo = std::min(y_lo, yc.values[r]), y_hi = std::max(y_hi, yc.values[r]);
  }
  if (skipped == table->rows()) f.fail("x", "no row has finite values in both \"" + xc.name + "\" and \"" + yc.name + "\"");

  Frame frame;
  frame.width = scene.width;
  frame.height = scene.height;
  Plot p{kMarginLeft, kMarginTop, frame.width - kMarginRight, frame.height - kMarginBottom, nice_axis(x_lo, x_hi), nice_axis(y_lo, y_hi)};
  if (!(p.right > p.left + 1) || !(p.bottom > p.top + 1)) f.fail("image", "too small for the scatterplot's margins");
  frame.objects.push_back(draw::background_object(frame.width, frame.height, kPaper));
  frame.objects.push_back(axes_object(p, xc.name, yc.name, skipped, frame.width, frame.height));
  const Column* names = table->columns.empty() || table->columns.front().numeric ? nullptr : &table->columns.front();
  for (std::size_t r = 0; r < table->rows(); ++r) {
    if (!std::isfinite(xc.values[r]) || !std::isfinite(yc.values[r])) continue;
    const double cx = p.px(xc.values[r]), cy = p.py(yc.values[r]);
    const draw::PixelBox box = draw::pixel_box(cx - radius, cy - radius, cx + radius, cy + radius, frame.width, frame.height);
    draw::Layer layer(box);
    draw::Mask m(box);
    draw::cover_disc(m, cx, cy, radius);
    draw::paint(layer, m, dot_colour);
    const std::string name = "row " + std::to_string(r) + (names ? ": " + names->text[r] : "");
    frame.objects.push_back(draw::make_object(name, relevance[r], std::move(layer)));
  }
  return frame;
}

}  // namespace scatterplot_detail

FCV_SDOF_APPLICATION(scatterplot, "scatterplot", scatterplot_detail::build_scatterplot);

}  // namespace fcv::sdof
