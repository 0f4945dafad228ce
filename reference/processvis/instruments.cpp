// Instruments, their geometry and the display list (instruments.h; thesis §7, TECHNIQUES.md §6).
#include "reference/processvis/instruments.h"

#include "core/parallel.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <mutex>
#include <numbers>
#include <numeric>

namespace fcv::processvis {

// ---- geometry -------------------------------------------------------------------------------

double scale_fraction(double v, double lo, double hi) {
  if (!(hi > lo)) return 0;
  return std::clamp((v - lo) / (hi - lo), 0.0, 1.0);
}

double bar_top_y(double v, double lo, double hi, double y_bottom, double y_top) {
  return y_bottom - scale_fraction(v, lo, hi) * (y_bottom - y_top);
}

double gauge_angle(double v, double lo, double hi) {
  const double sweep = kGaugeSweepDeg * std::numbers::pi / 180;
  return -0.5 * sweep + scale_fraction(v, lo, hi) * sweep;
}

draw2d::Point gauge_point(double cx, double cy, double radius, double angle) {
  return {cx + radius * std::sin(angle), cy - radius * std::cos(angle)};
}

std::vector<double> scale_ticks(double lo, double hi, int max_ticks) {
  std::vector<double> ticks;
  if (!(hi > lo) || max_ticks < 1) return ticks;
  constexpr double kNiceSteps[] = {1, 2, 5};
  double step = 0;
  for (double p = std::pow(10.0, std::floor(std::log10((hi - lo) / max_ticks)) - 1);; p *= 10) {
    for (double m : kNiceSteps) {
      const double s = m * p;
      if (std::floor(hi / s) - std::ceil(lo / s) + 1 <= max_ticks) {
        step = s;
        break;
      }
    }
    if (step > 0) break;
  }
  for (double k = std::ceil(lo / step); k * step <= hi + 1e-9 * step; k += 1) ticks.push_back(k * step == 0 ? 0.0 : k * step);
  return ticks;
}

std::vector<HistoryMark> history_marks(const std::vector<double>& past, double full_length) {
  std::vector<HistoryMark> marks;
  const double n1 = double(past.size()) + 1;
  for (std::size_t k = 0; k < past.size(); ++k) {
    const double keep = (n1 - double(k + 1)) / n1;  // age k + 1
    marks.push_back({past[k], full_length * keep, keep});
  }
  return marks;
}

std::vector<double> place_labels(const std::vector<double>& desired, double h, double lo, double hi) {
  const std::size_t n = desired.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return desired[a] < desired[b]; });
  std::vector<double> y(n);
  const double first = lo + 0.5 * h, last = hi - 0.5 * h;
  for (std::size_t k = 0; k < n; ++k) {
    const double v = std::max(desired[order[k]], first);
    y[k] = k == 0 ? v : std::max(v, y[k - 1] + h);
  }
  for (std::size_t k = n; k-- > 0;) y[k] = std::min(y[k], k + 1 == n ? last : y[k + 1] - h);
  std::vector<double> out(n);
  for (std::size_t k = 0; k < n; ++k) out[order[k]] = y[k];
  return out;
}

std::string format_numeric(double v, NumericBase base, int digits) {
  if (base == NumericBase::Decimal) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
  }
  const double r = std::round(v);
  const bool negative = r < 0;
  auto u = static_cast<unsigned long long>(std::min(std::abs(r), 1.8e19));
  std::string s;
  const unsigned radix = base == NumericBase::Hex ? 16 : 2;
  do {
    s.insert(s.begin(), "0123456789ABCDEF"[u % radix]);
    u /= radix;
  } while (u > 0);
  return std::string(negative ? "-" : "") + (base == NumericBase::Hex ? "0x" : "0b") + s;
}

double running_average(double current, const std::vector<double>& past, int window) {
  double sum = current;
  int n = 1;
  for (std::size_t k = 0; k < past.size() && n < window; ++k, ++n) sum += past[k];
  return sum / n;
}

// ---- the display list -------------------------------------------------------------------------

namespace {

// Rendered text layers, shared by frames (captions and tick labels repeat); the map is bounded.
std::shared_ptr<const TextLayer> instruments_text_layer(const std::string& s, int size, const Rgba& c) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const TextLayer>> cache;
  constexpr std::size_t kMaxCachedLayers = 20000;
  char key[96];
  std::snprintf(key, sizeof key, "%d/%.4f/%.4f/%.4f/%.4f/", size, double(c[0]), double(c[1]), double(c[2]), double(c[3]));
  const std::string k = key + s;
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = cache.find(k); it != cache.end()) return it->second;
  }
  auto layer = std::make_shared<const TextLayer>(render_text_layer(s, size, c));
  std::lock_guard<std::mutex> lock(mutex);
  if (cache.size() > kMaxCachedLayers) cache.clear();
  cache.emplace(k, layer);
  return layer;
}

}  // namespace

