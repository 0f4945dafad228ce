// The scatterplot view of flowfc (scatterplot.h; thesis §4.2, TECHNIQUES.md §3): the view's
// fields, its geometry, the points as exact-coverage splats in DOI order, the brushes' outlines
// and the axes.
#include "reference/flowfc/scatterplot.h"

#include "core/draw2d.h"
#include "core/error.h"
#include "core/text_layer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

namespace fcv::flowfc {

namespace scatter_detail {

// Margins around the axes' frame, as fractions of the image's width (left, right) and height
// (top, bottom): room for the tick labels and the axes' names.
constexpr double kMarginLeft = 0.13, kMarginRight = 0.04, kMarginTop = 0.07, kMarginBottom = 0.11;
constexpr double kFontFraction = 1.0 / 40;  // of the image's smaller side
constexpr int kMinFontSize = 8;
constexpr int kTargetTicks = 5;             // about this many ticks per axis
constexpr double kTickLength = 4, kFrameWidth = 1, kOutlineWidth = 1.5;
constexpr std::array<float, 3> kBackground{0, 0, 0};
constexpr std::array<float, 3> kContextGrey{0.30f, 0.30f, 0.30f}, kFocusRed{0.90f, 0.04f, 0.02f};
constexpr std::array<float, 3> kAxisColour{0.75f, 0.75f, 0.75f}, kOutlineColour{1.0f, 0.80f, 0.05f};
constexpr int kOctagon = 8;
constexpr double kPi = 3.14159265358979323846;

// The numeric column `name`; InputError naming the field otherwise.
std::size_t scatter_column(const Table& t, const std::string& name, const JsonFields& f, const std::string& key) {
  std::string names;
  for (std::size_t i = 0; i < t.columns.size(); ++i) {
    if (t.columns[i].name == name) {
      if (!t.columns[i].numeric) f.fail(key, "column '" + name + "' is a text column; a scatterplot axis needs a numeric one");
      return i;
    }
    names += (names.empty() ? "" : ", ") + t.columns[i].name;
  }
  f.fail(key, "unknown column '" + name + "' (columns: " + names + ")");
}

// The column's finite min..max, a constant (or empty) column widened by 1/2 on each side.
std::array<double, 2> scatter_range(const Column& c) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : c.values)
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (lo > hi) return {-0.5, 0.5};
  if (lo == hi) return {lo - 0.5, hi + 0.5};
  return {lo, hi};
}

// "Over" of straight colour `c` at coverage `a` onto a premultiplied opaque-or-not pixel.
inline void blend_over(float* p, const std::array<float, 3>& c, float a) {
  for (int k = 0; k < 3; ++k) p[k] = c[std::size_t(k)] * a + p[k] * (1 - a);
  p[3] = a + p[3] * (1 - a);
}

// A line of width w from a to b clipped to the frame, composited with exact coverage.
void draw_line(Image& img, const ScatterplotLayout& l, draw2d::Point a, draw2d::Point b, double w, const std::array<float, 3>& c) {
  draw2d::ConvexPolygon r = draw2d::line_rectangle(a, b, w);
  r = draw2d::clip(draw2d::clip(r, false, l.top - w, false), false, l.bottom + w, true);
  draw2d::exact_coverage(r, l.left - w, l.right + w, img.width, img.height,
                         [&](int px, int py, double area) { blend_over(img.at(px, py), c, float(area)); });
}

// A text layer composited with its pen origin at (x, y) (left end of the baseline).
void draw_text(Image& img, const std::string& text, int font_size, double x, double y) {
  const TextLayer t = render_text_layer(text, font_size, {kAxisColour[0], kAxisColour[1], kAxisColour[2], 1.0f});
  const int x0 = int(std::lround(x)) + t.dx, y0 = int(std::lround(y)) + t.dy;
  for (int j = 0; j < t.layer.height; ++j)
    for (int i = 0; i < t.layer.width; ++i) {
      const int px = x0 + i, py = y0 + j;
      if (px < 0 || py < 0 || px >= img.width || py >= img.height) continue;
      const float* s = t.layer.at(i, j);
      float* d = img.at(px, py);
      for (int k = 0; k < 4; ++k) d[k] = s[k] + d[k] * (1 - s[3]);
    }
}

