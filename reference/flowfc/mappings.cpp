// The flow mappings (mappings.h; thesis §4.4.1-4.4.2, §4.5): the gradient window and colour,
// the surfaces of triplets and quintuplets, the scene's "mappings" parsed and checked, the
// gradient of a grid array, iso voxels, and their mixing into the isosurface mode's arrays.
#include "reference/flowfc/mappings.h"

#include "core/error.h"
#include "core/json_fields.h"
#include "core/parallel.h"
#include "reference/flowfc/flowfc_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace fcv::flowfc {

namespace mappings_detail {

std::string str(double x) {
  std::string s = std::to_string(x);
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

void check_opacity(double a, const std::string& where) {
  if (!(a >= 0.0 && a <= 1.0)) fail_input(where, "expected an opacity in [0, 1], got " + str(a));
}

// An opacity field of a mapping: a number in [0, 1].
double opacity(const JsonFields& m, const std::string& key, double fallback) {
  const double a = m.number(key, fallback);
  if (!(a >= 0.0 && a <= 1.0)) m.fail(key, "expected an opacity in [0, 1], got " + str(a));
  return a;
}

Eigen::Vector3d colour_of(const JsonFields& m, const std::string& key) {
  const std::vector<double> c = m.numbers(key, 3);
  for (double x : c)
    if (x < 0 || x > 1) m.fail(key, "expected [r, g, b] in [0, 1], got a component " + str(x));
  return {c[0], c[1], c[2]};
}

// A one-component grid array the iso and stack mappings may read: "doi", "doi:BRUSH", or a
// scalar "lookup" attribute.
void check_attribute(const JsonFields& m, const std::string& name, const FlowScene& flow) {
  if (name == "doi") return;
  if (name.rfind("doi:", 0) == 0) {
    if (!flow.brushes || flow.brushes->find(name.substr(4)) < 0)
      m.fail("attribute", "the scene's brushes have no brush named '" + name.substr(4) + "'");
    return;
  }
  for (const CellArray& a : flow.lookup_cells)
    if (a.name == name) {
      if (a.components != 1) m.fail("attribute", "'" + name + "' has " + std::to_string(a.components) + " components, expected a scalar");
      return;
    }
  std::string known = "\"doi\"";
  for (const CellArray& a : flow.lookup_cells)
    if (a.components == 1) known += ", \"" + a.name + "\"";
  m.fail("attribute", "unknown attribute '" + name + "' (not in the scene's \"lookup\"; known: " + known + ")");
}

GradientOpacity parse_gradient(const JsonFields& m) {
  const JsonFields g = m.child("gradient");
  g.warn_unknown({"g_min", "g_max", "alpha_min", "alpha_max"});
  GradientOpacity w;
  w.g_min = g.number("g_min", 0.0, 0.0);
  w.g_max = g.number("g_max");
  if (!(w.g_max > w.g_min)) g.fail("g_max", "expected g_max > g_min = " + str(w.g_min) + ", got " + str(w.g_max));
  w.alpha_min = opacity(g, "alpha_min", 0.0);
  w.alpha_max = opacity(g, "alpha_max", 1.0);
  return w;
}

MappingSpec parse_one(const JsonFields& m, const FlowScene& flow) {
  MappingSpec s;
  s.field = m.file() + ": " + m.path();
  const std::string type = m.choice("type", {"iso", "triplet", "quintuplet", "doi-volume", "streamlines"});
  if (type == "iso") {
    m.warn_unknown({"type", "attribute", "value", "alpha", "gradient", "colour"});
    s.type = MappingType::Iso;
    s.attribute = m.string("attribute");
    check_attribute(m, s.attribute, flow);
    s.value = m.number("value");
    s.alpha = opacity(m, "alpha", 1.0);
    if (m.has("gradient")) s.gradient = parse_gradient(m);
    if (m.has("colour") && m.json().at("colour").is_string()) {
      if (m.string("colour") != "gradient") m.fail("colour", "expected \"gradient\" or [r, g, b], got \"" + m.string("colour") + "\"");
      if (!s.gradient) m.fail("colour", "\"gradient\" colours need the mapping's \"gradient\" window (g_min, g_max)");
      s.colour_by_gradient = true;
    } else if (m.has("colour")) {
      s.colour = colour_of(m, "colour");
    }
  } else if (type == "triplet" || type == "quintuplet") {
    m.warn_unknown({"type", "attribute", "mode", "spacing", "reference", "difference", "alpha_reference", "alpha_difference"});
    s.type = type == "triplet" ? MappingType::Triplet : MappingType::Quintuplet;
    s.attribute = m.string("attribute");
    check_attribute(m, s.attribute, flow);
    s.stack_mode = m.choice("mode", {"reference-inside", "intermediate-reference"}, "reference-inside") == "reference-inside"
                       ? StackMode::ReferenceInside
                       : StackMode::IntermediateReference;
    s.spacing = m.choice("spacing", {"equidistant", "proportional"}, "equidistant") == "equidistant" ? StackSpacing::Equidistant
                                                                                                    : StackSpacing::Proportional;
    if (s.spacing == StackSpacing::Proportional && s.stack_mode == StackMode::ReferenceInside)
      m.fail("spacing", "proportional spacing is for the intermediate-reference mode (thesis §4.4.1)");
    s.reference = m.number("reference");
    s.difference = m.number("difference");
    if (!(s.difference > 0)) m.fail("difference", "expected a number > 0, got " + str(s.difference));
    const int per_side = s.type == MappingType::Triplet ? 1 : 2;
    if (s.spacing == StackSpacing::Proportional && s.difference * per_side > 1.0)
      m.fail("difference", "expected a fraction in (0, " + str(1.0 / per_side) + "] for proportional spacing, got " + str(s.difference));
    s.alpha_reference = opacity(m, "alpha_reference", 0.6);
    s.alpha_difference = m.number("alpha_difference", s.alpha_reference / (s.type == MappingType::Triplet ? 3.0 : 5.0));
    // Every surface's opacity α_ref − k α_diff must be an opacity (stack_surfaces checks again).
    const int steps = s.stack_mode == StackMode::ReferenceInside ? (s.type == MappingType::Triplet ? 2 : 4) : per_side;
    for (int k = 0; k <= steps; ++k) {
      const double a = s.alpha_reference - k * s.alpha_difference;
      if (!(a >= 0 && a <= 1))
        m.fail("alpha_difference", "gives surface opacity alpha_reference - " + std::to_string(k) + " * alpha_difference = " + str(a) +
                                       ", outside [0, 1]");
    }
  } else if (type == "doi-volume") {
    m.warn_unknown({"type", "doi", "hue", "max_opacity"});
    s.type = MappingType::DoiVolume;
    if (m.has("doi")) {
      s.doi_brush = m.string("doi");
      if (!flow.brushes || flow.brushes->find(s.doi_brush) < 0)
        m.fail("doi", "the scene's brushes have no brush named '" + s.doi_brush + "'");
    }
    s.hue = m.number("hue", 0.0);
    s.max_opacity = opacity(m, "max_opacity", 1.0);
  } else {
    m.warn_unknown({"type", "colour"});
    s.type = MappingType::Streamlines;
    if (m.has("colour")) s.colour = colour_of(m, "colour");
  }
  return s;
}

}  // namespace mappings_detail

using namespace mappings_detail;

// ---- Gradient window and colour ----

Eigen::Vector3d hue_colour(double hue_deg) {
  double h = std::fmod(hue_deg, 360.0);
  if (h < 0) h += 360.0;
  const double x = h / 60.0;
  const int sector = std::min(5, int(x));
  const double f = x - sector;
  switch (sector) {
    case 0: return {1, f, 0};
    case 1: return {1 - f, 1, 0};
    case 2: return {0, 1, f};
    case 3: return {0, 1 - f, 1};
    case 4: return {f, 0, 1};
    default: return {1, 0, 1 - f};
  }
}


double gradient_window(double gradient_magnitude, double g_min, double g_max) {
  if (!(gradient_magnitude == gradient_magnitude)) return 0.0;  // NaN: outside the mesh
  return std::clamp((gradient_magnitude - g_min) / (g_max - g_min), 0.0, 1.0);
}

double gradient_opacity(double gradient_magnitude, const GradientOpacity& g) {
  return g.alpha_min + (g.alpha_max - g.alpha_min) * gradient_window(gradient_magnitude, g.g_min, g.g_max);
}

Eigen::Vector3d gradient_colour(double gradient_magnitude, double g_min, double g_max) {
  const double t = gradient_window(gradient_magnitude, g_min, g_max);
  return t < 0.5 ? Eigen::Vector3d(2 * t, 1, 0) : Eigen::Vector3d(1, 2 * (1 - t), 0);
}

// ---- Stacks ----

std::vector<StackedSurface> stack_surfaces(int count, StackMode mode, StackSpacing spacing, double v_ref, double v_diff,
                                           double alpha_ref, double alpha_diff, double v_min, double v_max,
                                           const std::string& where) {
  if (count != 3 && count != 5) fail_input(where, "a stack has 3 or 5 surfaces, got " + std::to_string(count));
  std::vector<StackedSurface> out;
  out.push_back({v_ref, alpha_ref, Eigen::Vector3d(1, 0, 0), 0});
  if (mode == StackMode::ReferenceInside) {
    // v_ref − k v_diff, the reference innermost; hues red → green → blue over the stack.
    for (int k = 1; k < count; ++k)
      out.push_back({v_ref - k * v_diff, alpha_ref - k * alpha_diff, hue_colour(240.0 * k / (count - 1)), -k});
  } else {
    const int m = (count - 1) / 2;
    for (int k = 1; k <= m; ++k) {
      const double inner = spacing == StackSpacing::Equidistant ? v_ref + k * v_diff : v_ref + k * v_diff * (v_max - v_ref);
      const double outer = spacing == StackSpacing::Equidistant ? v_ref - k * v_diff : v_ref - k * v_diff * (v_ref - v_min);
      const double a = alpha_ref - k * alpha_diff;
      out.push_back({inner, a, hue_colour(120.0 * k / m), k});
      out.push_back({outer, a, hue_colour(360.0 - 120.0 * k / m), -k});
    }
  }
  for (const StackedSurface& s : out) check_opacity(s.alpha, where);
  return out;
}

// ---- Parsing ----

std::vector<MappingSpec> parse_mappings(const JsonFields& scene, const FlowScene& flow) {
  std::vector<MappingSpec> out;
  int streamlines = 0;
  if (scene.has("mappings"))
    for (const JsonFields& m : scene.array("mappings")) {
      out.push_back(parse_one(m, flow));
      if (out.back().type == MappingType::Streamlines && ++streamlines > 1)
        m.fail("type", "one \"streamlines\" mapping at most (the lines of the scene's \"streamlines\" field)");
    }
  // What the mode draws: "render" at least one mapping, "isosurface" an iso or a stack.
  const auto is_surface = [](const MappingSpec& m) {
    return m.type == MappingType::Iso || m.type == MappingType::Triplet || m.type == MappingType::Quintuplet;
  };
  if (flow.mode == "render" && out.empty()) fail_input(flow.file + ": mappings", "the render mode needs at least one mapping");
  if (flow.mode == "isosurface" && std::none_of(out.begin(), out.end(), is_surface))
    fail_input(flow.file + ": mappings", "the isosurface mode needs an \"iso\", \"triplet\" or \"quintuplet\" mapping");
  return out;
}

std::string doi_array_name(const MappingSpec& m) { return m.doi_brush.empty() ? "doi" : "doi:" + m.doi_brush; }

// ---- Grid arrays ----

std::pair<double, double> array_range(const GridArray& a) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (float v : a.values)
    if (std::isfinite(v)) {
      lo = std::min(lo, double(v));
      hi = std::max(hi, double(v));
    }
  return lo <= hi ? std::make_pair(lo, hi) : std::make_pair(0.0, 0.0);
}

