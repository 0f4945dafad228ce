// The "map" application (applications.h; thesis §6.5.2, Fig. 6.5 d: GIS layers, the roads
// sharp and the other layers blurred): vector layers from a GeoJSON FeatureCollection, one
// object per layer (the features' value of a property), fitted to the frame. Fields:
//   "geojson": file                  a FeatureCollection; planar coordinates [x, y] (y up)
//   "layer_property": name           the feature property naming its layer (default "layer")
//   "relevance": {"roads": 1, ...}   r per layer; "default_relevance" (default 0) for the others
//   "order": [layer, ...]            drawing order (default: the layers' first appearance in the file)
//   "style": {"roads": {"width": px, "color": [r, g, b, a], "radius": px}, ...}
//                                    lines' width, points' radius and the colour per layer
//                                    (defaults for roads, rivers, water, buildings, parks, rail, pois)
//   "margin": px                     around the fitted extent (default 12)
// Geometries: LineString / MultiLineString as lines of the layer's width (exact coverage of
// each segment's rectangle, round joins: a disc of the width at each inner vertex); Polygon /
// MultiPolygon filled (exact area coverage, holes cut, app_drawing.h); Point / MultiPoint as
// discs. A file that does not parse, a feature without a geometry or with malformed coordinates
// is an InputError naming the file and the feature index.
#include "core/error.h"
#include "reference/sdof/app_drawing.h"
#include "reference/sdof/app_inputs.h"
#include "reference/sdof/applications.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace fcv::sdof {

namespace map_detail {

using nlohmann::json;
using Ring = std::vector<draw2d::Point>;

constexpr double kDefaultMargin = 12, kMaxMargin = 1024, kMaxWidth = 256;
constexpr draw::Rgba kLand{0.95f, 0.94f, 0.9f, 1.0f};

struct Style {
  double width = 1.5, radius = 3;
  draw::Rgba colour{0.45f, 0.45f, 0.45f, 1.0f};
};

Style default_style(const std::string& layer) {
  if (layer == "roads") return {3.0, 3, {0.25f, 0.25f, 0.28f, 1.0f}};
  if (layer == "rivers") return {6.0, 3, {0.3f, 0.55f, 0.85f, 1.0f}};
  if (layer == "water") return {2.0, 3, {0.55f, 0.75f, 0.95f, 1.0f}};
  if (layer == "buildings") return {1.0, 3, {0.78f, 0.45f, 0.35f, 1.0f}};
  if (layer == "parks") return {1.0, 3, {0.55f, 0.8f, 0.45f, 1.0f}};
  if (layer == "rail") return {2.0, 3, {0.5f, 0.35f, 0.55f, 1.0f}};
  if (layer == "pois") return {1.0, 3.5, {0.85f, 0.15f, 0.2f, 1.0f}};
  return {};
}

// One feature's geometry: lines, polygons (rings) and points, in data coordinates.
struct Shapes {
  std::vector<Ring> lines;
  std::vector<std::vector<Ring>> polygons;
  std::vector<draw2d::Point> points;
};

struct Feature {
  std::string layer;
  Shapes shapes;
};

class FeatureReader {
 public:
  FeatureReader(std::string file, std::size_t index) : file_(std::move(file)), index_(index) {}
  [[noreturn]] void fail(const std::string& what) const {
    fail_input(file_, "features[" + std::to_string(index_) + "]: " + what);
  }
  draw2d::Point point(const json& c) const {
    if (!c.is_array() || c.size() < 2 || !c[0].is_number() || !c[1].is_number()) fail("expected a position [x, y], got " + c.dump());
    const draw2d::Point p{c[0].get<double>(), c[1].get<double>()};
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) fail("a position is not finite");
    return p;
  }
  Ring ring(const json& c, std::size_t min_points) const {
    if (!c.is_array() || c.size() < min_points) fail("expected an array of at least " + std::to_string(min_points) + " positions");
    Ring r;
    for (const auto& p : c) r.push_back(point(p));
    return r;
  }
  std::vector<Ring> polygon(const json& c) const {
    if (!c.is_array() || c.empty()) fail("expected a polygon: an array of linear rings");
    std::vector<Ring> rings;
    for (const auto& r : c) {
      Ring ring_points = ring(r, 4);  // a closed ring repeats its first position
      ring_points.pop_back();
      rings.push_back(std::move(ring_points));
    }
    return rings;
  }
  void geometry(const json& g, Shapes& out) const {
    if (!g.is_object() || !g.contains("type") || !g["type"].is_string()) fail("expected a geometry object with a \"type\"");
    const std::string type = g["type"].get<std::string>();
    if (type == "GeometryCollection") {
      if (!g.contains("geometries") || !g["geometries"].is_array()) fail("a GeometryCollection needs \"geometries\"");
      for (const auto& part : g["geometries"]) geometry(part, out);
      return;
    }
    if (!g.contains("coordinates")) fail("the " + type + " has no \"coordinates\"");
    const json& c = g["coordinates"];
    auto each = [&](auto&& body) {
      if (!c.is_array()) fail("expected an array of coordinates");
      for (const auto& part : c) body(part);
    };
    if (type == "Point") out.points.push_back(point(c));
    else if (type == "MultiPoint") each([&](const json& p) { out.points.push_back(point(p)); });
    else if (type == "LineString") out.lines.push_back(ring(c, 2));
    else if (type == "MultiLineString") each([&](const json& l) { out.lines.push_back(ring(l, 2)); });
    else if (type == "Polygon") out.polygons.push_back(polygon(c));
    else if (type == "MultiPolygon") each([&](const json& p) { out.polygons.push_back(polygon(p)); });
    else fail("unknown geometry type \"" + type + "\"");
  }