void DrawList::polygon(const draw2d::ConvexPolygon& p, const Rgba& c) {
  if (p.n < 3 || !(c[3] > 0)) return;
  DrawOp op;
  op.polygon = p;
  op.colour = c;
  op.x_min = p.min_x();
  op.x_max = p.max_x();
  ops_.push_back(op);
}

void DrawList::box(double x0, double y0, double x1, double y1, const Rgba& c) {
  if (!(x1 > x0 && y1 > y0) || !(c[3] > 0)) return;
  polygon(draw2d::box(x0, y0, x1, y1), c);
  ops_.back().axis_box = true;
  ops_.back().box = {x0, y0, x1, y1};
}

void DrawList::line(draw2d::Point a, draw2d::Point b, double width, const Rgba& c) {
  if (!(width > 0) || !(c[3] > 0) || (a.x == b.x && a.y == b.y)) return;
  DrawOp op;
  op.scan_line = true;
  op.width = float(width);
  op.box = {a.x, a.y, b.x, b.y};
  op.colour = c;
  const double reach = 0.5 * width + 1;
  op.x_min = std::min(a.x, b.x) - reach;
  op.x_max = std::max(a.x, b.x) + reach;
  ops_.push_back(op);
}

void DrawList::polyline(const std::vector<draw2d::Point>& points, double width, const Rgba& c) {
  for (std::size_t i = 1; i < points.size(); ++i) line(points[i - 1], points[i], width, c);
}

void DrawList::disc(double cx, double cy, double r, const Rgba& c) {
  if (!(r > 0) || !(c[3] > 0)) return;
  DrawOp op;
  constexpr int kPerPiece = kDiscVertices / kDiscPieces;
  for (int q = 0; q < kDiscPieces; ++q) {
    draw2d::ConvexPolygon p;
    p.p[0] = {cx, cy};
    for (int k = 0; k <= kPerPiece; ++k) {
      const double a = 2 * std::numbers::pi * (q * kPerPiece + k) / kDiscVertices;
      p.p[std::size_t(k + 1)] = {cx + r * std::cos(a), cy + r * std::sin(a)};
    }
    p.n = kPerPiece + 2;
    op.pieces.push_back(p);
  }
  op.colour = c;
  op.x_min = cx - r;
  op.x_max = cx + r;
  ops_.push_back(std::move(op));
}

void DrawList::text(const std::string& s, double x, double y, int size, const Rgba& c, double anchor_x) {
  if (s.empty()) return;
  auto layer = instruments_text_layer(s, size, c);
  if (layer->layer.width == 0) return;
  DrawOp op;
  op.text = layer;
  op.tx = int(std::lround(x - anchor_x * layer->layer.width + (1 - anchor_x) * layer->dx));
  op.ty = int(std::lround(y)) + layer->dy;
  op.x_min = op.tx;
  op.x_max = op.tx + layer->layer.width;
  ops_.push_back(op);
}

void DrawList::append(const DrawList& other) { ops_.insert(ops_.end(), other.ops_.begin(), other.ops_.end()); }