Eigen::Vector3d gradient_at(const VoxelGrid& grid, const GridArray& a, int i, int j, int k) {
  const auto& d = grid.dims;
  const float f = a.values[grid.index(i, j, k)];
  if (std::isnan(f)) return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Vector3d g;
  const int p[3] = {i, j, k};
  for (int axis = 0; axis < 3; ++axis) {
    // The neighbours along the axis, where they are in the grid and finite.
    int lo[3] = {i, j, k}, hi[3] = {i, j, k};
    --lo[axis];
    ++hi[axis];
    const double f_lo = p[axis] > 0 ? double(a.values[grid.index(lo[0], lo[1], lo[2])]) : std::nan("");
    const double f_hi = p[axis] + 1 < d[axis] ? double(a.values[grid.index(hi[0], hi[1], hi[2])]) : std::nan("");
    const double h = grid.spacing[std::size_t(axis)];
    const bool has_lo = !std::isnan(f_lo), has_hi = !std::isnan(f_hi);
    g[axis] = has_lo && has_hi ? (f_hi - f_lo) / (2 * h) : has_hi ? (f_hi - double(f)) / h : has_lo ? (double(f) - f_lo) / h : 0.0;
  }
  return g;
}

GridArray grid_gradient(const VoxelGrid& grid, const GridArray& a, int threads) {
  GridArray g;
  g.name = a.name + ":gradient";
  g.components = 3;
  g.values.resize(grid.voxels() * 3);
  const auto& d = grid.dims;
  parallel_for(0, std::size_t(d[2]), threads, [&](std::size_t kz) {
    const int k = int(kz);
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i) {
        const std::size_t v = grid.index(i, j, k);
        const Eigen::Vector3d gv = gradient_at(grid, a, i, j, k);
        for (int c = 0; c < 3; ++c) g.values[v * 3 + std::size_t(c)] = float(gv[c]);
      }
  });
  return g;
}

