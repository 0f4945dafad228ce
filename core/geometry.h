// Geometry outputs of techniques that produce neither an image nor a field (issue "the harness
// opens to every kind of technique"): polylines with per-vertex attributes (streamlines, written
// as .vtp) and axis-aligned boxes (layouts: instrument boxes in screen pixels, written as JSON).
#pragma once
#include <array>
#include <map>
#include <string>
#include <vector>

namespace fcv {

struct Polyline {
  std::vector<std::array<double, 3>> points;
  std::map<std::string, std::vector<double>> attributes;  // one value per point (e.g. "doi", "speed")
};

// A box [x0, x1] x [y0, y1]; `id` pairs boxes of two layouts (the reference's and a variant's).
struct Box {
  std::string id;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
  std::array<double, 2> centre() const { return {0.5 * (x0 + x1), 0.5 * (y0 + y1)}; }
};

}  // namespace fcv
