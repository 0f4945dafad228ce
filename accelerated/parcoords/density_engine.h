// The aggregated density frame shared by the `density-bins` and `progressive` variants (issue 15):
// per gap a DOI-weighted 2D histogram of the segments' pixel heights at the two axes, drawn
// column by column.
//
// 1. Histogram. Bins of `bin_px` x `bin_px` pixels over (height at the left axis, height at the
//    right axis); one packed bin {S_l, S_r, W0, W1}: the context and focus weights
//    W0 = sum opacity(d)(1 - d), W1 = sum opacity(d) d (premultiplied colour W0 context +
//    W1 focus, alpha W0 + W1: the linear mix of parcoords_scene.h line_rgba) and the weighted
//    sums of the segments' end heights. A bin is drawn as one line between the weighted mean
//    end heights of its segments (its first moment: a bin holding one segment draws it exactly).
//    A segment with an end outside the image height is drawn on its own ("unbinned").
// 2. Drawing, column by column (one 64-column tile per task, each column's accumulator of
//    (H + 4) x 2 floats stays in L1). A line joining heights a (left axis) and b (right axis)
//    over a gap of width G crosses column px (centre t = (px + 1/2 - x_g) / G) at
//    y = a + (b - a) t with the per-column slope s = (b - a) / G; its exact area in the column is
//    h = w sqrt(1 + s^2), spread over the box of width L = sqrt(h^2 + s^2) centred at y (the
//    same mean and variance as the exact profile, box(h) convolved with box(|s|)). The box's
//    pixel coverages are deposited as four linear-interpolated steps into a difference array
//    (+h/L at y - L/2, -h/L at y + L/2) and one prefix sum per column gives them exactly:
//    cost per (bin, column) is constant, whatever the slope.
// Every pixel's sum runs in bin order within its tile's column, so the image does not depend
// on the thread count.
#pragma once
#include "reference/parcoords/parcoords_scene.h"

#include <cstddef>
#include <vector>

namespace fcv::parcoords {

// Per-row inputs of a density frame, computed once per DOI column.
struct DensityRows {
  std::vector<float> w0, w1;  // opacity(d)(1 - d), opacity(d) d
};
DensityRows density_rows(const Style& st, const std::vector<double>& doi);

// Pixel heights of every row on every axis (float; NaN for a missing cell), rows r = 0, step, 2 step, ...
std::vector<std::vector<float>> axis_pixel_heights(const ParcoordsScene& s, std::size_t step, int threads);

struct DensityStats {
  double segments = 0, skipped = 0, bins = 0, unbinned = 0, bin_columns = 0, gaps = 0;
};

// The automatic bin size for `segments` segments per gap: 1 pixel up to 1e5 segments, then
// growing as sqrt(segments / 1e5) (the drawing cost, bins x columns, stays flat in rows while
// the mean bin holds enough segments that the image is a smooth density).
float auto_bin_px(double segments_per_gap);

// Draws the density of the rows r = 0, step, 2 step, ... (heights `ys` from axis_pixel_heights
// with the same step, weights `rows` scaled by `weight_scale`) into `acc` (W0, W1 per pixel,
// width x height x 2 floats), gaps whose flag in `gaps` is set (all when empty); other gaps'
// columns are left as they are. bin_px <= 0: auto_bin_px.
DensityStats draw_density(const ParcoordsScene& s, const std::vector<std::vector<float>>& ys, const DensityRows& rows, std::size_t step,
                          float weight_scale, float bin_px, const std::vector<bool>& gaps, std::vector<float>& acc, int threads);

// The frame from `acc`: tone map (parcoords_scene.h density_tone_map of W0 context + W1 focus),
// axes and background.
Image density_image(const ParcoordsScene& s, const std::vector<float>& acc, int threads);

}  // namespace fcv::parcoords