// Ticks at multiples of 1, 2 or 5 x 10^k within [lo, hi], about kTargetTicks of them, with
// labels printed to the step's decimals.
struct Ticks {
  std::vector<double> values;
  std::vector<std::string> labels;
};
Ticks nice_ticks(double lo, double hi) {
  Ticks t;
  const double raw = (hi - lo) / kTargetTicks, magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / magnitude;
  const double step = (fraction < 1.5 ? 1 : fraction < 3.5 ? 2 : fraction < 7.5 ? 5 : 10) * magnitude;
  const int decimals = std::max(0, -int(std::floor(std::log10(step) + 1e-9)));
  const bool scientific = std::abs(lo) >= 1e6 || std::abs(hi) >= 1e6 || decimals > 5;
  for (double k = std::ceil(lo / step); k * step <= hi * (1 + 1e-12) + 1e-300; k += 1) {
    const double v = k * step == 0 ? 0.0 : k * step;  // no "-0"
    char buf[40];
    if (scientific) std::snprintf(buf, sizeof buf, "%.3g", v);
    else std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    t.values.push_back(v);
    t.labels.push_back(buf);
  }
  return t;
}

// The splats of a disc of radius r: the regular octagon of the disc's area centred at the
// sub-pixel offset (sx, sy) / S inside a (2 reach + 1)^2 pixel window, its exact coverage per
// window pixel. The window's pixel (reach, reach) holds the centre.
struct Splats {
  int reach = 0, side = 0;
  std::vector<float> coverage;  // [(sy * S + sx) * side^2 + wy * side + wx]
  const float* at(int sx, int sy) const { return coverage.data() + std::size_t(sy * kScatterplotSubpixel + sx) * std::size_t(side * side); }
};
Splats make_splats(double radius) {
  Splats s;
  // octagon area 2 sqrt(2) R^2 = pi r^2
  const double circumradius = radius * std::sqrt(kPi / (2 * std::sqrt(2.0)));
  s.reach = int(std::ceil(circumradius));
  s.side = 2 * s.reach + 1;
  s.coverage.assign(std::size_t(kScatterplotSubpixel * kScatterplotSubpixel * s.side * s.side), 0.0f);
  for (int sy = 0; sy < kScatterplotSubpixel; ++sy)
    for (int sx = 0; sx < kScatterplotSubpixel; ++sx) {
      const double cx = s.reach + (sx + 0.5) / kScatterplotSubpixel, cy = s.reach + (sy + 0.5) / kScatterplotSubpixel;
      draw2d::ConvexPolygon oct;
      oct.n = kOctagon;
      for (int k = 0; k < kOctagon; ++k) {
        const double a = 2 * kPi * (k + 0.5) / kOctagon;
        oct.p[std::size_t(k)] = {cx + circumradius * std::cos(a), cy + circumradius * std::sin(a)};
      }
      float* w = s.coverage.data() + std::size_t(sy * kScatterplotSubpixel + sx) * std::size_t(s.side * s.side);
      draw2d::exact_coverage(oct, 0, s.side, s.side, s.side, [&](int px, int py, double area) { w[py * s.side + px] = float(area); });
    }
  return s;
}

}  // namespace scatter_detail

using namespace scatter_detail;

ScatterplotView parse_scatterplot(const JsonFields& scene, const Table& cells, int width, int height) {
  if (width < kScatterplotMinSide || height < kScatterplotMinSide)
    scene.fail("image", "a scatterplot needs at least " + std::to_string(kScatterplotMinSide) + " x " + std::to_string(kScatterplotMinSide) +
                            " pixels, got " + std::to_string(width) + " x " + std::to_string(height));
  const nlohmann::json empty = nlohmann::json::object();
  const JsonFields f = scene.has("scatterplot") ? scene.child("scatterplot") : JsonFields(empty, scene.file(), scene.field("scatterplot"));
  f.warn_unknown({"x", "y", "x_range", "y_range"});
  std::vector<std::size_t> numeric;
  for (std::size_t i = 0; i < cells.columns.size(); ++i)
    if (cells.columns[i].numeric) numeric.push_back(i);
  ScatterplotView v;
  v.width = width;
  v.height = height;
  auto axis = [&](const char* key, std::size_t fallback_rank, std::size_t& column, std::string& name) {
    if (f.has(key)) {
      column = scatter_column(cells, f.string(key), f, key);
    } else {
      if (numeric.size() <= fallback_rank) f.fail(key, "expected a column name (the cells have fewer than 2 numeric attributes)");
      column = numeric[fallback_rank];
    }
    name = cells.columns[column].name;
  };
  axis("x", 0, v.x_column, v.x_name);
  axis("y", 1, v.y_column, v.y_name);
  auto range = [&](const char* key, std::size_t column, double& lo, double& hi) {
    if (f.has(key)) {
      const auto r = f.numbers(key, 2);
      if (!(r[0] < r[1]) || !std::isfinite(r[0]) || !std::isfinite(r[1])) f.fail(key, "expected finite [lo, hi] with lo < hi");
      lo = r[0];
      hi = r[1];
    } else {
      const auto r = scatter_range(cells.columns[column]);
      lo = r[0];
      hi = r[1];
    }
  };
  range("x_range", v.x_column, v.x_lo, v.x_hi);
  range("y_range", v.y_column, v.y_lo, v.y_hi);
  return v;
}

