// The applications' drawing (app_drawing.h): exact disc and polygon coverage, masks, layers.
#include "reference/sdof/app_drawing.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fcv::sdof::draw {

PixelBox pixel_box(double x_min, double y_min, double x_max, double y_max, int frame_width, int frame_height) {
  PixelBox b;
  const int px0 = std::max(0, int(std::floor(x_min))), py0 = std::max(0, int(std::floor(y_min)));
  const int px1 = std::min(frame_width, int(std::ceil(x_max))), py1 = std::min(frame_height, int(std::ceil(y_max)));
  b.x0 = px0;
  b.y0 = py0;
  b.width = std::max(0, px1 - px0);
  b.height = std::max(0, py1 - py0);
  return b;
}

PixelBox united(const PixelBox& a, const PixelBox& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  const int x0 = std::min(a.x0, b.x0), y0 = std::min(a.y0, b.y0);
  const int x1 = std::max(a.x0 + a.width, b.x0 + b.width), y1 = std::max(a.y0 + a.height, b.y0 + b.height);
  return {x0, y0, x1 - x0, y1 - y0};
}

void Mask::add(int px, int py, double c) {
  const int lx = px - box.x0, ly = py - box.y0;
  if (lx < 0 || ly < 0 || lx >= box.width || ly >= box.height) return;
  float& m = coverage[std::size_t(ly) * std::size_t(box.width) + std::size_t(lx)];
  m = std::max(m, float(std::min(1.0, c)));
}

namespace {

// ∫_0^x sqrt(r² - t²) dt for |x| <= r.
double disc_chord_primitive(double x, double r) {
  const double s = std::clamp(x / r, -1.0, 1.0);
  return 0.5 * r * r * (s * std::sqrt(1.0 - s * s) + std::asin(s));
}

// The area of the disc of radius r at the origin inside [x0, x1] x [y0, y1]: the integral over
// x of clamp(y1, -h, h) - clamp(y0, -h, h), split where h(x) = |y0| or |y1| so that each clamp
// is one of y, h, -h on every piece.
double disc_box_area(double r, double x0, double x1, double y0, double y1) {
  x0 = std::max(x0, -r);
  x1 = std::min(x1, r);
  if (!(x0 < x1)) return 0.0;
  std::vector<double> cuts{x0, x1};
  for (double y : {y0, y1})
    if (std::abs(y) < r) {
      const double xc = std::sqrt(r * r - y * y);
      for (double c : {-xc, xc})
        if (c > x0 && c < x1) cuts.push_back(c);
    }
  std::sort(cuts.begin(), cuts.end());
  double area = 0;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double a = cuts[i], b = cuts[i + 1];
    if (!(a < b)) continue;
    const double mid = 0.5 * (a + b), h_mid = std::sqrt(std::max(0.0, r * r - mid * mid));
    const double h_integral = disc_chord_primitive(b, r) - disc_chord_primitive(a, r);
    // ∫ clamp(y, -h, h) dx on [a, b]: the case at the midpoint holds on the whole piece
    auto clamp_integral = [&](double y) { return y >= h_mid ? h_integral : (y <= -h_mid ? -h_integral : y * (b - a)); };
    area += clamp_integral(y1) - clamp_integral(y0);
  }
  return std::max(0.0, area);
}

// A ring clipped to x in [lo, hi] (Sutherland-Hodgman, valid for the area of any simple ring:
// the parts outside are replaced by segments along the clip lines).
std::vector<draw2d::Point> ring_clipped_x(const std::vector<draw2d::Point>& ring, double lo, double hi) {
  auto clip_side = [](const std::vector<draw2d::Point>& in, double c, bool keep_below) {
    std::vector<draw2d::Point> out;
    const std::size_t n = in.size();
    for (std::size_t i = 0; i < n; ++i) {
      const draw2d::Point& a = in[i];
      const draw2d::Point& b = in[(i + 1) % n];
      const bool ia = keep_below ? a.x <= c : a.x >= c, ib = keep_below ? b.x <= c : b.x >= c;
      if (ia) out.push_back(a);
      if (ia != ib) {
        const double t = (c - a.x) / (b.x - a.x);
        out.push_back({c, a.y + t * (b.y - a.y)});
      }
    }
    return out;
  };
  return clip_side(clip_side(ring, lo, false), hi, true);
}

