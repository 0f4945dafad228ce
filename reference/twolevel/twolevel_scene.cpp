#include "reference/twolevel/twolevel_scene.h"

#include "core/error.h"
#include "datasets/registry.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>

namespace fcv {

namespace {

const std::vector<std::string> kModeNames = {"dvr", "mip", "surface", "xray", "contour", "lmip"};

// Colours of objects that name none, in order of their position in the scene.
Eigen::Vector3d palette_colour(std::size_t i) {
  static const Eigen::Vector3d colours[] = {{0.95, 0.85, 0.7}, {0.9, 0.3, 0.25}, {0.3, 0.6, 0.95}, {0.4, 0.85, 0.4},
                                            {0.95, 0.75, 0.2}, {0.75, 0.45, 0.9}, {0.3, 0.85, 0.85}, {0.95, 0.5, 0.7}};
  return colours[i % (sizeof(colours) / sizeof(colours[0]))];
}

Eigen::Vector3d vector3(const JsonFields& f, const std::string& key) {
  const auto v = f.numbers(key, 3);
  return {v[0], v[1], v[2]};
}

Eigen::Vector3d unit_vector3(const JsonFields& f, const std::string& key) {
  const Eigen::Vector3d v = vector3(f, key);
  if (!(v.norm() > 0)) f.fail(key, "expected a non-zero direction [x, y, z]");
  return v.normalized();
}

Eigen::Vector3d colour3(const JsonFields& f, const std::string& key) {
  const Eigen::Vector3d c = vector3(f, key);
  for (int i = 0; i < 3; ++i)
    if (c[i] < 0) f.fail(key, "expected colour components >= 0");
  return c;
}

std::array<double, 2> range2(const JsonFields& f, const std::string& key) {
  const auto v = f.numbers(key, 2);
  if (!(v[0] < v[1])) f.fail(key, "expected [lo, hi] with lo < hi");
  return {v[0], v[1]};
}

bool relative_units(const JsonFields& f, const std::string& key, bool fallback) {
  return f.choice(key, {"relative", "absolute"}, fallback ? "relative" : "absolute") == "relative";
}

LevelLines parse_level_lines(const JsonFields& f, LevelLines l) {
  f.warn_unknown({"enabled", "axis", "normal", "every", "thickness", "color", "scale"});
  l.enabled = f.boolean("enabled", true);
  if (f.has("axis") && f.has("normal")) f.fail("axis", "give either \"axis\" or \"normal\", not both");
  if (f.has("axis")) {
    const std::string a = f.choice("axis", {"x", "y", "z"});
    l.normal = Eigen::Vector3d::Unit(a == "x" ? 0 : a == "y" ? 1 : 2);
  }
  if (f.has("normal")) l.normal = unit_vector3(f, "normal");
  l.every = f.number("every", l.every);
  if (l.every <= 0) f.fail("every", "expected a distance > 0 (voxels)");
  l.thickness = f.number("thickness", l.thickness);
  if (l.thickness <= 0 || l.thickness > l.every) f.fail("thickness", "expected a thickness in (0, every] (voxels)");
  if (f.has("color")) l.colour = colour3(f, "color");
  l.scale = f.number("scale", l.scale, 0.0);
  return l;
}

ContourStyle parse_contour(const JsonFields& f, ContourStyle c) {
  f.warn_unknown({"surfaceness", "surfaceness_units", "exponent", "compositing", "depth_cue", "lmip_threshold",
                  "blend_opacity", "blend_scale", "phong_weight", "level_lines"});
  if (f.has("surfaceness")) {
    c.surfaceness = range2(f, "surfaceness");
    if (c.surfaceness[0] < 0) f.fail("surfaceness", "expected gradient magnitudes >= 0");
  }
  c.relative = relative_units(f, "surfaceness_units", c.relative);
  c.exponent = f.number("exponent", c.exponent);
  if (!(c.exponent > 0)) f.fail("exponent", "expected an exponent > 0");
  const char* current = c.compositing == ContourCompositing::Mip           ? "mip"
                        : c.compositing == ContourCompositing::MipDepthCue ? "mip-depth"
                        : c.compositing == ContourCompositing::Lmip        ? "lmip"
                                                                           : "blend";
  const std::string comp = f.choice("compositing", {"mip", "mip-depth", "lmip", "blend"}, current);
  c.compositing = comp == "mip"         ? ContourCompositing::Mip
                  : comp == "mip-depth" ? ContourCompositing::MipDepthCue
                  : comp == "lmip"      ? ContourCompositing::Lmip
                                        : ContourCompositing::Blend;
  c.depth_cue = f.number("depth_cue", c.depth_cue, 0.0, 1.0);
  c.lmip_threshold = f.number("lmip_threshold", c.lmip_threshold, 0.0, 1.0);
  const std::string bo =
      f.choice("blend_opacity", {"intensity", "surfaceness"},
               c.blend_opacity == BlendOpacity::Intensity ? "intensity" : "surfaceness");
  c.blend_opacity = bo == "intensity" ? BlendOpacity::Intensity : BlendOpacity::Surfaceness;
  c.blend_scale = f.number("blend_scale", c.blend_scale, 0.0);
  c.phong_weight = f.number("phong_weight", c.phong_weight, 0.0, 1.0);
  if (f.has("level_lines")) c.level_lines = parse_level_lines(f.child("level_lines"), c.level_lines);
  return c;
}

OpacityModulation parse_modulation(const JsonFields& f) {
  f.warn_unknown({"by", "to", "range", "units", "invert"});
  OpacityModulation m;
  const std::string by = f.choice("by", {"gradient", "distance"});
  if (by == "gradient") {
    m.source = OpacityModulation::Source::GradientMagnitude;
    m.range = f.has("range") ? range2(f, "range") : std::array<double, 2>{0.0, 0.25};
    m.relative = relative_units(f, "units", true);
  } else {
    m.source = OpacityModulation::Source::Distance;
    m.to_label = std::uint16_t(f.integer("to", std::nullopt, 0, 65535));
    m.range = f.has("range") ? range2(f, "range") : std::array<double, 2>{0.0, 10.0};
    if (f.has("units") && f.string("units") != "absolute") f.fail("units", "distances are in world units (\"absolute\")");
    m.relative = false;
    m.invert = true;  // near the other object = opaque, unless the scene says otherwise
  }
  m.invert = f.boolean("invert", m.invert);
  return m;
}

// Reads the style fields present in `f` over `s` (an object's defaults, or the object a
// clipped part comes from).
ObjectStyle parse_style(const JsonFields& f, ObjectStyle s) {
  if (f.has("name")) s.name = f.string("name");
  s.visible = f.boolean("visible", s.visible);
  if (f.has("mode")) s.mode = parse_local_mode(f.choice("mode", kModeNames));
  if (f.has("color")) s.colour = colour3(f, "color");
  s.opacity = f.number("opacity", s.opacity, 0.0, 1.0);
  if (f.has("tf")) s.tf = TransferFunction::from_json(f.child("tf"), s.colour.cast<float>());
  if (f.has("iso")) s.iso = f.number("iso");
  if (f.has("xray_scale")) {
    s.xray_scale = f.number("xray_scale");
    if (!(*s.xray_scale > 0)) f.fail("xray_scale", "expected a scale > 0");
  }
  if (f.has("lmip_threshold")) s.lmip_threshold = f.number("lmip_threshold");
  if (f.has("contour")) s.contour = parse_contour(f.child("contour"), s.contour);
  if (f.has("modulate")) s.modulation = parse_modulation(f.child("modulate"));
  return s;
}

// What "MIP of MIP" (global mode mip, thesis §2.3.2) takes the maximum of, for a style drawn
// in it (global_mip_key, representative.h): the maximum datum's place in the data range for
// mip and lmip objects; the projected contour intensity I for contour objects projected by a
// maximum (compositing mip, mip-depth or lmip, thesis §3.2). Other styles have no maximum of
// either (dvr, surface, xray, contour blend): nullptr.
const char* mip_quantity(const ObjectStyle& s) {
  if (s.mode == LocalMode::Mip || s.mode == LocalMode::Lmip) return "the maximum data value";
  if (s.mode == LocalMode::Contour && s.contour.compositing != ContourCompositing::Blend)
    return "the maximum contour intensity";
  return nullptr;
}

std::string mode_description(const ObjectStyle& s) {
  std::string d = std::string("mode ") + to_string(s.mode);
  if (s.mode == LocalMode::Contour && s.contour.compositing == ContourCompositing::Blend) d += " with blend compositing";
  return d;
}

// The thesis defines MIP of MIP only "if all objects in the data-set are rendered by the use of
// MIP themselves" (§2.3.2): then the brightest representative wins, as in standard MIP. A
// scene whose drawn styles are not all maxima of one quantity would compare a data value with
// an opacity or a contour intensity, which the thesis does not define: rejected, naming the
// field of the first style that breaks the rule (its objects[i] entry, its clip plane's
// "clipped" style, or "global" when the objects come from the labels in the default mode).
void check_global_mip(const TwoLevelScene& s, const JsonFields& f) {
  if (s.global != GlobalMode::Mip) return;
  const std::string expected =
      "\"global\": \"mip\" (MIP of MIP, thesis §2.3.2) is defined only when every drawn object is itself a "
      "maximum of one quantity: expected every drawn object in mode mip or lmip (their maximum data value), or every "
      "one in mode contour with compositing mip, mip-depth or lmip (their maximum contour intensity); ";
  const std::string file = f.file() + ": ";
  auto field_of = [&](std::size_t style) {
    if (style < s.object_count) {
      const bool blend = s.styles[style].mode == LocalMode::Contour && mip_quantity(s.styles[style]) == nullptr;
      return "objects[" + std::to_string(style) + "]." + (blend ? "contour.compositing" : "mode");
    }
    for (std::size_t p = 0; p < s.clip_planes.size(); ++p)
      for (int c : s.clip_planes[p].clipped_style)
        if (c == int(style)) return "clip_planes[" + std::to_string(p) + "].clipped.mode";
    return std::string("global");
  };
  if (!s.objects_given) {
    const ObjectStyle& proto = s.styles.front();
    if (!mip_quantity(proto))
      fail_input(file + "global", expected + "without \"objects\" every object is drawn in the technique's default " +
                                      mode_description(proto));
  }
  const char* quantity = nullptr;
  std::size_t first = 0;
  for (std::size_t i = 0; i < s.styles.size(); ++i) {
    const ObjectStyle& st = s.styles[i];
    if (!st.visible) continue;  // no representative
    const char* q = mip_quantity(st);
    if (!q) fail_input(file + field_of(i), expected + "got " + mode_description(st));
    if (!quantity) {
      quantity = q;
      first = i;
    } else if (std::string(q) != quantity) {
      fail_input(file + field_of(i), expected + "got " + mode_description(st) + " (" + q + ") after " +
                                         field_of(first) + " in " + mode_description(s.styles[first]) + " (" +
                                         quantity + ")");
    }
  }
}

constexpr std::initializer_list<const char*> kStyleFields = {"name", "visible", "mode", "color", "opacity", "tf",
                                                             "iso", "xray_scale", "lmip_threshold", "contour",
                                                             "modulate"};

}  // namespace

LocalMode parse_local_mode(const std::string& s) {
  if (s == "dvr") return LocalMode::Dvr;
  if (s == "mip") return LocalMode::Mip;
  if (s == "surface") return LocalMode::Surface;
  if (s == "xray") return LocalMode::Xray;
  if (s == "contour") return LocalMode::Contour;
  if (s == "lmip") return LocalMode::Lmip;
  throw InputError("unknown local mode \"" + s + "\", expected dvr|mip|surface|xray|contour|lmip");
}

const char* to_string(LocalMode m) {
  switch (m) {
    case LocalMode::Dvr: return "dvr";
    case LocalMode::Mip: return "mip";
    case LocalMode::Surface: return "surface";
    case LocalMode::Xray: return "xray";
    case LocalMode::Contour: return "contour";
    case LocalMode::Lmip: return "lmip";
  }
  return "?";
}

double OpacityModulation::factor(double property) const {
  if (source == Source::None) return 1.0;
  const double ramp = std::clamp((property - range[0]) / (range[1] - range[0]), 0.0, 1.0);
  return invert ? 1.0 - ramp : ramp;
}

bool ClipPlane::applies_to(std::uint16_t label) const {
  return labels.empty() || std::find(labels.begin(), labels.end(), label) != labels.end();
}

int TwoLevelScene::style_of_label(std::uint16_t label) const {
  for (std::size_t i = 0; i < object_count; ++i)
    if (styles[i].label == label) return int(i);
  return -1;
}

bool TwoLevelScene::needs_gradients() const {
  if (!objects_given && default_mode != LocalMode::Mip && default_mode != LocalMode::Xray &&
      default_mode != LocalMode::Lmip)
    return true;
  for (const auto& s : styles) {
    if (!s.visible) continue;
    if (s.mode == LocalMode::Dvr && s.voxel_colours) continue;  // already lit by the caller
    if (s.mode == LocalMode::Dvr || s.mode == LocalMode::Surface || s.mode == LocalMode::Contour) return true;
    if (s.modulation.source == OpacityModulation::Source::GradientMagnitude) return true;
  }
  return false;
}

std::vector<std::uint16_t> TwoLevelScene::distance_targets() const {
  std::vector<std::uint16_t> out;
  for (const auto& s : styles)
    if (s.visible && s.modulation.source == OpacityModulation::Source::Distance &&
        std::find(out.begin(), out.end(), s.modulation.to_label) == out.end())
      out.push_back(s.modulation.to_label);
  return out;
}

TwoLevelScene parse_twolevel_scene(const Scene& scene, LocalMode default_mode) {
  const JsonFields f = scene.fields();
  f.warn_unknown({"technique", "dataset", "labels", "camera", "image", "budget", "objects", "global", "step",
                  "gradient", "light", "xray_scale", "contour", "clip_planes", "description",
                  "shearwarp"});  // "shearwarp": options of the shear-warp variants (accelerated/twolevel)
  if (scene.camera.projection == Projection::Orthographic && scene.camera.distance > 0 && scene.camera.distance < 1)
    f.child("camera").fail("distance", "an orthographic camera inside the volume sees nothing in front of it: "
                                       "expected a distance >= 1 (bounding radii) or 0 (automatic)");
  TwoLevelScene s;
  s.default_mode = default_mode;
  s.global = f.choice("global", {"dvr", "mip"}, "dvr") == "mip" ? GlobalMode::Mip : GlobalMode::Dvr;
  s.step_voxels = f.number("step", 0.25);
  if (!(s.step_voxels > 0)) f.fail("step", "expected a sampling step > 0 (voxels)");
  if (s.step_voxels > 8) f.fail("step", "expected a sampling step of at most 8 voxels");
  if (f.has("xray_scale")) {
    s.xray_scale = f.number("xray_scale");
    if (!(*s.xray_scale > 0)) f.fail("xray_scale", "expected a scale > 0");
  }
  if (f.has("light")) {
    const JsonFields l = f.child("light");
    l.warn_unknown({"ambient", "diffuse", "specular", "shininess"});
    s.material.ambient = l.number("ambient", s.material.ambient, 0.0);
    s.material.diffuse = l.number("diffuse", s.material.diffuse, 0.0);
    s.material.specular = l.number("specular", s.material.specular, 0.0);
    s.material.shininess = l.number("shininess", s.material.shininess, 1.0);
  }
  ContourStyle contour_defaults;
  if (f.has("contour")) contour_defaults = parse_contour(f.child("contour"), contour_defaults);

  if (f.has("objects")) {
    s.objects_given = true;
    const auto objects = f.array("objects");
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const JsonFields& o = objects[i];
      o.warn_unknown({"label", "name", "visible", "mode", "color", "opacity", "tf", "iso", "xray_scale",
                      "lmip_threshold", "contour", "modulate"});  // kStyleFields and "label"
      ObjectStyle base;
      base.label = std::uint16_t(o.integer("label", std::nullopt, 0, 65535));
      base.name = "label " + std::to_string(base.label);
      base.mode = default_mode;
      base.colour = palette_colour(i);
      base.contour = contour_defaults;
      for (const auto& earlier : s.styles)
        if (earlier.label == base.label) o.fail("label", "label " + std::to_string(base.label) + " has two objects");
      s.styles.push_back(parse_style(o, base));
    }
  } else {
    // Objects come from the labels present (resolve_defaults); keep the contour defaults.
    ObjectStyle proto;
    proto.mode = default_mode;
    proto.contour = contour_defaults;
    s.styles.push_back(proto);  // placeholder, replaced in resolve_defaults
  }
  s.object_count = s.styles.size();

