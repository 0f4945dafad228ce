// Drawing the SDOF applications' objects (thesis §6.5.2, Fig. 6.5): every object is painted on
// its own premultiplied RGBA layer covering just its bounding box (sdof_frame.h Object), from
// coverage masks in frame pixel coordinates (pixel (px, py) is the square [px, px+1] x
// [py, py+1], y down, as core/draw2d.h):
//  - discs: the exact area of the disc inside each pixel (the chord integral
//    ∫ clamp(y, -h(x), h(x)) dx with h(x) = sqrt(r² - x²) in closed form);
//  - convex polygons and lines of a width: draw2d's exact coverage;
//  - simple polygons with holes (map areas): the exact area by signed-area accumulation (each
//    edge adds its signed trapezoid areas to a per-pixel accumulator, a prefix sum along each
//    row gives the covered area; the nonzero rule with rings oriented exterior against holes).
// Masks of one object combine by the per-pixel maximum (the joints of a polyline do not darken).
#pragma once
#include "core/draw2d.h"
#include "core/image.h"
#include "reference/sdof/sdof_frame.h"
#include "core/text_layer.h"

#include <array>
#include <string>
#include <vector>

namespace fcv::sdof::draw {

using Rgba = std::array<float, 4>;  // straight colour and opacity, each in [0, 1]

// A rectangle of frame pixels [x0, x0 + width) x [y0, y0 + height).
struct PixelBox {
  int x0 = 0, y0 = 0, width = 0, height = 0;
  bool empty() const { return width <= 0 || height <= 0; }
};

// The pixels meeting the real rectangle [x_min, x_max] x [y_min, y_max], clipped to the frame.
PixelBox pixel_box(double x_min, double y_min, double x_max, double y_max, int frame_width, int frame_height);
// The smallest box holding both.
PixelBox united(const PixelBox& a, const PixelBox& b);

// Per-pixel coverage in [0, 1] over a box of frame pixels.
struct Mask {
  PixelBox box;
  std::vector<float> coverage;
  explicit Mask(const PixelBox& b) : box(b), coverage(std::size_t(std::max(0, b.width)) * std::size_t(std::max(0, b.height)), 0.0f) {}
  void add(int px, int py, double c);  // frame pixel; max with what is there; outside the box: ignored
};

void cover_disc(Mask& mask, double cx, double cy, double radius);
void cover_convex(Mask& mask, const draw2d::ConvexPolygon& polygon);
void cover_line(Mask& mask, draw2d::Point a, draw2d::Point b, double width);
// A polygon of closed rings (the first the exterior, the rest holes; any orientation).
void cover_polygon(Mask& mask, const std::vector<std::vector<draw2d::Point>>& rings);

// An object's layer under construction: a transparent image over a box of frame pixels.
struct Layer {
  PixelBox box;
  Image image;
  explicit Layer(const PixelBox& b) : box(b), image(std::max(0, b.width), std::max(0, b.height)) {}
};

// Premultiplied `over` of colour × mask onto the layer (the mask's box may differ).
void paint(Layer& layer, const Mask& mask, const Rgba& colour);
// A text layer with its pen origin at frame pixel (pen_x, pen_y), over the layer.
void paint_text(Layer& layer, const TextLayer& text, int pen_x, int pen_y);
// The frame box a text layer occupies with its pen origin at (pen_x, pen_y).
PixelBox text_box(const TextLayer& text, int pen_x, int pen_y, int frame_width, int frame_height);

// The frame object of a finished layer (relevance r, no blur yet).
Object make_object(std::string name, double relevance, Layer layer);

// An opaque full-frame object of one colour (a page, the map's land), drawn first and sharp.
Object background_object(int frame_width, int frame_height, const Rgba& colour);

}  // namespace fcv::sdof::draw