// Adds the signed area the edge p -> q (mask-local coordinates, 0 <= x <= width) contributes
// to the accumulator rows (width + 2 cells a row): the edge's trapezoids to the right of it,
// positive when it runs downwards.
void accumulate_edge(std::vector<double>& acc, int width, int height, draw2d::Point p, draw2d::Point q) {
  if (p.y == q.y) return;
  const double dir = p.y < q.y ? 1.0 : -1.0;
  if (p.y > q.y) std::swap(p, q);
  const double dxdy = (q.x - p.x) / (q.y - p.y);
  const std::size_t stride = std::size_t(width) + 2;
  const int row0 = std::max(0, int(std::floor(p.y))), row1 = std::min(height, int(std::ceil(q.y)));
  for (int row = row0; row < row1; ++row) {
    const double ya = std::max(double(row), p.y), yb = std::min(double(row + 1), q.y);
    if (!(ya < yb)) continue;
    const double xa = p.x + (ya - p.y) * dxdy, xb = p.x + (yb - p.y) * dxdy;
    const double d = (yb - ya) * dir;
    double* line = &acc[std::size_t(row) * stride];
    const double x0 = std::clamp(std::min(xa, xb), 0.0, double(width)), x1 = std::clamp(std::max(xa, xb), 0.0, double(width));
    const int c0 = int(std::floor(x0));
    const int c1 = std::max(c0 + 1, int(std::ceil(x1)));
    if (c1 <= c0 + 1) {  // within one pixel column: split d by the mean x
      const double xm = 0.5 * (x0 + x1) - c0;
      line[c0] += d * (1.0 - xm);
      line[c0 + 1] += d * xm;
      continue;
    }
    // across columns c0 .. c1-1: the edge's x grows linearly with y; per column the part of d
    // to the right of the edge, as areas of the triangle / trapezoids in that column
    const double inv = 1.0 / (x1 - x0);
    auto right_area = [&](double cx) {  // ∫ over the piece of the fraction of [cx, cx+1] right of the edge, in units of d
      // the cumulative share of the edge left of x: (x - x0) / (x1 - x0) clamped; area of the
      // part of column [cx, cx + 1] right of the edge = ∫_cx^{cx+1} share(x) dx
      auto share_integral = [&](double x) {  // ∫_{x0}^{x} clamp((t - x0) inv, 0, 1) dt
        if (x <= x0) return 0.0;
        if (x >= x1) return 0.5 * (x1 - x0) + (x - x1);
        return 0.5 * (x - x0) * (x - x0) * inv;
      };
      return share_integral(cx + 1.0) - share_integral(cx);
    };
    double given = 0;
    for (int c = c0; c < c1; ++c) {
      const double covered = right_area(double(c));  // the part of the pixel c right of the edge
      line[c] += d * (covered - given);
      given = covered;
    }
    line[c1] += d * (1.0 - given);
  }
}

}  // namespace

void cover_disc(Mask& mask, double cx, double cy, double radius) {
  if (!(radius > 0)) return;
  const PixelBox& b = mask.box;
  const int px0 = std::max(b.x0, int(std::floor(cx - radius))), px1 = std::min(b.x0 + b.width, int(std::ceil(cx + radius)));
  const int py0 = std::max(b.y0, int(std::floor(cy - radius))), py1 = std::min(b.y0 + b.height, int(std::ceil(cy + radius)));
  for (int py = py0; py < py1; ++py)
    for (int px = px0; px < px1; ++px) {
      const double a = disc_box_area(radius, px - cx, px + 1 - cx, py - cy, py + 1 - cy);
      if (a > 0) mask.add(px, py, a);
    }
}

void cover_convex(Mask& mask, const draw2d::ConvexPolygon& polygon) {
  const PixelBox& b = mask.box;
  draw2d::ConvexPolygon local = polygon;  // to mask coordinates, so that the grid is the mask's
  for (int i = 0; i < local.n; ++i) {
    local.p[std::size_t(i)].x -= b.x0;
    local.p[std::size_t(i)].y -= b.y0;
  }
  draw2d::exact_coverage(local, 0.0, double(b.width), b.width, b.height,
                         [&](int px, int py, double a) { mask.add(px + b.x0, py + b.y0, a); });
}

void cover_line(Mask& mask, draw2d::Point a, draw2d::Point b, double width) { cover_convex(mask, draw2d::line_rectangle(a, b, width)); }

