// Axis histograms (axis_histograms.h).
#include "reference/parcoords/axis_histograms.h"

#include "core/draw2d.h"
#include "core/parallel.h"
#include "reference/parcoords/parcoords_scene.h"

#include <algorithm>
#include <cmath>

namespace fcv::parcoords {

namespace {

// The largest bar's length as a fraction of the narrowest gap: bars of neighbouring axes never meet.
constexpr double kMaxBarFraction = 0.4;

}  // namespace

std::vector<std::vector<double>> count_axis_histograms(const ParcoordsScene& s, int bins, int threads) {
  std::vector<std::vector<double>> counts(s.view.axes.size(), std::vector<double>(std::size_t(bins), 0.0));
  parallel_for(0, counts.size(), threads, [&](std::size_t a) {
    for (std::size_t r = 0; r < s.table->rows(); ++r) {
      const double y = s.y(a, r);
      if (std::isnan(y) || y < 0 || y > 1) continue;  // missing, or panned/scaled off the axis
      counts[a][std::size_t(std::min(bins - 1, int(y * bins)))] += 1;
    }
  });
  return counts;
}

void draw_axis_histograms(const ParcoordsScene& s, Image& image) {
  const Layout& l = s.layout;
  if (s.histograms.empty() || l.axis_x.size() < 2) return;
  double top = 0;
  for (const auto& h : s.histograms)
    for (double c : h) top = std::max(top, c);
  if (!(top > 0)) return;
  int narrowest = l.width;
  for (std::size_t i = 1; i < l.axis_x.size(); ++i) narrowest = std::min(narrowest, l.axis_x[i] - l.axis_x[i - 1]);
  const double longest = kMaxBarFraction * narrowest;
  const auto& colour = s.style.axis_color;
  for (std::size_t a = 0; a < s.histograms.size(); ++a) {
    const auto& h = s.histograms[a];
    const double x = l.axis_x[a], side = a + 1 < l.axis_x.size() ? 1.0 : -1.0;
    for (std::size_t b = 0; b < h.size(); ++b) {
      if (!(h[b] > 0)) continue;
      const double len = longest * h[b] / top;
      const double y_hi = l.pixel_y(double(b + 1) / double(h.size())), y_lo = l.pixel_y(double(b) / double(h.size()));
      const auto bar = draw2d::box(std::min(x, x + side * len), y_hi, std::max(x, x + side * len), y_lo);
      draw2d::exact_coverage(bar, 0, l.width, l.width, l.height, [&](int px, int py, double c) {
        const double alpha = c * s.histogram_opacity;
        float* p = image.at(px, py);
        for (int k = 0; k < 3; ++k) p[k] = float(alpha * colour[std::size_t(k)] + (1 - alpha) * p[k]);
        p[3] = float(alpha + (1 - alpha) * p[3]);
      });
    }
  }
}

}  // namespace fcv::parcoords