  if (f.has("clip_planes")) {
    const auto planes = f.array("clip_planes");
    for (const JsonFields& p : planes) {
      p.warn_unknown({"point", "normal", "objects", "clipped"});
      ClipPlane plane;
      plane.normal = unit_vector3(p, "normal");
      if (p.has("point")) plane.point = vector3(p, "point");
      else plane.point = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());  // centre, set below
      if (p.has("objects")) {
        for (double l : p.numbers("objects", 0)) {
          if (l < 0 || l > 65535 || l != std::floor(l)) p.fail("objects", "expected labels (integers in [0, 65535])");
          plane.labels.push_back(std::uint16_t(l));
        }
      }
      plane.clipped_style.assign(s.object_count, -1);
      const bool shown = p.has("clipped") && !p.json().at("clipped").is_string();
      if (p.has("clipped") && !shown && p.string("clipped") != "drop")
        p.fail("clipped", "expected \"drop\" or an object style {\"mode\": ..., ...} for the clipped part");
      if (shown && !s.objects_given) p.fail("clipped", "a clipped part in another style needs \"objects\" in the scene");
      if (shown) {
        const JsonFields c = p.child("clipped");
        c.warn_unknown(kStyleFields);
        if (c.has("label")) c.fail("label", "the clipped part keeps its object's label");
        for (std::size_t i = 0; i < s.object_count; ++i) {
          if (!plane.applies_to(s.styles[i].label)) continue;
          ObjectStyle part = parse_style(c, s.styles[i]);
          part.name = s.styles[i].name + " (clipped)";
          part.clipped_from = int(i);
          plane.clipped_style[i] = int(s.styles.size());
          s.styles.push_back(std::move(part));
        }
      }
      s.clip_planes.push_back(std::move(plane));
    }
  }

  bool any_contour = !s.objects_given && default_mode == LocalMode::Contour;
  for (const auto& st : s.styles) any_contour = any_contour || st.mode == LocalMode::Contour;
  const std::string estimator = f.string("gradient", any_contour ? "regression" : "central");
  s.gradient = parse_gradient_estimator(estimator, scene.file.string() + ": gradient");
  check_global_mip(s, f);
  return s;
}

