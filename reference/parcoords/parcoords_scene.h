// A parcoords scene (scenes/parcoords/README.md; TECHNIQUES.md §4, thesis ch. 5), resolved
// against its table: the view (axes, mapping), the brushes and the DOI column, the pixel layout
// of the axes and the line style. Every parcoords variant renders from this one model, and the
// frame's common steps (drawing order, colour and opacity from the DOI, density tone map, axes,
// background) are here once.
#pragma once
#include "core/brush.h"
#include "core/dataset.h"
#include "core/image.h"
#include "core/scene.h"

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace fcv::parcoords {

enum class Blend { Over, Density };

struct Style {
  double line_width = 1.0;                        // pixels
  std::array<double, 3> focus_color{1.0, 0.42, 0.12};
  std::array<double, 3> context_color{0.35, 0.55, 0.95};
  double focus_opacity = 0.85, context_opacity = 0.12;
  Blend blend = Blend::Over;
  double density_gain = 1.0;                      // density tone map: alpha = 1 - exp(-gain * S)
  std::array<double, 3> axis_color{0.85, 0.85, 0.85};
  double axis_width = 1.0;                        // pixels; 0 = no axes
  std::array<double, 3> background{0, 0, 0};
  // A row's line: opacity and colour interpolate linearly between context (DOI 0) and focus (DOI 1).
  double opacity(double doi) const { return context_opacity + (focus_opacity - context_opacity) * doi; }
};

// Pixel positions: axis i at the pixel boundary x_i = round(padding + i (W - 2 padding) / (n - 1)),
// so gap g owns the pixel columns [x_g, x_{g+1}) and gaps never share a pixel; normalized axis
// coordinate y (0 bottom, 1 top) at pixel height padding + (1 - y) (H - 2 padding).
struct Layout {
  int width = 0, height = 0;
  double padding = 24;
  std::vector<int> axis_x;
  double pixel_y(double y) const { return padding + (1.0 - y) * (double(height) - 2 * padding); }
  int gaps() const { return int(axis_x.size()) - 1; }
};

struct ParcoordsScene {
  std::string mode;                               // "render" or "brush"
  std::shared_ptr<const Dataset> dataset;
  const Table* table = nullptr;                   // the data set's table, or attribute_table
  std::shared_ptr<const Table> attribute_table;   // a mesh's point or cell attributes ("attributes")
  AxisView view;
  BrushSet brushes;                               // empty nodes: no brushes (every DOI 0)
  Style style;
  Layout layout;
  int density_bins = 0;                           // density-bins variant: bins per axis (0 = one per pixel row)
  double histogram_opacity = 0.35;                // axis histograms (axis_histograms.h): bar opacity
  std::vector<std::vector<double>> histograms;    // per axis, the row counts per bin ("histogram_bins"; none when empty)

  // Normalized coordinate of `row` on axis `a` (NaN for a missing cell).
  double y(std::size_t a, std::size_t row) const {
    const AxisMapping& m = view.axes[a];
    return m.normalized(table->columns[m.column].values[row]);
  }
};

// Parses and validates a parcoords scene. InputError names the file and the field.
ParcoordsScene load_parcoords_scene(const Scene& scene, int threads);

// The DOI column of the scene's brushes (every 0 without brushes), by the blocked evaluator.
std::vector<double> scene_doi(const ParcoordsScene& s, int threads);

// The documented drawing order of `over` blending: context first, then by increasing DOI, ties
// by row index (a stable sort), so the most interesting lines end on top.
std::vector<std::size_t> drawing_order(const std::vector<double>& doi);

// The rows of `order` (in that order) with a finite coordinate on every axis: what a peer that
// cannot skip single segments draws (the peers leave a row with a missing cell out whole).
std::vector<std::size_t> rows_with_every_cell(const ParcoordsScene& s, const std::vector<std::size_t>& order);

// Premultiplied colour and alpha of a row's line with DOI d: (opacity(d) * colour(d), opacity(d)).
std::array<double, 4> line_rgba(const Style& s, double doi);

// Density tone map of summed premultiplied line colour S (rgb) and alpha S_a: alpha
// a = 1 - exp(-gain S_a), colour = rgb / S_a * a (the DOI-weighted mean line colour), 0 where S_a = 0.
std::array<double, 4> density_tone_map(const Style& s, double r, double g, double b, double a);

// The frame's last steps, the same for every variant: the axis histograms and the axes (exact
// coverage of their rectangles, composited over the lines) and the opaque background under everything.
void finish_frame(const ParcoordsScene& s, Image& image);

}  // namespace fcv::parcoords
