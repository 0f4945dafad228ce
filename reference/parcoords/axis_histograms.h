// Histograms along the axes (thesis ch. 5, TECHNIQUES.md §4 "view state"): per axis, the rows'
// normalized coordinates counted in `histogram_bins` equal bins over [0, 1] (NaN cells skipped),
// drawn semi-transparent as bars to the right of each axis (to the left of the last one), bar
// length proportional to the count (the largest bin of all axes reaches kMaxBarFraction of the
// narrowest gap). Counted once when the scene loads; drawn by finish_frame for every variant.
#pragma once
#include "core/image.h"

#include <vector>

namespace fcv::parcoords {

struct ParcoordsScene;

// counts[a][b]: rows whose coordinate on axis a falls in bin b (the top bin holds y = 1).
std::vector<std::vector<double>> count_axis_histograms(const ParcoordsScene& s, int bins, int threads);

// Composites the scene's histograms over `image` (premultiplied RGBA, before the background):
// each bar's exact box coverage c gives alpha c * histogram_opacity in the axis colour.
void draw_axis_histograms(const ParcoordsScene& s, Image& image);

}  // namespace fcv::parcoords