 private:
  std::string file_;
  std::size_t index_;
};

std::vector<Feature> read_features(const std::filesystem::path& path, const std::string& layer_property) {
  const json doc = read_json_file(path);
  if (!doc.is_object() || doc.value("type", "") != "FeatureCollection" || !doc.contains("features") || !doc["features"].is_array())
    fail_input(path.string(), "expected a GeoJSON FeatureCollection with a \"features\" array");
  std::vector<Feature> out;
  for (std::size_t i = 0; i < doc["features"].size(); ++i) {
    const json& f = doc["features"][i];
    const FeatureReader reader(path.string(), i);
    if (!f.is_object()) reader.fail("expected a Feature object");
    if (!f.contains("geometry") || f["geometry"].is_null()) reader.fail("no geometry");
    Feature feature;
    const json& props = f.contains("properties") && f["properties"].is_object() ? f["properties"] : json::object();
    if (!props.contains(layer_property) || !props[layer_property].is_string())
      reader.fail("no string property \"" + layer_property + "\" naming its layer");
    feature.layer = props[layer_property].get<std::string>();
    reader.geometry(f["geometry"], feature.shapes);
    out.push_back(std::move(feature));
  }
  if (out.empty()) fail_input(path.string(), "the FeatureCollection has no features");
  return out;
}

// Data coordinates to frame pixels: the extent scaled uniformly into the frame less the
// margin, centred, y flipped (y up in the data, down in the frame).
struct Fit {
  double scale = 1, x_min = 0, y_max = 0, off_x = 0, off_y = 0;
  draw2d::Point operator()(draw2d::Point p) const { return {off_x + (p.x - x_min) * scale, off_y + (y_max - p.y) * scale}; }
};

Fit fit_extent(const std::vector<Feature>& features, int width, int height, double margin, const std::string& file) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  auto grow = [&](const draw2d::Point& p) { x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y); };
  for (const auto& f : features) {
    for (const auto& l : f.shapes.lines) std::for_each(l.begin(), l.end(), grow);
    for (const auto& poly : f.shapes.polygons)
      for (const auto& r : poly) std::for_each(r.begin(), r.end(), grow);
    std::for_each(f.shapes.points.begin(), f.shapes.points.end(), grow);
  }
  // positions are finite, but two of them more than DBL_MAX apart would scale by 0 and place every shape at NaN
  if (!std::isfinite(x1 - x0) || !std::isfinite(y1 - y0)) fail_input(file, "the features' extent is too large (positions more than 1.8e308 apart)");
  const double span_x = std::max(x1 - x0, 1e-12), span_y = std::max(y1 - y0, 1e-12);
  Fit fit;
  fit.scale = std::min((width - 2 * margin) / span_x, (height - 2 * margin) / span_y);
  fit.x_min = x0;
  fit.y_max = y1;
  fit.off_x = 0.5 * (width - span_x * fit.scale);
  fit.off_y = 0.5 * (height - span_y * fit.scale);
  return fit;
}

Style style_of(const JsonFields& f, const std::string& layer) {
  Style s = default_style(layer);
  if (!f.has("style") || !f.child("style").has(layer)) return s;
  const JsonFields st = f.child("style").child(layer);
  s.width = st.number("width", s.width, 0.0, kMaxWidth);
  s.radius = st.number("radius", s.radius, 0.0, kMaxWidth);
  if (st.has("color")) {
    const auto c = st.numbers("color", 4);
    for (double v : c)
      if (!(v >= 0 && v <= 1)) st.fail("color", "expected [r, g, b, a] in [0, 1]");
    s.colour = {float(c[0]), float(c[1]), float(c[2]), float(c[3])};
  }
  return s;
}