// ---- Iso voxels ----

std::vector<IsoSurface> iso_surfaces(const std::vector<MappingSpec>& mappings, const VoxelGrid& grid) {
  std::vector<IsoSurface> out;
  for (std::size_t i = 0; i < mappings.size(); ++i) {
    const MappingSpec& m = mappings[i];
    if (m.type == MappingType::Iso) {
      IsoSurface s;
      s.mapping = int(i);
      s.attribute = m.attribute;
      s.surface = {m.value, m.alpha, m.colour, 0};
      s.gradient = m.gradient;
      s.colour_by_gradient = m.colour_by_gradient;
      out.push_back(s);
    } else if (m.type == MappingType::Triplet || m.type == MappingType::Quintuplet) {
      double lo = 0, hi = 0;
      if (m.spacing == StackSpacing::Proportional) {
        const GridArray* a = grid.find(m.attribute);
        if (!a) fail_input(m.field + ".attribute", "the grid has no array '" + m.attribute + "'");
        std::tie(lo, hi) = array_range(*a);
      }
      for (const StackedSurface& st :
           stack_surfaces(m.type == MappingType::Triplet ? 3 : 5, m.stack_mode, m.spacing, m.reference, m.difference,
                          m.alpha_reference, m.alpha_difference, lo, hi, m.field)) {
        IsoSurface s;
        s.mapping = int(i);
        s.attribute = m.attribute;
        s.surface = st;
        out.push_back(s);
      }
    }
  }
  return out;
}