void rasterize(const DrawList& list, Image& image, int threads) {
  const int w = image.width, h = image.height;
  const int slabs = (w + kSlabWidth - 1) / kSlabWidth;
  // The ops meeting each slab, in list order (one pass over the list instead of one per slab).
  std::vector<std::vector<std::uint32_t>> slab_ops(std::size_t(std::max(slabs, 0)));
  for (std::size_t i = 0; i < list.ops().size(); ++i) {
    const DrawOp& op = list.ops()[i];
    if (!(op.x_max > 0) || !(op.x_min < w)) continue;
    const int s0 = std::max(0, int(std::floor(op.x_min)) / kSlabWidth), s1 = std::min(slabs - 1, int(std::floor(op.x_max)) / kSlabWidth);
    for (int s = s0; s <= s1; ++s) slab_ops[std::size_t(s)].push_back(std::uint32_t(i));
  }
  parallel_for(0, std::size_t(slabs), threads, [&](std::size_t s) {
    const int x_lo = int(s) * kSlabWidth, x_hi = std::min(w, x_lo + kSlabWidth);
    for (const std::uint32_t index : slab_ops[s]) {
      const DrawOp& op = list.ops()[index];
      if (op.x_max <= x_lo || op.x_min >= x_hi) continue;
      if (op.text) {
        const Image& t = op.text->layer;
        for (int y = std::max(0, op.ty); y < std::min(h, op.ty + t.height); ++y)
          for (int x = std::max(x_lo, op.tx); x < std::min(x_hi, op.tx + t.width); ++x) {
            const float* src = t.at(x - op.tx, y - op.ty);
            float* dst = image.at(x, y);
            const float keep = 1.0f - src[3];
            for (int c = 0; c < 4; ++c) dst[c] = src[c] + keep * dst[c];
          }
        continue;
      }
      const Rgba& col = op.colour;
      auto composite = [&](int px, int py, double area) {
        const float a = col[3] * float(std::min(area, 1.0));
        float* dst = image.at(px, py);
        const float keep = 1.0f - a;
        for (int c = 0; c < 3; ++c) dst[c] = col[std::size_t(c)] * a + keep * dst[c];
        dst[3] = a + keep * dst[3];
      };
      if (op.axis_box) {
        const auto& [x0, y0, x1, y1] = op.box;
        const int px0 = std::max(x_lo, int(std::floor(x0))), px1 = std::min(x_hi, int(std::ceil(x1)));
        const int py0 = std::max(0, int(std::floor(y0))), py1 = std::min(h, int(std::ceil(y1)));
        if (px0 >= px1) continue;
        const double ox_first = std::min(double(px0 + 1), x1) - std::max(double(px0), x0);
        const double ox_last = std::min(double(px1), x1) - std::max(double(px1 - 1), x0);
        for (int py = py0; py < py1; ++py) {
          const double oy = std::min(double(py + 1), y1) - std::max(double(py), y0);
          composite(px0, py, oy * ox_first);
          if (px1 - 1 > px0) composite(px1 - 1, py, oy * ox_last);
          // the columns in between are covered over their whole width: one coverage per row
          const float a = col[3] * float(std::min(oy, 1.0)), keep = 1.0f - a;
          const float src[4] = {col[0] * a, col[1] * a, col[2] * a, a};
          float* dst = image.at(px0 + 1, py);
          for (int px = px0 + 1; px < px1 - 1; ++px, dst += 4)
            for (int c = 0; c < 4; ++c) dst[c] = src[c] + keep * dst[c];
        }
        continue;
      }
      if (op.scan_line) {
        draw2d::scanline_line_coverage(float(op.box[0]), float(op.box[1]), float(op.box[2]), float(op.box[3]), op.width, x_lo, x_hi, w, h,
                                       [&](int px, int py, float c) { composite(px, py, double(c)); });
        continue;
      }
      if (op.pieces.empty()) {
        draw2d::exact_coverage(op.polygon, x_lo, x_hi, w, h, composite);
        continue;
      }
      // the pieces' coverage summed over the shape's pixel box inside the slab, then composited
      const int bx0 = std::max(x_lo, int(std::floor(op.x_min))), bx1 = std::min(x_hi, int(std::ceil(op.x_max)));
      double y_min = op.pieces.front().min_y(), y_max = op.pieces.front().max_y();
      for (const auto& p : op.pieces) {
        y_min = std::min(y_min, p.min_y());
        y_max = std::max(y_max, p.max_y());
      }
      const int by0 = std::max(0, int(std::floor(y_min))), by1 = std::min(h, int(std::ceil(y_max)));
      if (bx0 >= bx1 || by0 >= by1) continue;
      std::vector<double> cover(std::size_t(bx1 - bx0) * std::size_t(by1 - by0), 0.0);
      for (const auto& p : op.pieces)
        draw2d::exact_coverage(p, bx0, bx1, w, h, [&](int px, int py, double area) {
          if (py >= by0 && py < by1) cover[std::size_t(py - by0) * std::size_t(bx1 - bx0) + std::size_t(px - bx0)] += area;
        });
      for (int py = by0; py < by1; ++py)
        for (int px = bx0; px < bx1; ++px) {
          const double a = cover[std::size_t(py - by0) * std::size_t(bx1 - bx0) + std::size_t(px - bx0)];
          if (a > 0) composite(px, py, a);
        }
    }
  });
}

// ---- instruments ------------------------------------------------------------------------------

bool InstrumentView::alarming() const {
  for (const auto& s : sensors)
    if (s.alarming()) return true;
  return false;
}