void cover_polygon(Mask& mask, const std::vector<std::vector<draw2d::Point>>& rings) {
  if (mask.box.empty() || rings.empty() || rings.front().size() < 3) return;
  // the accumulator covers the exterior ring's pixels within the mask, not the whole mask
  double x_min = rings.front().front().x, x_max = x_min, y_min = rings.front().front().y, y_max = y_min;
  for (const auto& p : rings.front()) x_min = std::min(x_min, p.x), x_max = std::max(x_max, p.x), y_min = std::min(y_min, p.y), y_max = std::max(y_max, p.y);
  const PixelBox& m = mask.box;
  const PixelBox b = pixel_box(x_min, y_min, x_max, y_max, m.x0 + m.width, m.y0 + m.height);
  const int bx0 = std::max(b.x0, m.x0), by0 = std::max(b.y0, m.y0);
  const int width = b.x0 + b.width - bx0, height = b.y0 + b.height - by0;
  if (width <= 0 || height <= 0) return;
  // orient the exterior positively and the holes negatively, so that the nonzero rule holds
  auto signed_area = [](const std::vector<draw2d::Point>& r) {
    double s = 0;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const auto& p = r[i];
      const auto& q = r[(i + 1) % r.size()];
      s += p.x * q.y - q.x * p.y;
    }
    return 0.5 * s;
  };
  std::vector<double> acc((std::size_t(width) + 2) * std::size_t(height), 0.0);
  for (std::size_t k = 0; k < rings.size(); ++k) {
    std::vector<draw2d::Point> ring;
    for (const auto& p : rings[k]) ring.push_back({p.x - bx0, p.y - by0});
    if (ring.size() < 3) continue;
    const bool exterior = k == 0;
    if ((signed_area(ring) > 0) != exterior) std::reverse(ring.begin(), ring.end());
    ring = ring_clipped_x(ring, 0.0, double(width));
    for (std::size_t i = 0; i < ring.size(); ++i) accumulate_edge(acc, width, height, ring[i], ring[(i + 1) % ring.size()]);
  }
  const std::size_t stride = std::size_t(width) + 2;
  constexpr double kNoCoverage = 1e-12;  // what the prefix sum leaves of a zero area by rounding
  for (int py = 0; py < height; ++py) {
    double sum = 0;
    for (int px = 0; px < width; ++px) {
      sum += acc[std::size_t(py) * stride + std::size_t(px)];
      const double c = std::min(1.0, std::abs(sum));
      if (c > kNoCoverage) mask.add(px + bx0, py + by0, c);
    }
  }
}

void paint(Layer& layer, const Mask& mask, const Rgba& colour) {
  const PixelBox& m = mask.box;
  const PixelBox& l = layer.box;
  const int x0 = std::max(m.x0, l.x0), x1 = std::min(m.x0 + m.width, l.x0 + l.width);
  const int y0 = std::max(m.y0, l.y0), y1 = std::min(m.y0 + m.height, l.y0 + l.height);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const float c = mask.coverage[std::size_t(y - m.y0) * std::size_t(m.width) + std::size_t(x - m.x0)];
      if (c <= 0) continue;
      const float a = colour[3] * c;
      float* p = layer.image.at(x - l.x0, y - l.y0);
      for (int i = 0; i < 3; ++i) p[i] = colour[std::size_t(i)] * a + p[i] * (1.0f - a);
      p[3] = a + p[3] * (1.0f - a);
    }
}

PixelBox text_box(const TextLayer& text, int pen_x, int pen_y, int frame_width, int frame_height) {
  const int x = pen_x + text.dx, y = pen_y + text.dy;
  return pixel_box(x, y, x + text.layer.width, y + text.layer.height, frame_width, frame_height);
}

void paint_text(Layer& layer, const TextLayer& text, int pen_x, int pen_y) {
  const int tx = pen_x + text.dx, ty = pen_y + text.dy;
  const PixelBox& l = layer.box;
  for (int y = 0; y < text.layer.height; ++y)
    for (int x = 0; x < text.layer.width; ++x) {
      const int lx = tx + x - l.x0, ly = ty + y - l.y0;
      if (lx < 0 || ly < 0 || lx >= l.width || ly >= l.height) continue;
      const float* s = text.layer.at(x, y);
      float* d = layer.image.at(lx, ly);
      for (int i = 0; i < 4; ++i) d[i] = s[i] + d[i] * (1.0f - s[3]);
    }
}

Object make_object(std::string name, double relevance, Layer layer) {
  Object o;
  o.name = std::move(name);
  o.relevance = relevance;
  o.x0 = layer.box.x0;
  o.y0 = layer.box.y0;
  o.layer = std::move(layer.image);
  return o;
}

Object background_object(int frame_width, int frame_height, const Rgba& colour) {
  Layer layer(PixelBox{0, 0, frame_width, frame_height});
  for (int y = 0; y < frame_height; ++y)
    for (int x = 0; x < frame_width; ++x) {
      float* p = layer.image.at(x, y);
      for (int i = 0; i < 3; ++i) p[i] = colour[std::size_t(i)] * colour[3];
      p[3] = colour[3];
    }
  Object o = make_object("background", 1.0, std::move(layer));
  o.background = true;
  return o;
}

}  // namespace fcv::sdof::draw
