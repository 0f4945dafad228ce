// The scatterplot view of flowfc (thesis §4.2, the linked views of SimVis; TECHNIQUES.md §3):
// every cell as a point at two of its attributes, coloured by its DOI, with the brush region of a
// "lasso" or range brush on those attributes outlined; axes with ticks and names. Written to PNG
// by `fcv render`.
#pragma once
#include "core/brush.h"
#include "core/image.h"
#include "core/json_fields.h"
#include "core/table.h"

#include <array>
#include <string>
#include <vector>

namespace fcv::flowfc {

struct ScatterplotView {
  std::size_t x_column = 0, y_column = 0;  // numeric columns of the cells' table
  std::string x_name, y_name;
  double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;  // the axes' value ranges
  int width = 512, height = 512;
};

// "scatterplot": {"x": COLUMN, "y": COLUMN, "x_range": [lo, hi], "y_range": [lo, hi]} (x, y
// default to the first two numeric columns; ranges to the columns' finite min..max, a constant
// column widened to [v - 1/2, v + 1/2]); the image size is the scene's "image" (at least
// kScatterplotMinSide pixels each way). InputError naming the file and field for an unknown or
// text column, a range with lo >= hi, a too small image.
ScatterplotView parse_scatterplot(const JsonFields& scene, const Table& cells, int width, int height);

// The view's geometry. The axes' frame is the rectangle [left, right] x [top, bottom] (pixels,
// y down), margins of fixed fractions of the image for the tick labels and names; the value
// ranges map linearly onto the frame inset by kScatterplotInset pixels (so that a point at the
// range's end is drawn whole inside the frame), y upwards.
constexpr int kScatterplotMinSide = 64;
constexpr double kScatterplotPointRadius = 2.0;                   // pixels
constexpr double kScatterplotInset = kScatterplotPointRadius + 1;  // pixels
struct ScatterplotLayout {
  double left = 0, top = 0, right = 0, bottom = 0;
  int font_size = 12;
};
ScatterplotLayout scatterplot_layout(const ScatterplotView& view);
// The pixel coordinates (x right, y down; pixel (i, j) is [i, i+1] x [j, j+1]) of the value pair (x, y).
std::array<double, 2> scatterplot_pixel(const ScatterplotView& view, const ScatterplotLayout& layout, double x, double y);

// A point's colour (straight linear RGB): grey at DOI 0 to red at DOI 1, linearly.
std::array<float, 3> scatterplot_colour(double doi);

// The reference view: on an opaque black background, the cells whose values lie in the ranges
// drawn in DOI order (low first; equal DOIs by cell index) as opaque discs of radius
// kScatterplotPointRadius. A disc is the regular octagon of the disc's area, its coverage
// exact (core/draw2d.h exact_coverage) for its centre rounded to 1/kScatterplotSubpixel of a
// pixel (one precomputed splat per sub-pixel offset: the position is off by at most
// 1/(2 kScatterplotSubpixel) pixel); composited "over". Then the brushes' regions on the two
// axes (lasso polygons on (x, y) or (y, x); the bounds of range brushes on x or y as lines
// across the frame) outlined, the frame, ticks at 1, 2, 5 x 10^k, tick labels and the axes'
// names (core/text_layer.h). Premultiplied linear RGBA. `doi` has one value per row (NaN: 0).
constexpr int kScatterplotSubpixel = 64;
Image render_scatterplot_reference(const ScatterplotView& view, const Table& cells, const std::vector<double>& doi,
                                   const BrushSet* brushes);

}  // namespace fcv::flowfc