LabelVolume scene_labels(const Scene& scene, const Volume& volume) {
  const std::string where = scene.file.string() + ": labels";
  LabelVolume labels;
  if (!scene.labels) {
    labels.name = "(one object)";
    labels.grid = volume.grid;
    labels.labels.assign(volume.grid.voxel_count(), 1);
    return labels;
  }
  if (!scene.labels->thresholds.empty()) return threshold_labels(volume, scene.labels->thresholds);
  const auto data = load_dataset_cached(*scene.labels->source);
  if (const LabelVolume* l = data->label_volume()) labels = *l;
  else if (const Volume* v = data->volume()) labels = to_labels(*v, where);
  else fail_input(where, "expected a label volume, got a " + std::string(data->kind()));
  if (!labels.grid.same_shape(volume.grid))
    fail_input(where, "label volume is " + std::to_string(labels.grid.dims[0]) + "x" +
                          std::to_string(labels.grid.dims[1]) + "x" + std::to_string(labels.grid.dims[2]) +
                          " but the data is " + std::to_string(volume.grid.dims[0]) + "x" +
                          std::to_string(volume.grid.dims[1]) + "x" + std::to_string(volume.grid.dims[2]));
  labels.grid = volume.grid;  // same voxels; the data's spacing and origin are the ones rendered
  return labels;
}

