// The shared 2D rasterizer (WAVE2-DESIGN.md "2D drawing"): anti-aliased lines of width w into
// pixel grids, for parallel coordinates, scatterplots and instruments. Pixel (px, py) is the
// square [px, px+1] x [py, py+1]; y grows downwards as in core/image.h.
//
// Two rasterizations of one line, the segment a-b of width w with butt caps (the rectangle
// of half-width w/2 around it):
//  - exact (the reference): the box-filtered coverage, i.e. the area of the rectangle inside
//    each pixel, in double, by clipping the rectangle to the pixel's column and integrating
//    the area below each pixel row boundary (Sutherland-Hodgman clipping, shoelace areas);
//  - scanline (fast): float, per pixel column (per row for steep lines) the perpendicular
//    distance d from the pixel centre to the line, coverage = |[d-1/2, d+1/2] ∩ [-w/2, w/2]|
//    (a one-pixel linear falloff; exact for axis-aligned lines away from their ends; its sum
//    over a column, averaged over the line's sub-pixel offsets, is w / cos(phi), the line's
//    exact area per column).
// Both can be restricted to a vertical slab [x_lo, x_hi] (parallel coordinates clip each
// segment to its gap so that gaps tile the image without overlap).
#pragma once
#include <algorithm>
#include <array>
#include <cmath>