ScatterplotLayout scatterplot_layout(const ScatterplotView& view) {
  ScatterplotLayout l;
  l.left = std::round(kMarginLeft * view.width);
  l.right = view.width - std::round(kMarginRight * view.width);
  l.top = std::round(kMarginTop * view.height);
  l.bottom = view.height - std::round(kMarginBottom * view.height);
  l.font_size = std::max(kMinFontSize, int(std::lround(kFontFraction * std::min(view.width, view.height))));
  return l;
}

std::array<double, 2> scatterplot_pixel(const ScatterplotView& view, const ScatterplotLayout& l, double x, double y) {
  const double tx = (x - view.x_lo) / (view.x_hi - view.x_lo), ty = (y - view.y_lo) / (view.y_hi - view.y_lo);
  return {l.left + kScatterplotInset + tx * (l.right - l.left - 2 * kScatterplotInset),
          l.bottom - kScatterplotInset - ty * (l.bottom - l.top - 2 * kScatterplotInset)};
}

std::array<float, 3> scatterplot_colour(double doi) {
  const float t = float(std::clamp(std::isnan(doi) ? 0.0 : doi, 0.0, 1.0));
  std::array<float, 3> c{};
  for (std::size_t k = 0; k < 3; ++k) c[k] = kContextGrey[k] + t * (kFocusRed[k] - kContextGrey[k]);
  return c;
}