InstrumentView instrument_view(const ProcessDescription& d, const ProcessStream& stream, const SensorGroup& g, int level, double t) {
  InstrumentView v;
  v.level = &g.levels[std::size_t(level)];
  v.caption = v.level->caption.empty() ? g.caption : v.level->caption;
  v.time = t;
  const std::size_t now = stream.sample_at(t);
  const int past_needed = std::max(v.level->history, kRunningAverageWindow - 1);
  for (int s : v.level->sensors) {
    SensorView sv;
    sv.spec = &d.sensors[std::size_t(s)];
    const auto& values = stream.values[std::size_t(s)];
    sv.value = values[now];
    std::vector<double> past;
    for (int k = 1; k <= past_needed && std::size_t(k) <= now; ++k) past.push_back(values[now - std::size_t(k)]);
    sv.average = running_average(sv.value, past);
    past.resize(std::min(past.size(), std::size_t(v.level->history)));
    sv.history = std::move(past);
    if (v.level->type == InstrumentType::Trace) {
      std::size_t first = now;
      while (first > 0 && stream.times[first - 1] >= t - v.level->trace_seconds) --first;
      for (std::size_t i = first; i <= now; ++i) sv.trace.push_back({stream.times[i], values[i]});
    }
    v.sensors.push_back(std::move(sv));
  }
  return v;
}

Rgba sensor_colour(int k) {
  static const Rgba kPalette[] = {{0.12f, 0.38f, 0.75f, 1}, {0.85f, 0.45f, 0.08f, 1}, {0.15f, 0.6f, 0.3f, 1},
                                  {0.6f, 0.25f, 0.7f, 1},   {0.55f, 0.35f, 0.2f, 1},  {0.1f, 0.6f, 0.65f, 1}};
  return kPalette[std::size_t(k) % std::size(kPalette)];
}