std::vector<std::size_t> iso_voxel_indices(const VoxelGrid& grid, const GridArray& values, double iso_value, int threads) {
  const auto& d = grid.dims;
  std::vector<std::vector<std::size_t>> per_slab(std::size_t(std::max(d[2], 0)));
  parallel_for(0, per_slab.size(), threads, [&](std::size_t kz) {
    const int k = int(kz);
    auto below = [&](int i, int j, int kk) {  // a neighbour in the grid, finite, on the low side
      if (i < 0 || j < 0 || kk < 0 || i >= d[0] || j >= d[1] || kk >= d[2]) return false;
      const float f = values.values[grid.index(i, j, kk)];
      return !std::isnan(f) && double(f) < iso_value;
    };
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i) {
        const std::size_t v = grid.index(i, j, k);
        const float f = values.values[v];
        if (std::isnan(f) || double(f) < iso_value) continue;
        if (below(i - 1, j, k) || below(i + 1, j, k) || below(i, j - 1, k) || below(i, j + 1, k) || below(i, j, k - 1) ||
            below(i, j, k + 1))
          per_slab[kz].push_back(v);
      }
  });
  std::vector<std::size_t> out;
  for (const auto& s : per_slab) out.insert(out.end(), s.begin(), s.end());
  return out;
}

Eigen::Vector3d voxel_gradient(const VoxelGrid& grid, const GridArray& a, std::size_t v) {
  const std::size_t nx = std::size_t(grid.dims[0]), ny = std::size_t(grid.dims[1]);
  return gradient_at(grid, a, int(v % nx), int(v / nx % ny), int(v / (nx * ny)));
}

IsoVoxels iso_voxels(const VoxelGrid& grid, const GridArray& values, const GridArray* gradient, const IsoSurface& surface,
                     int threads) {
  IsoVoxels out;
  out.voxel = iso_voxel_indices(grid, values, surface.surface.value, threads);
  const bool needs_gradient = surface.gradient.has_value() || surface.colour_by_gradient;
  out.alpha.resize(out.voxel.size());
  out.colour.resize(out.voxel.size());
  parallel_for(0, out.voxel.size(), threads, [&](std::size_t n) {
    const std::size_t v = out.voxel[n];
    double magnitude = 0;
    if (needs_gradient)
      magnitude = gradient ? Eigen::Vector3d(gradient->values[v * 3], gradient->values[v * 3 + 1], gradient->values[v * 3 + 2]).norm()
                           : voxel_gradient(grid, values, v).norm();
    out.alpha[n] = float(iso_voxel_alpha(surface, magnitude));
    out.colour[n] = (surface.colour_by_gradient ? gradient_colour(magnitude, surface.gradient->g_min, surface.gradient->g_max)
                                                : surface.surface.colour)
                        .cast<float>();
  });
  return out;
}

