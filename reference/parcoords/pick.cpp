#include "reference/parcoords/pick.h"

#include <algorithm>
#include <cmath>

namespace fcv::parcoords {

std::optional<Pick> pick_row(const ParcoordsScene& s, const std::vector<double>& doi, int x, int y) {
  const Layout& l = s.layout;
  int g = 0;
  while (g + 1 < l.gaps() && x >= l.axis_x[std::size_t(g) + 1]) ++g;
  const double px = x + 0.5, py = y + 0.5, x0 = l.axis_x[std::size_t(g)], x1 = l.axis_x[std::size_t(g) + 1];
  std::optional<Pick> best;
  for (std::size_t r = 0; r < s.table->rows(); ++r) {
    const double yl = s.y(std::size_t(g), r), yr = s.y(std::size_t(g) + 1, r);
    if (std::isnan(yl) || std::isnan(yr)) continue;
    // distance from (px, py) to the segment (x0, Yl)-(x1, Yr)
    const double ax = x0, ay = l.pixel_y(yl), dx = x1 - x0, dy = l.pixel_y(yr) - ay;
    const double t = std::clamp(((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
    const double d = std::hypot(px - (ax + t * dx), py - (ay + t * dy));
    const bool on_top = best && d == best->distance && doi[r] >= best->doi;  // later in drawing order
    if (!best || d < best->distance || on_top) best = Pick{r, d, doi[r], g};
  }
  return best;
}

nlohmann::json pick_json(const ParcoordsScene& s, const Pick& p) {
  nlohmann::json values = nlohmann::json::object();
  for (const Column& c : s.table->columns) {
    if (!c.numeric) values[c.name] = c.text[p.row];
    else if (std::isnan(c.values[p.row])) values[c.name] = nullptr;
    else values[c.name] = c.values[p.row];
  }
  return {{"row", p.row},
          {"distance_px", p.distance},
          {"doi", p.doi},
          {"gap", {s.view.axes[std::size_t(p.gap)].name, s.view.axes[std::size_t(p.gap) + 1].name}},
          {"values", values}};
}

}  // namespace fcv::parcoords