namespace {

struct Rect {
  double x0, y0, x1, y1;
  double w() const { return x1 - x0; }
  double h() const { return y1 - y0; }
  double cx() const { return 0.5 * (x0 + x1); }
  double cy() const { return 0.5 * (y0 + y1); }
};

constexpr Rgba kPanel{1, 1, 1, 0.92f}, kBorder{0.35f, 0.35f, 0.4f, 1}, kAlarmBorder{0.85f, 0.1f, 0.1f, 1};
constexpr Rgba kInk{0.1f, 0.1f, 0.12f, 1}, kFaint{0.55f, 0.55f, 0.6f, 1}, kTrack{0.88f, 0.88f, 0.9f, 1};
constexpr Rgba kRangeBand{0.2f, 0.7f, 0.3f, 0.8f}, kLimit{0.85f, 0.1f, 0.1f, 1}, kAlarmFill{0.85f, 0.15f, 0.1f, 1};
constexpr Rgba kWarningFill{1.0f, 0.8f, 0.1f, 1}, kOk{0.15f, 0.75f, 0.25f, 1}, kOff{0.6f, 0.6f, 0.6f, 1};
constexpr double kPad = 3, kBorderWidth = 1, kAlarmBorderWidth = 2, kTickLength = 4, kLimitLength = 7;
constexpr double kHistoryZone = 10;  // px left of a bar's scale for the history marks
constexpr int kMaxTicks = 6;

Rgba with_opacity(Rgba c, double a) {
  c[3] = float(double(c[3]) * a);
  return c;
}

double font_px(int font_size) { return double(font_size); }

std::string value_text(double v, const SensorSpec& s, int digits, NumericBase base = NumericBase::Decimal) {
  const std::string t = format_numeric(v, base, digits);
  return s.unit.empty() ? t : t + " " + s.unit;
}

// The warning sign (a yellow triangle with "!") with its top-right corner at (x, y).
void draw_warning(DrawList& l, double x, double y, double size, int font) {
  draw2d::ConvexPolygon t;
  t.n = 3;
  t.p[0] = {x - 0.5 * size, y};
  t.p[1] = {x, y + size};
  t.p[2] = {x - size, y + size};
  l.polygon(t, kLimit);
  const double inset = 0.18 * size;
  draw2d::ConvexPolygon in;
  in.n = 3;
  in.p[0] = {x - 0.5 * size, y + 1.6 * inset};
  in.p[1] = {x - inset * 0.9, y + size - 0.6 * inset};
  in.p[2] = {x - size + inset * 0.9, y + size - 0.6 * inset};
  l.polygon(in, kWarningFill);
  l.text("!", x - 0.5 * size, y + size - 0.12 * size, std::max(6, int(0.6 * size)), kInk, 0.5);
  (void)font;
}

// The panel and its caption; returns the content rectangle.
Rect draw_panel(DrawList& l, const Box& b, const InstrumentView& v, int font, bool caption) {
  const bool alarm = v.alarming();
  const double bw = alarm ? kAlarmBorderWidth : kBorderWidth;
  const Rgba& border = alarm ? kAlarmBorder : kBorder;
  l.box(b.x0, b.y0, b.x1, b.y0 + bw, border);
  l.box(b.x0, b.y1 - bw, b.x1, b.y1, border);
  l.box(b.x0, b.y0 + bw, b.x0 + bw, b.y1 - bw, border);
  l.box(b.x1 - bw, b.y0 + bw, b.x1, b.y1 - bw, border);
  l.box(b.x0 + bw, b.y0 + bw, b.x1 - bw, b.y1 - bw, kPanel);
  Rect r{b.x0 + kPad, b.y0 + kPad, b.x1 - kPad, b.y1 - kPad};
  if (caption && r.h() >= 2 * font_px(font) + 2 * kPad) {
    l.text(v.caption, r.cx(), r.y0 + font_px(font), font, kInk, 0.5);
    r.y0 += font_px(font) + kPad;
  }
  return r;
}

// A vertical scale at x from y_bottom (lo) to y_top (hi): ticks to its left, labels left of them
// when `labels`, the admissible range as a band along it with limit marks.
void draw_vertical_scale(DrawList& l, double x, double y_bottom, double y_top, double lo, double hi, const SensorSpec* range,
                         bool labels, int font) {
  l.line({x, y_bottom}, {x, y_top}, 1, kFaint);
  for (double t : scale_ticks(lo, hi, kMaxTicks)) {
    const double y = bar_top_y(t, lo, hi, y_bottom, y_top);
    l.line({x - kTickLength, y}, {x, y}, 1, kFaint);
    if (labels) l.text(format_numeric(t, NumericBase::Decimal, 0), x - kTickLength - 1, y + 0.35 * font, std::max(6, font - 2), kFaint, 1.0);
  }
  if (range) {
    const double ya = bar_top_y(range->range_min, lo, hi, y_bottom, y_top), yb = bar_top_y(range->range_max, lo, hi, y_bottom, y_top);
    l.box(x - 1, yb, x + 1.5, ya, kRangeBand);
    l.line({x - 0.5 * kLimitLength, ya}, {x + 0.5 * kLimitLength, ya}, 1.5, kLimit);
    l.line({x - 0.5 * kLimitLength, yb}, {x + 0.5 * kLimitLength, yb}, 1.5, kLimit);
  }
}

// One sensor's bar in r: [tick labels | history marks | scale | bar], the value below.
void draw_bar(DrawList& l, const Rect& r, const SensorView& s, const LodLevel& level, int font, const Rgba& colour) {
  const SensorSpec& sp = *s.spec;
  const bool labels = r.w() >= 3 * font_px(font) + kHistoryZone + 12;
  const double y_top = r.y0 + 0.5 * font_px(font), y_bottom = r.y1 - font_px(font) - kPad;
  const double x_scale = labels ? r.x0 + 2 * font_px(font) + kHistoryZone : r.x0 + kHistoryZone;
  const double bar_x0 = x_scale + 3, bar_x1 = std::max(bar_x0 + 2, r.x1 - 1);
  l.box(bar_x0, y_top, bar_x1, y_bottom, kTrack);
  l.box(bar_x0, bar_top_y(s.value, sp.scale_min, sp.scale_max, y_bottom, y_top), bar_x1, y_bottom, s.alarming() ? kAlarmFill : colour);
  draw_vertical_scale(l, x_scale, y_bottom, y_top, sp.scale_min, sp.scale_max, &sp, labels, font);
  for (const auto& m : history_marks(s.history, kHistoryZone)) {
    const double y = bar_top_y(m.value, sp.scale_min, sp.scale_max, y_bottom, y_top);
    l.line({x_scale - m.length, y}, {x_scale, y}, 1.5, with_opacity(colour, m.opacity));
  }
  l.text(value_text(s.value, sp, level.digits), r.cx(), r.y1, std::max(6, font - 1), s.alarming() ? kLimit : kInk, 0.5);
}

// A dial of radius R at (cx, cy) on the scale [lo, hi]: arc, ticks, admissible band of `range`.
void draw_dial(DrawList& l, double cx, double cy, double R, double lo, double hi, const SensorSpec* range, bool labels, int font) {
  constexpr int kArcSegments = 36;
  auto arc = [&](double a0, double a1, double radius, double width, const Rgba& c) {
    std::vector<draw2d::Point> pts;
    for (int k = 0; k <= kArcSegments; ++k) pts.push_back(gauge_point(cx, cy, radius, a0 + (a1 - a0) * k / kArcSegments));
    l.polyline(pts, width, c);
  };
  arc(gauge_angle(lo, lo, hi), gauge_angle(hi, lo, hi), R, 1.5, kFaint);
  if (range) {
    arc(gauge_angle(range->range_min, lo, hi), gauge_angle(range->range_max, lo, hi), R - 3, 3, kRangeBand);
    for (double v : {range->range_min, range->range_max}) {
      const double a = gauge_angle(v, lo, hi);
      l.line(gauge_point(cx, cy, R - kLimitLength, a), gauge_point(cx, cy, R + 1, a), 1.5, kLimit);
    }
  }
  for (double t : scale_ticks(lo, hi, kMaxTicks)) {
    const double a = gauge_angle(t, lo, hi);
    l.line(gauge_point(cx, cy, R - kTickLength, a), gauge_point(cx, cy, R, a), 1, kFaint);
    if (labels) {
      const auto p = gauge_point(cx, cy, R - kTickLength - 0.9 * font_px(font), a);
      l.text(format_numeric(t, NumericBase::Decimal, 0), p.x, p.y + 0.35 * font, std::max(6, font - 2), kFaint, 0.5);
    }
  }
}

void draw_gauge(DrawList& l, const Rect& r, const SensorView& s, const LodLevel& level, int font) {
  const SensorSpec& sp = *s.spec;
  const double R = std::max(4.0, 0.5 * std::min(r.w(), r.h() - font_px(font)) - 1);
  const double cx = r.cx(), cy = r.y0 + R + 1;
  draw_dial(l, cx, cy, R, sp.scale_min, sp.scale_max, &sp, R > 3 * font_px(font), font);
  const double needle = 0.8 * R;
  for (const auto& m : history_marks(s.history, 1.0))
    l.disc(gauge_point(cx, cy, needle, gauge_angle(m.value, sp.scale_min, sp.scale_max)).x,
           gauge_point(cx, cy, needle, gauge_angle(m.value, sp.scale_min, sp.scale_max)).y, 2, with_opacity(sensor_colour(0), m.opacity));
  l.line({cx, cy}, gauge_point(cx, cy, needle, gauge_angle(s.value, sp.scale_min, sp.scale_max)), 2, s.alarming() ? kAlarmFill : kInk);
  l.disc(cx, cy, 3, kInk);
  l.text(value_text(s.value, sp, level.digits), cx, r.y1, std::max(6, font - 1), s.alarming() ? kLimit : kInk, 0.5);
}

// The common scale of a multi-instrument: the union of its sensors' scales.
std::array<double, 2> common_scale(const InstrumentView& v) {
  double lo = v.sensors.front().spec->scale_min, hi = v.sensors.front().spec->scale_max;
  for (const auto& s : v.sensors) {
    lo = std::min(lo, s.spec->scale_min);
    hi = std::max(hi, s.spec->scale_max);
  }
  return {lo, hi};
}

// The admissible range shown on a common scale: that of the first sensor when all share it.
const SensorSpec* common_range(const InstrumentView& v) {
  for (const auto& s : v.sensors)
    if (s.spec->range_min != v.sensors.front().spec->range_min || s.spec->range_max != v.sensors.front().spec->range_max) return nullptr;
  return v.sensors.front().spec;
}

void draw_multigauge(DrawList& l, const Rect& r, const InstrumentView& v, int font) {
  const auto [lo, hi] = common_scale(v);
  const double label_ring = 1.3 * font_px(font);
  const double R = std::max(4.0, 0.5 * std::min(r.w(), r.h()) - label_ring);
  const double cx = r.cx(), cy = r.cy() + 0.15 * R;
  draw_dial(l, cx, cy, R, lo, hi, common_range(v), false, font);
  const int n = int(v.sensors.size());
  constexpr double kNeedleShrink = 0.12;  // each further needle is shorter by this fraction of R
  auto needle_length = [&](int k) { return 0.85 * R * (1.0 - kNeedleShrink * k); };
  // longest first, so shorter needles lie on top
  for (int k = 0; k < n; ++k) {
    const auto& s = v.sensors[std::size_t(k)];
    for (const auto& m : history_marks(s.history, 1.0)) {
      const auto p = gauge_point(cx, cy, needle_length(k), gauge_angle(m.value, lo, hi));
      l.disc(p.x, p.y, 1.8, with_opacity(sensor_colour(k), m.opacity));
    }
    l.line({cx, cy}, gauge_point(cx, cy, needle_length(k), gauge_angle(s.value, lo, hi)), 2, s.alarming() ? kAlarmFill : sensor_colour(k));
  }
  l.disc(cx, cy, 3, kInk);
  // bullets on the scale and the actual-value labels around the dial, following the running
  // average, spread in angle so that they never overlap
  const double ring = R + 0.7 * label_ring;
  std::vector<double> desired;
  for (const auto& s : v.sensors) desired.push_back(gauge_angle(s.average, lo, hi));
  const double sweep = kGaugeSweepDeg * std::numbers::pi / 180;
  const auto angles = place_labels(desired, (font_px(font) + 1) / ring, -0.5 * sweep - 0.5 * (font_px(font) + 1) / ring,
                                   0.5 * sweep + 0.5 * (font_px(font) + 1) / ring);
  for (int k = 0; k < n; ++k) {
    const auto& s = v.sensors[std::size_t(k)];
    const auto b = gauge_point(cx, cy, R, gauge_angle(s.value, lo, hi));
    l.disc(b.x, b.y, 3.5, sensor_colour(k));
    const auto p = gauge_point(cx, cy, ring, angles[std::size_t(k)]);
    l.text(format_numeric(s.value, NumericBase::Decimal, 0), p.x, p.y + 0.35 * font, std::max(6, font - 2),
           s.alarming() ? kLimit : sensor_colour(k), 0.5);
  }
}

void draw_multibar(DrawList& l, const Rect& r, const InstrumentView& v, int font) {
  const auto [lo, hi] = common_scale(v);
  const double y_top = r.y0 + 0.5 * font_px(font), y_bottom = r.y1 - 0.5 * font_px(font);
  const double label_w = 2.2 * font_px(font);
  const double x_scale = r.x0 + 2 * font_px(font) + kHistoryZone;
  const int n = int(v.sensors.size());
  const double bars_w = std::max(4.0, r.x1 - label_w - x_scale - 4);
  const double bw = bars_w / n;
  draw_vertical_scale(l, x_scale, y_bottom, y_top, lo, hi, common_range(v), true, font);
  std::vector<double> desired;
  for (int k = 0; k < n; ++k) {
    const auto& s = v.sensors[std::size_t(k)];
    const double x0 = x_scale + 3 + k * bw, x1 = x0 + 0.75 * bw;
    l.box(x0, y_top, x1, y_bottom, kTrack);
    l.box(x0, bar_top_y(s.value, lo, hi, y_bottom, y_top), x1, y_bottom, s.alarming() ? kAlarmFill : sensor_colour(k));
    for (const auto& m : history_marks(s.history, kHistoryZone)) {
      const double y = bar_top_y(m.value, lo, hi, y_bottom, y_top);
      l.line({x_scale - m.length, y}, {x_scale, y}, 1, with_opacity(sensor_colour(k), m.opacity));
    }
    desired.push_back(bar_top_y(s.average, lo, hi, y_bottom, y_top));
  }
  const auto ys = place_labels(desired, font_px(font) + 1, r.y0, r.y1);
  for (int k = 0; k < n; ++k) {
    const auto& s = v.sensors[std::size_t(k)];
    l.disc(x_scale, bar_top_y(s.value, lo, hi, y_bottom, y_top), 3, sensor_colour(k));
    l.text(format_numeric(s.value, NumericBase::Decimal, 0), r.x1, ys[std::size_t(k)] + 0.35 * font, std::max(6, font - 2),
           s.alarming() ? kLimit : sensor_colour(k), 1.0);
  }
}

void draw_trace(DrawList& l, const Rect& r, const InstrumentView& v, int font) {
  const Rect plot{r.x0 + 2, r.y0 + 1, r.x1 - 2, r.y1 - font_px(font) - 2};
  l.box(plot.x0, plot.y0, plot.x1, plot.y1, kTrack);
  const double t1 = v.time, t0 = v.time - v.level->trace_seconds;
  const int n = int(v.sensors.size());
  for (int k = 0; k < n; ++k) {
    const auto& s = v.sensors[std::size_t(k)];
    const SensorSpec& sp = *s.spec;  // one scale each
    for (double limit : {sp.range_min, sp.range_max}) {
      const double y = bar_top_y(limit, sp.scale_min, sp.scale_max, plot.y1, plot.y0);
      l.line({plot.x0, y}, {plot.x1, y}, 1, with_opacity(sensor_colour(k), 0.35));
    }
    std::vector<draw2d::Point> pts;
    for (const auto& [t, value] : s.trace)
      pts.push_back({plot.x0 + scale_fraction(t, t0, t1) * plot.w(), bar_top_y(value, sp.scale_min, sp.scale_max, plot.y1, plot.y0)});
    l.polyline(pts, 1.5, sensor_colour(k));
    const std::string legend = format_numeric(sp.scale_min, NumericBase::Decimal, 0) + "-" +
                               format_numeric(sp.scale_max, NumericBase::Decimal, 0) + (sp.unit.empty() ? "" : " " + sp.unit);
    l.text(legend, r.x0 + 2 + k * r.w() / n, r.y1, std::max(6, font - 2), sensor_colour(k), 0.0);
  }
}

// The interval of an icon or text instrument holding v; default: "ok" / "warning" by the range.
std::string interval_label(const InstrumentView& v, const SensorView& s, const char* in_range, const char* out_of_range) {
  for (const auto& i : v.level->intervals)
    if (s.value >= i.from && s.value < i.to) return i.label;
  return s.alarming() ? out_of_range : in_range;
}

void draw_icon(DrawList& l, const Rect& r, const InstrumentView& v, int font) {
  const std::string label = interval_label(v, v.sensors.front(), "ok", "warning");
  const double size = std::min(r.w(), r.h());
  if (label == "ok") l.disc(r.cx(), r.cy(), 0.45 * size, kOk);
  else if (label == "warning") draw_warning(l, r.cx() + 0.5 * size, r.cy() - 0.5 * size, size, font);
  else if (label == "off") l.box(r.cx() - 0.4 * size, r.cy() - 0.4 * size, r.cx() + 0.4 * size, r.cy() + 0.4 * size, kOff);
  else l.text(label, r.cx(), r.cy() + 0.35 * font, font, kInk, 0.5);
}

}  // namespace

