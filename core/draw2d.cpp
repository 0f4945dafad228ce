// The shared 2D rasterizer's polygon pieces (core/draw2d.h).
#include "core/draw2d.h"

namespace fcv::draw2d {

double ConvexPolygon::area() const {
  double s = 0;
  for (int i = 0; i < n; ++i) {
    const Point& a = p[std::size_t(i)];
    const Point& b = p[std::size_t((i + 1) % n)];
    s += a.x * b.y - b.x * a.y;
  }
  return 0.5 * std::abs(s);
}

#define FCV_POLY_EXTREME(fn, coord, op)               \
  double ConvexPolygon::fn() const {                  \
    double v = p[0].coord;                            \
    for (int i = 1; i < n; ++i) v = op(v, p[std::size_t(i)].coord); \
    return v;                                         \
  }
FCV_POLY_EXTREME(min_x, x, std::min)
FCV_POLY_EXTREME(max_x, x, std::max)
FCV_POLY_EXTREME(min_y, y, std::min)
FCV_POLY_EXTREME(max_y, y, std::max)
#undef FCV_POLY_EXTREME

ConvexPolygon clip(const ConvexPolygon& poly, bool along_x, double c, bool keep_below) {
  ConvexPolygon out;
  auto coord = [&](const Point& q) { return along_x ? q.x : q.y; };
  auto inside = [&](const Point& q) { return keep_below ? coord(q) <= c : coord(q) >= c; };
  for (int i = 0; i < poly.n; ++i) {
    const Point& a = poly.p[std::size_t(i)];
    const Point& b = poly.p[std::size_t((i + 1) % poly.n)];
    const bool ia = inside(a), ib = inside(b);
    if (ia) out.p[std::size_t(out.n++)] = a;
    if (ia != ib) {  // the edge crosses the line: add the crossing point, exactly on the line
      const double t = (c - coord(a)) / (coord(b) - coord(a));
      Point q{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
      (along_x ? q.x : q.y) = c;
      out.p[std::size_t(out.n++)] = q;
    }
  }
  return out;
}

ConvexPolygon line_rectangle(Point a, Point b, double w) {
  ConvexPolygon r;
  const double dx = b.x - a.x, dy = b.y - a.y, len = std::sqrt(dx * dx + dy * dy);
  if (!(w > 0) || !(len > 0)) return r;
  const double nx = -dy / len * 0.5 * w, ny = dx / len * 0.5 * w;  // half-width normal
  r.n = 4;
  r.p[0] = {a.x + nx, a.y + ny};
  r.p[1] = {b.x + nx, b.y + ny};
  r.p[2] = {b.x - nx, b.y - ny};
  r.p[3] = {a.x - nx, a.y - ny};
  return r;
}

ConvexPolygon box(double x0, double y0, double x1, double y1) {
  ConvexPolygon r;
  if (!(x0 < x1) || !(y0 < y1)) return r;
  r.n = 4;
  r.p[0] = {x0, y0};
  r.p[1] = {x1, y0};
  r.p[2] = {x1, y1};
  r.p[3] = {x0, y1};
  return r;
}

}  // namespace fcv::draw2d