void mix_iso_voxel(MixedVoxel& into, float alpha, const Eigen::Vector3f& colour) {
  const float w = into.weight + alpha;
  if (w > 0)
    into.colour = (into.colour * into.weight + colour * alpha) / w;
  else if (into.surfaces == 0)
    into.colour = colour;  // every α so far 0: the first colour
  into.weight = w;
  into.alpha = 1.0f - (1.0f - into.alpha) * (1.0f - alpha);
  ++into.surfaces;
}

std::vector<double> brush_doi_per_cell(const FlowScene& flow, const std::string& brush, bool reference, int threads) {
  if (brush.empty()) return reference ? doi_per_cell_reference(flow) : doi_per_cell_blocked(flow, threads);
  const int node = flow.brushes ? flow.brushes->find(brush) : -1;
  if (node < 0) fail_input(flow.file + ": mappings", "the scene's brushes have no brush named '" + brush + "'");
  if (!reference) return brush_doi(*flow.brushes, *flow.cells, flow.view, threads, node);
  std::vector<double> doi(flow.cells->rows());
  for (std::size_t r = 0; r < doi.size(); ++r) doi[r] = brush_doi_of_row(*flow.brushes, node, *flow.cells, flow.view, r);
  return doi;
}

std::vector<std::string> mapping_arrays(const std::vector<MappingSpec>& mappings) {
  std::vector<std::string> out;
  auto add = [&](const std::string& name) {
    if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
  };
  for (const MappingSpec& m : mappings) {
    if (m.type == MappingType::DoiVolume) add(doi_array_name(m));
    if (m.type == MappingType::Iso || m.type == MappingType::Triplet || m.type == MappingType::Quintuplet) add(m.attribute);
  }
  return out;
}

void lookup_mapping_arrays(const FlowScene& flow, const std::vector<std::string>& names, bool reference_doi, VoxelGrid& grid,
                           int threads) {
  const std::size_t cells = flow.mesh->cell_count();
  for (const std::string& name : names) {
    if (grid.find(name)) continue;
    if (name == "doi" || name.rfind("doi:", 0) == 0) {
      lookup_arrays({}, cells, brush_doi_per_cell(flow, name == "doi" ? "" : name.substr(4), reference_doi, threads), grid, threads,
                    flow.file);
      grid.arrays.back().name = name;
      continue;
    }
    const auto it = std::find_if(flow.lookup_cells.begin(), flow.lookup_cells.end(), [&](const CellArray& a) { return a.name == name; });
    if (it == flow.lookup_cells.end()) fail_input(flow.file + ": mappings", "no looked-up attribute '" + name + "'");
    lookup_arrays({*it}, cells, {}, grid, threads, flow.file);
  }
}

void add_isosurface_arrays(VoxelGrid& grid, const std::vector<MappingSpec>& mappings, int threads) {
  const std::vector<IsoSurface> surfaces = iso_surfaces(mappings, grid);
  GridArray alpha{"iso_alpha", 1, {}}, index{"iso_surface", 1, {}};
  alpha.values.assign(grid.voxels(), 0.0f);
  index.values.assign(grid.voxels(), -1.0f);
  std::vector<MixedVoxel> mixed(grid.voxels());
  for (std::size_t s = 0; s < surfaces.size(); ++s) {
    const IsoSurface& surface = surfaces[s];
    const GridArray* values = grid.find(surface.attribute);
    if (!values) fail_input(mappings[std::size_t(surface.mapping)].field + ".attribute", "the grid has no array '" + surface.attribute + "'");
    const IsoVoxels iv = iso_voxels(grid, *values, nullptr, surface, threads);
    for (std::size_t n = 0; n < iv.voxel.size(); ++n) {  // surfaces in order: the mix is deterministic
      const std::size_t v = iv.voxel[n];
      mix_iso_voxel(mixed[v], iv.alpha[n], iv.colour[n]);
      if (index.values[v] < 0) index.values[v] = float(s);
    }
  }
  for (std::size_t v = 0; v < mixed.size(); ++v) alpha.values[v] = mixed[v].alpha;
  grid.arrays.push_back(std::move(alpha));
  grid.arrays.push_back(std::move(index));
}

