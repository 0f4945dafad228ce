// Virtual instruments of process visualization (thesis §7, TECHNIQUES.md §6): bar, single bars side
// by side, gauge, LED, numeric (decimal / hex / binary), trace (several sources, one scale each),
// icon and text (discrete value intervals), multi-bar and multi-gauge; each with its caption,
// unit, scale ticks, the admissible range marked and a warning sign when a value leaves it;
// history encoding (bar: horizontal lines left of the scale, longer and more opaque for newer
// values; gauge: the tips of past needles); multi-instruments with a bullet on the common scale
// per current value and actual-value labels that follow the value's running average and never
// overlap.
//
// Drawing goes through a display list (DrawList): convex polygons rasterized by exact box-filtered
// coverage (core/draw2d.h; axis-aligned boxes by the product of their overlaps), lines by draw2d's
// scanline coverage, and text layers (core/text_layer.h, DejaVu Sans), composited "over" in
// list order into premultiplied linear RGBA. The list is rasterized in fixed vertical slabs of
// kSlabWidth pixel columns in parallel: every slab composites every primitive in the same order,
// so the image does not depend on the thread count.
//
// The geometry of each instrument (needle angle, bar height, tick positions, history marks,
// label placement) is in small functions below, tested against hand-computed positions
// (tests/processvis/instruments_test.cpp).
#pragma once
#include "core/draw2d.h"
#include "core/geometry.h"
#include "core/image.h"
#include "core/text_layer.h"
#include "reference/processvis/process_model.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace fcv::processvis {

// ---- geometry -------------------------------------------------------------------------------
// v's position on the scale [lo, hi] as a fraction in [0, 1] (clamped).
double scale_fraction(double v, double lo, double hi);
// The top of a bar showing v on a vertical scale from y_bottom (lo) to y_top (hi), px (y down).
double bar_top_y(double v, double lo, double hi, double y_bottom, double y_top);
// A gauge's needle angle for v, radians clockwise from straight up: -kGaugeSweep/2 at lo,
// +kGaugeSweep/2 at hi (a 270 degree dial open at the bottom).
inline constexpr double kGaugeSweepDeg = 270;
double gauge_angle(double v, double lo, double hi);
// The point at `radius` from the centre in the direction of `angle` (gauge_angle's convention).
draw2d::Point gauge_point(double cx, double cy, double radius, double angle);
// Scale ticks: the multiples of a "nice" step (1, 2 or 5 times a power of ten) inside [lo, hi],
// the smallest step giving at most max_ticks ticks.
std::vector<double> scale_ticks(double lo, double hi, int max_ticks);
// History encoding: the marks of past values (newest first, age 1..n): length and opacity fall
// linearly with age, mark k (age k) has full_length (n + 1 - k) / (n + 1) and opacity (n + 1 - k) / (n + 1).
struct HistoryMark {
  double value = 0;
  double length = 0;
  double opacity = 0;
};
std::vector<HistoryMark> history_marks(const std::vector<double>& past_newest_first, double full_length);
// Actual-value labels of height h that follow their desired centres (y, px) and never overlap:
// in the desired order, each pushed below its predecessor by at least h (forward pass), then up
// from hi (backward pass), inside [lo + h/2, hi - h/2] when n h <= hi - lo. Returns the centres
// in input order.
std::vector<double> place_labels(const std::vector<double>& desired, double h, double lo, double hi);
// "12.3" (decimal, `digits` decimals), "0x1F" (hex of the rounded value), "0b1011" (binary).
std::string format_numeric(double v, NumericBase base, int digits);
// The running average of the current value and the past ones (newest first) over `window` values.
inline constexpr int kRunningAverageWindow = 4;
double running_average(double current, const std::vector<double>& past_newest_first, int window = kRunningAverageWindow);

// ---- the display list -------------------------------------------------------------------------
using Rgba = std::array<float, 4>;  // straight RGB and opacity, each in [0, 1]

struct DrawOp {
  draw2d::ConvexPolygon polygon;          // polygon ops
  // A shape made of disjoint convex pieces (a disc): their coverages are summed per pixel before
  // compositing, so the shape has no seams. Empty for a single polygon.
  std::vector<draw2d::ConvexPolygon> pieces;
  // An axis-aligned box [x0, x1] x [y0, y1] (also in `polygon`): its exact coverage of a pixel is
  // the product of the overlaps along x and y, computed directly instead of by clipping.
  bool axis_box = false;
  // A line of width `width` from (box[0], box[1]) to (box[2], box[3]), rasterized by draw2d's
  // scanline coverage (float, a one-pixel falloff; exact for axis-aligned lines away from their
  // ends): thin lines cover few pixels each, and clipping their rectangles to every pixel column
  // and row cost most of a frame's drawing.
  bool scan_line = false;
  float width = 0;
  std::array<double, 4> box{0, 0, 0, 0};
  std::shared_ptr<const TextLayer> text;  // text ops: the layer, its top-left pixel at (tx, ty)
  int tx = 0, ty = 0;
  Rgba colour{0, 0, 0, 1};
  double x_min = 0, x_max = 0;            // the op's horizontal extent, px (slab culling)
};

class DrawList {
 public:
  void polygon(const draw2d::ConvexPolygon& p, const Rgba& c);
  void box(double x0, double y0, double x1, double y1, const Rgba& c);
  void line(draw2d::Point a, draw2d::Point b, double width, const Rgba& c);
  void polyline(const std::vector<draw2d::Point>& points, double width, const Rgba& c);
  // A disc as a regular kDiscVertices-gon (0.0086 r from the circle) in kDiscPieces fan pieces
  // (a clipped draw2d::ConvexPolygon holds 12 vertices: a piece has 8 before clipping to a pixel).
  static constexpr int kDiscVertices = 24, kDiscPieces = 4;
  void disc(double cx, double cy, double r, const Rgba& c);
  // Text with its baseline's left end at (x, y); anchor_x 0 left, 0.5 centred, 1 right of x.
  void text(const std::string& s, double x, double y, int size, const Rgba& c, double anchor_x = 0);
  void append(const DrawList& other);
  const std::vector<DrawOp>& ops() const { return ops_; }

 private:
  std::vector<DrawOp> ops_;
};

inline constexpr int kSlabWidth = 64;
// Composites the list over `image` (premultiplied), slab by slab on up to `threads` threads.
void rasterize(const DrawList& list, Image& image, int threads);

// ---- instruments ------------------------------------------------------------------------------
struct SensorView {
  const SensorSpec* spec = nullptr;
  double value = 0;
  std::vector<double> history;       // past samples, newest first (the level's `history` count)
  double average = 0;                // running average (actual-value labels follow it)
  std::vector<std::array<double, 2>> trace;  // (time, value) in the trace window, oldest first
  bool alarming() const { return !spec->in_range(value); }
};

struct InstrumentView {
  const LodLevel* level = nullptr;
  std::string caption;
  std::vector<SensorView> sensors;
  double time = 0;
  bool alarming() const;
};

// The view of a group at its level at time t (values, history, trace window from the stream).
InstrumentView instrument_view(const ProcessDescription& d, const ProcessStream& stream, const SensorGroup& g, int level, double t);

// The colour of the k-th sensor of a multi-instrument (needles, bars, bullets, trace lines).
Rgba sensor_colour(int k);

// Draws the instrument into `box` (px).
void draw_instrument(DrawList& list, const Box& box, const InstrumentView& view, int font_size);

}  // namespace fcv::processvis