Object layer_object(const std::string& name, double relevance, const std::vector<const Shapes*>& shapes, const Style& st, const Fit& fit,
                    int width, int height) {
  // the layer's pixel box: its shapes' extent grown by half the line width and the point radius
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  auto grow = [&](const draw2d::Point& p) { x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y); };
  for (const Shapes* s : shapes) {
    for (const auto& l : s->lines)
      for (const auto& p : l) grow(fit(p));
    for (const auto& poly : s->polygons)
      for (const auto& r : poly)
        for (const auto& p : r) grow(fit(p));
    for (const auto& p : s->points) grow(fit(p));
  }
  const double pad = std::max(0.5 * st.width, st.radius) + 1;
  const draw::PixelBox box = draw::pixel_box(x0 - pad, y0 - pad, x1 + pad, y1 + pad, width, height);
  draw::Layer layer(box);
  draw::Mask m(box);
  for (const Shapes* s : shapes) {
    for (const auto& poly : s->polygons) {
      std::vector<Ring> rings;
      for (const auto& r : poly) {
        Ring px;
        for (const auto& p : r) px.push_back(fit(p));
        rings.push_back(std::move(px));
      }
      draw::cover_polygon(m, rings);
    }
    for (const auto& l : s->lines) {
      for (std::size_t i = 0; i + 1 < l.size(); ++i) draw::cover_line(m, fit(l[i]), fit(l[i + 1]), st.width);
      for (std::size_t i = 1; i + 1 < l.size(); ++i) {  // round joins
        const auto c = fit(l[i]);
        draw::cover_disc(m, c.x, c.y, 0.5 * st.width);
      }
    }
    for (const auto& p : s->points) {
      const auto c = fit(p);
      draw::cover_disc(m, c.x, c.y, st.radius);
    }
  }
  draw::paint(layer, m, st.colour);
  return draw::make_object(name, relevance, std::move(layer));
}

Frame build_map(const Scene& scene, int /*threads*/) {
  const JsonFields f = scene.fields();
  const std::string layer_property = f.string("layer_property", "layer");
  const std::filesystem::path geojson = input_file(scene, f, "geojson");
  const std::vector<Feature> features = read_features(geojson, layer_property);
  const double margin = f.number("margin", kDefaultMargin, 0.0, kMaxMargin);
  const double default_relevance = f.number("default_relevance", 0.0, 0.0, 1.0);

  std::vector<std::string> layers;  // first appearance
  std::map<std::string, std::vector<const Shapes*>> by_layer;
  for (const auto& feature : features) {
    if (!by_layer.count(feature.layer)) layers.push_back(feature.layer);
    by_layer[feature.layer].push_back(&feature.shapes);
  }
  if (f.has("order")) {
    std::vector<std::string> order;
    for (const auto& v : f.json().at("order")) {
      if (!v.is_string() || !by_layer.count(v.get<std::string>())) f.fail("order", "expected names of the file's layers, got " + v.dump());
      order.push_back(v.get<std::string>());
    }
    for (const auto& l : layers)  // layers the order leaves out are drawn after, in file order
      if (std::find(order.begin(), order.end(), l) == order.end()) order.push_back(l);
    layers = order;
  }
  std::map<std::string, double> relevance;
  if (f.has("relevance")) {
    const JsonFields r = f.child("relevance");
    for (const auto& [name, value] : r.json().items()) {
      if (!by_layer.count(name)) r.fail(name, "no layer \"" + name + "\" in the GeoJSON (property \"" + layer_property + "\")");
      relevance[name] = r.number(name, std::nullopt, 0.0, 1.0);
    }
  }

  Frame frame;
  frame.width = scene.width;
  frame.height = scene.height;
  if (2 * margin >= std::min(frame.width, frame.height)) f.fail("margin", "leaves no room in the frame");
  const Fit fit = fit_extent(features, frame.width, frame.height, margin, geojson.string());
  frame.objects.push_back(draw::background_object(frame.width, frame.height, kLand));
  for (const auto& name : layers) {
    const double r = relevance.count(name) ? relevance[name] : default_relevance;
    frame.objects.push_back(layer_object(name, r, by_layer[name], style_of(f, name), fit, frame.width, frame.height));
  }
  return frame;
}

}  // namespace map_detail

FCV_SDOF_APPLICATION(map, "map", map_detail::build_map);

}  // namespace fcv::sdof