const std::array<double, 2>* DataSummary::range_of_label(std::uint16_t label) const {
  for (const auto& [l, r] : label_ranges)
    if (l == label) return &r;
  return nullptr;
}

DataSummary summarize(const Volume& volume, const LabelVolume& labels, double max_gradient) {
  DataSummary d;
  d.range = {volume.range[0], volume.range[1]};
  if (d.range[0] == d.range[1] && !volume.values.empty()) {  // range not set by the reader
    const auto [lo, hi] = std::minmax_element(volume.values.begin(), volume.values.end());
    d.range = {*lo, *hi};
  }
  std::vector<std::array<double, 2>> per(65536, {INFINITY, -INFINITY});
  for (std::size_t i = 0; i < labels.labels.size(); ++i) {
    auto& r = per[labels.labels[i]];
    const double v = volume.values[i];
    r[0] = std::min(r[0], v);
    r[1] = std::max(r[1], v);
  }
  for (std::size_t l = 0; l < per.size(); ++l)
    if (per[l][0] <= per[l][1]) d.label_ranges.push_back({std::uint16_t(l), per[l]});
  d.max_gradient = max_gradient > 0 ? max_gradient : 1.0;
  d.bounding_radius = std::max(volume.grid.bounding_radius(), 1e-12);
  for (int a = 0; a < 3; ++a) d.index_centre[a] = 0.5 * (volume.grid.dims[a] - 1);
  return d;
}

