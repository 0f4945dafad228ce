// Parcoords scenes (parcoords_scene.h; scenes/parcoords/README.md).
#include "reference/parcoords/parcoords_scene.h"

#include "core/attribute_table.h"
#include "core/draw2d.h"
#include "core/error.h"
#include "core/registry.h"
#include "datasets/registry.h"
#include "reference/parcoords/axis_histograms.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace fcv::parcoords {

namespace {

std::array<double, 3> colour(const JsonFields& f, const std::string& key, std::array<double, 3> fallback) {
  if (!f.has(key)) return fallback;
  const auto v = f.numbers(key, 3);
  for (double c : v)
    if (c < 0 || c > 1) f.fail(key, "expected [r, g, b] in [0, 1]");
  return {v[0], v[1], v[2]};
}

}  // namespace

ParcoordsScene load_parcoords_scene(const Scene& scene, int threads) {
  const JsonFields f = scene.fields();
  f.warn_unknown({"technique", "dataset", "mode", "image", "reference", "budget", "allow_fallback", "axes", "mapping", "brushes", "doi",
                  "line_width", "blend", "density_gain", "density_bins", "padding", "focus_color", "context_color", "focus_opacity",
                  "context_opacity", "axis_color", "axis_width", "background", "histogram_bins", "histogram_opacity", "attributes"});
  ParcoordsScene s;
  s.mode = TechniqueRegistry::get("parcoords").mode_of(scene.json, scene.file.string()).name;
  s.dataset = load_dataset_cached(scene.dataset);
  s.table = s.dataset->table();
  if (const Mesh* mesh = s.dataset->mesh()) {  // a mesh's point or cell attributes as the table
    const std::string site = f.choice("attributes", {"points", "cells"}, "cells");
    s.attribute_table = std::make_shared<const Table>(attribute_table(*mesh, site == "cells" ? AttributeSite::Cells : AttributeSite::Points));
    s.table = s.attribute_table.get();
  } else if (f.has("attributes")) {
    f.fail("attributes", "applies to meshes only; this data set is a " + std::string(s.dataset->kind()));
  }
  if (!s.table)
    f.fail("dataset", "expected a table (e.g. cars, flights-200k, table:rows=...) or a mesh, got a " + std::string(s.dataset->kind()));
  if (s.table->rows() == 0) f.fail("dataset", "the table has no rows");
  s.view = parse_axis_view(f, *s.table);
  if (f.has("brushes")) {
    const auto& b = scene.json.at("brushes");
    const std::string doi = f.string("doi", "");
    if (b.is_string()) {
      std::filesystem::path p = b.get<std::string>();
      if (!p.is_absolute()) p = scene.base_dir() / p;
      s.brushes = load_brushes(p, *s.table, s.view, doi);
    } else if (b.is_object()) {
      s.brushes = parse_brushes(b, scene.file.string() + ": brushes", *s.table, s.view, doi);
    } else {
      f.fail("brushes", "expected a brush file name or a {\"brushes\": [...]} object");
    }
  } else if (f.has("doi")) {
    f.fail("doi", "names a brush, but the scene has no \"brushes\"");
  }
  if (s.mode == "brush" && s.brushes.nodes.empty()) f.fail("brushes", "mode \"brush\" needs brushes");

  Style& st = s.style;
  st.line_width = f.number("line_width", 1.0, 0.0, 64.0);
  st.blend = f.choice("blend", {"over", "density"}, "over") == "over" ? Blend::Over : Blend::Density;
  st.density_gain = f.number("density_gain", 1.0);
  if (st.density_gain <= 0) f.fail("density_gain", "expected a number > 0");
  st.focus_color = colour(f, "focus_color", st.focus_color);
  st.context_color = colour(f, "context_color", st.context_color);
  st.focus_opacity = f.number("focus_opacity", st.focus_opacity, 0.0, 1.0);
  st.context_opacity = f.number("context_opacity", st.context_opacity, 0.0, 1.0);
  st.axis_color = colour(f, "axis_color", st.axis_color);
  st.axis_width = f.number("axis_width", st.axis_width, 0.0, 16.0);
  st.background = colour(f, "background", st.background);
  s.density_bins = int(f.integer("density_bins", 0, 0, 1 << 14));

  Layout& l = s.layout;
  l.width = scene.width;
  l.height = scene.height;
  l.padding = f.number("padding", 24.0, 0.0);
  const int n = int(s.view.axes.size());
  if (double(l.width) - 2 * l.padding < double(n - 1) || double(l.height) - 2 * l.padding < 1)
    f.fail("padding", "the image (" + std::to_string(l.width) + "x" + std::to_string(l.height) + ") minus the padding leaves less than one pixel per gap for " +
                          std::to_string(n) + " axes");
  for (int i = 0; i < n; ++i) l.axis_x.push_back(int(std::lround(l.padding + double(i) * (double(l.width) - 2 * l.padding) / double(n - 1))));
  const int histogram_bins = int(f.integer("histogram_bins", 0, 0, 4096));
  s.histogram_opacity = f.number("histogram_opacity", s.histogram_opacity, 0.0, 1.0);
  if (histogram_bins > 0 && s.mode == "render") s.histograms = count_axis_histograms(s, histogram_bins, threads);
  return s;
}