Image render_scatterplot_reference(const ScatterplotView& view, const Table& cells, const std::vector<double>& doi, const BrushSet* brushes) {
  const std::size_t rows = cells.rows();
  if (doi.size() != rows)
    throw InputError("scatterplot: " + std::to_string(doi.size()) + " DOI values for " + std::to_string(rows) + " cells");
  Image img(view.width, view.height);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) img.set(x, y, {kBackground[0], kBackground[1], kBackground[2], 1.0f});
  const ScatterplotLayout l = scatterplot_layout(view);

  // The points, low DOI first (ties by cell index: a total order, so the same image every time).
  const std::vector<double>& xs = cells.columns[view.x_column].values;
  const std::vector<double>& ys = cells.columns[view.y_column].values;
  std::vector<std::pair<double, std::size_t>> order;
  order.reserve(rows);
  for (std::size_t r = 0; r < rows; ++r) {
    const double x = xs[r], y = ys[r];
    if (!(x >= view.x_lo && x <= view.x_hi && y >= view.y_lo && y <= view.y_hi)) continue;  // NaN too
    order.emplace_back(std::isnan(doi[r]) ? 0.0 : doi[r], r);
  }
  std::sort(order.begin(), order.end());
  const Splats splats = make_splats(kScatterplotPointRadius);
  for (const auto& [d, r] : order) {
    const auto p = scatterplot_pixel(view, l, xs[r], ys[r]);
    const double fx = std::floor(p[0]), fy = std::floor(p[1]);
    const int sx = std::min(kScatterplotSubpixel - 1, int((p[0] - fx) * kScatterplotSubpixel));
    const int sy = std::min(kScatterplotSubpixel - 1, int((p[1] - fy) * kScatterplotSubpixel));
    const int x0 = int(fx) - splats.reach, y0 = int(fy) - splats.reach;
    const float* w = splats.at(sx, sy);
    const auto c = scatterplot_colour(d);
    for (int j = 0; j < splats.side; ++j) {
      const int py = y0 + j;
      if (py < 0 || py >= img.height) continue;
      for (int i = 0; i < splats.side; ++i) {
        const int px = x0 + i;
        const float a = w[j * splats.side + i];
        if (a > 0 && px >= 0 && px < img.width) blend_over(img.at(px, py), c, a);
      }
    }
  }

  // The brushes' regions on the plotted columns (those the result depends on).
  if (brushes && brushes->result >= 0) {
    std::vector<bool> needed(brushes->nodes.size(), false);
    needed[std::size_t(brushes->result)] = true;
    for (int i = brushes->result; i >= 0; --i)
      if (needed[std::size_t(i)])
        for (int c : brushes->node(i).children) needed[std::size_t(c)] = true;
    auto pixel = [&](double x, double y) {
      const auto p = scatterplot_pixel(view, l, x, y);
      return draw2d::Point{p[0], p[1]};
    };
    for (std::size_t i = 0; i < brushes->nodes.size(); ++i) {
      if (!needed[i]) continue;
      const BrushNode& n = brushes->nodes[i];
      if (n.kind == BrushKind::Lasso) {
        const bool straight = n.column == view.x_column && n.column_y == view.y_column;
        const bool swapped = n.column == view.y_column && n.column_y == view.x_column;
        if (!straight && !swapped) continue;
        const auto& vs = n.lasso.vertices;
        for (std::size_t k = 0; k < vs.size(); ++k) {
          const auto& a = vs[k];
          const auto& b = vs[(k + 1) % vs.size()];
          draw_line(img, l, straight ? pixel(a[0], a[1]) : pixel(a[1], a[0]), straight ? pixel(b[0], b[1]) : pixel(b[1], b[0]), kOutlineWidth,
                    kOutlineColour);
        }
      } else if (n.kind == BrushKind::Range && (n.column == view.x_column || n.column == view.y_column)) {
        for (double bound : {n.lo, n.hi}) {
          if (n.column == view.x_column)
            draw_line(img, l, {pixel(bound, 0).x, l.top}, {pixel(bound, 0).x, l.bottom}, kOutlineWidth, kOutlineColour);
          if (n.column == view.y_column)
            draw_line(img, l, {l.left, pixel(0, bound).y}, {l.right, pixel(0, bound).y}, kOutlineWidth, kOutlineColour);
        }
      }
    }
  }

  // The frame (left and bottom axes), ticks, labels and names.
  const double fw = kFrameWidth, half = 0.5 * fw;
  ScatterplotLayout frame = l;  // the axes lie just outside the frame: draw them without the frame's clip
  frame.left = 0;
  frame.right = view.width;
  frame.top = 0;
  frame.bottom = view.height;
  draw_line(img, frame, {l.left - half, l.top}, {l.left - half, l.bottom + fw}, fw, kAxisColour);
  draw_line(img, frame, {l.left - fw, l.bottom + half}, {l.right, l.bottom + half}, fw, kAxisColour);
  const int fs = l.font_size;
  const Ticks tx = nice_ticks(view.x_lo, view.x_hi), ty = nice_ticks(view.y_lo, view.y_hi);
  for (std::size_t k = 0; k < tx.values.size(); ++k) {
    const double x = scatterplot_pixel(view, l, tx.values[k], view.y_lo)[0];
    draw_line(img, frame, {x, l.bottom + fw}, {x, l.bottom + fw + kTickLength}, fw, kAxisColour);
    const auto ext = text_extent(tx.labels[k], fs);
    draw_text(img, tx.labels[k], fs, x - 0.5 * ext[0], l.bottom + fw + kTickLength + 1.2 * fs);
  }
  for (std::size_t k = 0; k < ty.values.size(); ++k) {
    const double y = scatterplot_pixel(view, l, view.x_lo, ty.values[k])[1];
    draw_line(img, frame, {l.left - fw - kTickLength, y}, {l.left - fw, y}, fw, kAxisColour);
    const auto ext = text_extent(ty.labels[k], fs);
    draw_text(img, ty.labels[k], fs, l.left - fw - kTickLength - 3 - ext[0], y + 0.4 * fs);
  }
  const auto x_ext = text_extent(view.x_name, fs);
  draw_text(img, view.x_name, fs, 0.5 * (l.left + l.right) - 0.5 * x_ext[0], view.height - 0.35 * fs);
  draw_text(img, view.y_name, fs, l.left - fw - kTickLength, l.top - 0.6 * fs);
  return img;
}

}  // namespace fcv::flowfc