void resolve_defaults(TwoLevelScene& s, const DataSummary& data, const std::string& file) {
  if (!s.objects_given) {
    const ObjectStyle proto = s.styles.front();
    s.styles.clear();
    for (const auto& [label, range] : data.label_ranges) {
      if (label == 0) continue;  // background (or "no threshold range") is not an object
      ObjectStyle o = proto;
      o.label = label;
      o.name = "label " + std::to_string(label);
      o.colour = palette_colour(s.styles.size());
      s.styles.push_back(o);
    }
    s.object_count = s.styles.size();
    for (auto& p : s.clip_planes) p.clipped_style.assign(s.object_count, -1);
  }
  for (auto& p : s.clip_planes)
    if (p.point.hasNaN()) p.point = data.index_centre;
  const double span = std::max(data.range[1] - data.range[0], 1e-12);
  for (std::size_t i = 0; i < s.styles.size(); ++i) {
    ObjectStyle& o = s.styles[i];
    const std::array<double, 2>* r = data.range_of_label(o.label);
    if (!r) {
      if (o.clipped_from < 0)
        std::cerr << "fcv: warning: " << file << ": objects[" << i << "].label: label " << o.label
                  << " does not occur in the label volume; the object is not drawn\n";
      r = &data.range;
    }
    const double lo = (*r)[0], hi = (*r)[1];
    if (!o.tf) {
      const Eigen::Vector3f c = o.colour.cast<float>();
      if (o.mode == LocalMode::Dvr)  // the object's own values, semi-transparent
        o.tf = TransferFunction({{lo, c, 0.0f}, {std::max(hi, lo + 1e-9 * span), c, 0.5f}});
      else  // MIP and LMIP: intensity is the value's place in the data's range
        o.tf = TransferFunction({{data.range[0], c, 0.0f}, {data.range[0] + span, c, 1.0f}});
    }
    if (!o.iso) o.iso = 0.5 * (lo + hi);
    if (!o.lmip_threshold) o.lmip_threshold = 0.5 * (lo + hi);
    if (!o.xray_scale)
      o.xray_scale = s.xray_scale ? *s.xray_scale
                                  : 1.0 / (std::max(std::abs(data.range[0]), std::abs(data.range[1])) *
                                               data.bounding_radius + 1e-300);
    if (o.contour.relative) {
      o.contour.surfaceness = {o.contour.surfaceness[0] * data.max_gradient,
                               o.contour.surfaceness[1] * data.max_gradient};
      o.contour.relative = false;
    }
    if (o.modulation.source == OpacityModulation::Source::GradientMagnitude && o.modulation.relative) {
      o.modulation.range = {o.modulation.range[0] * data.max_gradient, o.modulation.range[1] * data.max_gradient};
      o.modulation.relative = false;
    }
  }
}

}  // namespace fcv