namespace fcv::draw2d {

struct Point {
  double x = 0, y = 0;
};

// A convex polygon of at most 12 vertices (a rectangle clipped by up to 8 half-planes).
struct ConvexPolygon {
  std::array<Point, 12> p{};
  int n = 0;
  double area() const;  // shoelace, >= 0
  double min_x() const, max_x() const, min_y() const, max_y() const;
};

// The half of `poly` with coordinate (x when `along_x`, else y) <= c (keep_below) or >= c.
ConvexPolygon clip(const ConvexPolygon& poly, bool along_x, double c, bool keep_below);

// The rectangle of the segment a-b with width w and butt caps; empty (n = 0) when w <= 0 or a == b.
ConvexPolygon line_rectangle(Point a, Point b, double w);
// An axis-aligned box [x0, x1] x [y0, y1].
ConvexPolygon box(double x0, double y0, double x1, double y1);

// Exact coverage: calls visit(px, py, area) for every pixel of a width x height grid whose
// square meets `poly` ∩ [x_lo, x_hi] x R in a positive area (the area, in (0, 1]).
template <class Visit>
void exact_coverage(const ConvexPolygon& poly, double x_lo, double x_hi, int width, int height, Visit&& visit) {
  if (poly.n < 3) return;
  x_lo = std::max({x_lo, 0.0, poly.min_x()});
  x_hi = std::min({x_hi, double(width), poly.max_x()});
  if (!(x_lo < x_hi)) return;
  const int px0 = int(std::floor(x_lo)), px1 = int(std::ceil(x_hi));
  for (int px = px0; px < px1; ++px) {
    const ConvexPolygon c = clip(clip(poly, true, std::max(double(px), x_lo), false), true, std::min(double(px + 1), x_hi), true);
    if (c.n < 3) continue;
    const double y_min = c.min_y(), y_max = c.max_y();
    const int py0 = std::max(0, int(std::floor(y_min))), py1 = std::min(height, int(std::ceil(y_max)));
    // area(c ∩ {y <= t}) at successive row boundaries; a pixel's area is the difference.
    double below = py0 > y_min ? clip(c, false, double(py0), true).area() : 0.0;
    for (int py = py0; py < py1; ++py) {
      const double next = double(py + 1) >= y_max ? c.area() : clip(c, false, double(py + 1), true).area();
      const double a = next - below;
      below = next;
      if (a > 0) visit(px, py, std::min(a, 1.0));
    }
  }
}

template <class Visit>
void exact_line_coverage(Point a, Point b, double w, double x_lo, double x_hi, int width, int height, Visit&& visit) {
  exact_coverage(line_rectangle(a, b, w), x_lo, x_hi, width, height, visit);
}

// The one-pixel falloff: the length of [d - 1/2, d + 1/2] ∩ [-w/2, w/2] for a pixel centre at
// perpendicular distance d >= 0 from a line of width w.
inline float falloff_coverage(float d, float w) {
  return std::max(0.0f, std::min(d + 0.5f, 0.5f * w) - std::max(d - 0.5f, -0.5f * w));
}

// Scanline coverage of the segment a-b of width w restricted to pixel columns [x_begin, x_end):
// calls visit(px, py, coverage) with coverage in (0, 1]. Mostly horizontal lines are walked by
// column over the columns whose centre lies between a.x and b.x, steep ones by row.
template <class Visit>
void scanline_line_coverage(float ax, float ay, float bx, float by, float w, int x_begin, int x_end, int width, int height, Visit&& visit) {
  x_begin = std::max(x_begin, 0);
  x_end = std::min(x_end, width);
  const float dx = bx - ax, dy = by - ay;
  const float len = std::sqrt(dx * dx + dy * dy);
  if (!(w > 0) || !(len > 0) || x_begin >= x_end) return;
  const float reach = 0.5f * w + 0.5f;  // perpendicular distance beyond which coverage is 0
  if (std::abs(dx) >= std::abs(dy)) {
    if (dx < 0) return scanline_line_coverage(bx, by, ax, ay, w, x_begin, x_end, width, height, visit);
    const float slope = dy / dx, cos_phi = dx / len, half = reach / cos_phi;
    const int c0 = std::max(x_begin, int(std::ceil(ax - 0.5f))), c1 = std::min(x_end - 1, int(std::floor(bx - 0.5f)));
    for (int px = c0; px <= c1; ++px) {
      const float yl = ay + (float(px) + 0.5f - ax) * slope;
      const int r0 = std::max(0, int(std::floor(yl - half))), r1 = std::min(height - 1, int(std::floor(yl + half)));
      for (int py = r0; py <= r1; ++py) {
        const float c = falloff_coverage(std::abs(float(py) + 0.5f - yl) * cos_phi, w);
        if (c > 0) visit(px, py, std::min(c, 1.0f));
      }
    }
  } else {
    if (dy < 0) return scanline_line_coverage(bx, by, ax, ay, w, x_begin, x_end, width, height, visit);
    const float slope = dx / dy, sin_phi = dy / len, half = reach / sin_phi;
    const float x_min = std::min(ax, bx), x_max = std::max(ax, bx);
    int r0 = std::max(0, int(std::ceil(ay - 0.5f))), r1 = std::min(height - 1, int(std::floor(by - 0.5f)));
    if (slope != 0) {  // only the rows whose line centre is within reach of the slab's columns
      const float ya = ay + (float(x_begin) - half - 1.0f - ax) / slope, yb = ay + (float(x_end) + half + 1.0f - ax) / slope;
      r0 = std::max(r0, int(std::floor(std::min(ya, yb))));
      r1 = std::min(r1, int(std::ceil(std::max(ya, yb))));
    }
    for (int py = r0; py <= r1; ++py) {
      const float xl = ax + (float(py) + 0.5f - ay) * slope;
      // columns within reach, inside the slab and (as the reference's slab clip in parallel
      // coordinates) whose centre lies within the segment's x extent widened by the reach
      const int q0 = std::max({x_begin, int(std::floor(xl - half)), int(std::floor(x_min - 0.5f))});
      const int q1 = std::min({x_end - 1, int(std::floor(xl + half)), int(std::floor(x_max + 0.5f))});
      for (int px = q0; px <= q1; ++px) {
        const float c = falloff_coverage(std::abs(float(px) + 0.5f - xl) * sin_phi, w);
        if (c > 0) visit(px, py, std::min(c, 1.0f));
      }
    }
  }
}

}  // namespace fcv::draw2d