std::vector<double> scene_doi(const ParcoordsScene& s, int threads) {
  if (s.brushes.nodes.empty()) return std::vector<double>(s.table->rows(), 0.0);
  return brush_doi(s.brushes, *s.table, s.view, threads);
}

std::vector<std::size_t> drawing_order(const std::vector<double>& doi) {
  std::vector<std::size_t> order(doi.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return doi[a] < doi[b]; });
  return order;
}

std::vector<std::size_t> rows_with_every_cell(const ParcoordsScene& s, const std::vector<std::size_t>& order) {
  std::vector<std::size_t> kept;
  kept.reserve(order.size());
  for (std::size_t r : order) {
    bool finite = true;
    for (std::size_t a = 0; a < s.view.axes.size() && finite; ++a) finite = std::isfinite(s.y(a, r));
    if (finite) kept.push_back(r);
  }
  return kept;
}

std::array<double, 4> line_rgba(const Style& s, double d) {
  const double a = s.opacity(d);
  std::array<double, 4> c{};
  for (int k = 0; k < 3; ++k) c[std::size_t(k)] = a * (s.context_color[std::size_t(k)] + (s.focus_color[std::size_t(k)] - s.context_color[std::size_t(k)]) * d);
  c[3] = a;
  return c;
}

std::array<double, 4> density_tone_map(const Style& s, double r, double g, double b, double a) {
  if (!(a > 0)) return {0, 0, 0, 0};
  // 1 - exp(-x) rounds to exactly 1 in double once exp(-x) < 2^-54 (x > 37.43): skip the exp
  // there (the same value, bit for bit, without glibc's slow path near underflow)
  constexpr double kSaturated = 38.0;
  const double x = s.density_gain * a;
  const double alpha = x > kSaturated ? 1.0 : 1.0 - std::exp(-x);
  const double k = alpha / a;
  return {r * k, g * k, b * k, alpha};
}

void finish_frame(const ParcoordsScene& s, Image& image) {
  const Layout& l = s.layout;
  const Style& st = s.style;
  draw_axis_histograms(s, image);
  if (st.axis_width > 0) {
    for (int x : l.axis_x) {
      const auto rect = draw2d::box(x - 0.5 * st.axis_width, l.pixel_y(1.0), x + 0.5 * st.axis_width, l.pixel_y(0.0));
      draw2d::exact_coverage(rect, 0, l.width, l.width, l.height, [&](int px, int py, double c) {
        float* p = image.at(px, py);
        for (int k = 0; k < 3; ++k) p[k] = float(c * st.axis_color[std::size_t(k)] + (1 - c) * p[k]);
        p[3] = float(c + (1 - c) * p[3]);
      });
    }
  }
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      float* p = image.at(x, y);
      for (int k = 0; k < 3; ++k) p[k] = float(p[k] + (1.0 - p[3]) * st.background[std::size_t(k)]);
      p[3] = 1.0f;
    }
}

}  // namespace fcv::parcoords