void isosurface_mode_arrays(const FlowScene& flow, const std::vector<MappingSpec>& mappings, bool reference_doi, VoxelGrid& grid,
                       int threads, std::map<std::string, double>& counters) {
  lookup_mapping_arrays(flow, mapping_arrays(mappings), reference_doi, grid, threads);
  counters["surfaces"] = double(iso_surfaces(mappings, grid).size());
  add_isosurface_arrays(grid, mappings, threads);
  std::vector<GridArray> kept;
  for (auto& a : grid.arrays)
    if (a.name == "iso_alpha" || a.name == "iso_surface") kept.push_back(std::move(a));
  grid.arrays = std::move(kept);
  double iso = 0;
  for (float s : grid.find("iso_surface")->values) iso += s >= 0;
  counters["voxels"] = double(grid.voxels());
  counters["iso_voxels"] = iso;
}

// Conformance: the procedural flow (jittered tetrahedra, rotation) at a grid of 24, the brushes
// "warm" (the scene's DOI) and "fast". isosurface: a gradient-window iso of the (linear)
// temperature and DOI triplets, one on a named brush with proportional spacing; a variant that
// finds the reference's cells and DOI has the same iso voxels (the table on tetrahedra: bit for
// bit), so the budget is tight; a blank grid misses every iso voxel (array_max_abs 1). render:
// two DOI volumes, the iso and streamlines; the budget is PSNR against the reference ray caster
// (measured 29.9 dB for table-shearwarp: its own line placement, 4x4x4 coverage and
// nearest-voxel projection; a blank image is 13.2 dB).
std::vector<ConformanceCase> mapping_conformance_cases() {
  using nlohmann::json;
  const json brushes = {{"brushes", json::array({{{"name", "warm"}, {"type", "range"}, {"axis", "temperature"}, {"range", {312, 318}}, {"smooth", 30}},
                                                 {{"name", "fast"}, {"type", "range"}, {"axis", "|velocity|"}, {"range", {0.4, 0.8}}, {"smooth", 30}}})},
                        {"doi", "warm"}};
  const json temperature_iso = {{"type", "iso"},
                                {"attribute", "temperature"},
                                {"value", 313.3},
                                {"gradient", {{"g_min", 0}, {"g_max", 20}, {"alpha_min", 0.1}, {"alpha_max", 0.9}}},
                                {"colour", "gradient"}};
  json iso = {{"technique", "flowfc"},
              {"mode", "isosurface"},
              {"dataset", "flow:cells=3000,field=rotation,jitter=0.3,seed=3"},
              {"grid", 24},
              {"lookup", {"velocity", "temperature"}},
              {"brushes", brushes},
              {"mappings", json::array({temperature_iso,
                                        {{"type", "triplet"}, {"attribute", "doi"}, {"reference", 0.99}, {"difference", 0.25},
                                         {"alpha_reference", 0.6}, {"alpha_difference", 0.2}},
                                        {{"type", "triplet"}, {"attribute", "doi:fast"}, {"mode", "intermediate-reference"},
                                         {"spacing", "proportional"}, {"reference", 0.5}, {"difference", 0.5}}})}};
  json render = iso;
  render["mode"] = "render";
  render["image"] = {64, 48};
  render["camera"] = {{"azimuth", 30}, {"elevation", 25}};
  render["streamlines"] = {{"separation", 0.35}, {"max_lines", 5}, {"width", 1.0}};
  render["mappings"] = json::array({{{"type", "doi-volume"}, {"doi", "warm"}, {"hue", 0}, {"max_opacity", 0.3}},
                                    {{"type", "doi-volume"}, {"doi", "fast"}, {"hue", 220}, {"max_opacity", 0.3}},
                                    temperature_iso,
                                    {{"type", "streamlines"}, {"colour", {1, 0.9, 0.2}}}});
  return {
      {"flow-isosurface", iso, {{"cell_mismatch_fraction_max", 0.001}, {"array_max_abs_max", 1e-6}}, {}, {}},
      {"flow-render", render, {{"psnr_db_min", 25}}, {}, {}},
  };
}

std::vector<std::string> mapping_report_counters() {
  return {"loop_ms",    "doi_ms",     "lookup_ms",     "streamlines_ms", "raster_ms", "classify_ms", "frame_ms",
          "iso_voxels", "volume_voxels", "line_voxels", "surfaces",       "lines",     "samples",     "stored_voxels"};
}

}  // namespace fcv::flowfc