void draw_instrument(DrawList& l, const Box& box, const InstrumentView& v, int font) {
  if (v.sensors.empty()) return;
  const LodLevel& level = *v.level;
  const bool alarm = v.alarming();
  if (level.type == InstrumentType::Led) {
    const double r = std::max(1.0, 0.5 * std::min(box.width(), box.height()) - 1);
    l.disc(box.centre()[0], box.centre()[1], r, kBorder);
    l.disc(box.centre()[0], box.centre()[1], std::max(0.5, r - 1.5), alarm ? kAlarmFill : kOk);
    return;
  }
  const Rect r = draw_panel(l, box, v, font, level.type != InstrumentType::Icon);
  switch (level.type) {
    case InstrumentType::Bar: draw_bar(l, r, v.sensors.front(), level, font, sensor_colour(0)); break;
    case InstrumentType::Bars: {
      const double w = r.w() / double(v.sensors.size());
      for (std::size_t k = 0; k < v.sensors.size(); ++k)
        draw_bar(l, Rect{r.x0 + k * w, r.y0, r.x0 + (k + 1) * w, r.y1}, v.sensors[k], level, font, sensor_colour(int(k)));
      break;
    }
    case InstrumentType::Gauge: draw_gauge(l, r, v.sensors.front(), level, font); break;
    case InstrumentType::MultiGauge: draw_multigauge(l, r, v, font); break;
    case InstrumentType::MultiBar: draw_multibar(l, r, v, font); break;
    case InstrumentType::Numeric: {
      double sum = 0;
      for (const auto& s : v.sensors) sum += s.value;
      const double mean = sum / double(v.sensors.size());
      l.text(value_text(mean, *v.sensors.front().spec, level.digits, level.base), r.cx(), r.y1 - 0.2 * font, font,
             alarm ? kLimit : kInk, 0.5);
      break;
    }
    case InstrumentType::Trace: draw_trace(l, r, v, font); break;
    case InstrumentType::Icon: draw_icon(l, r, v, font); break;
    case InstrumentType::Text:
      l.text(interval_label(v, v.sensors.front(), "normal", "ALARM"), r.cx(), r.y1 - 0.2 * font, font, alarm ? kLimit : kInk, 0.5);
      break;
    case InstrumentType::Led: break;
  }
  if (alarm && level.type != InstrumentType::Icon && box.width() > 2 * font_px(font)) {
    const double size = std::min(1.2 * font_px(font), 0.4 * box.height());
    draw_warning(l, box.x1 - 2, box.y0 + 2, size, font);
  }
}

}  // namespace fcv::processvis
