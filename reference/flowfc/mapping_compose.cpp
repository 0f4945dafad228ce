// The composition of the flow mappings into voxel objects (mapping_compose.h; thesis §4.5): the
// DOI volumes' labels and opacities written densely, then the iso and line voxels (sparse, sorted
// by voxel) merged over them by the overlap rules, then the remaining volume voxels lit.
#include "reference/flowfc/mapping_compose.h"

#include "core/error.h"
#include "core/parallel.h"
#include "reference/flowfc/mappings.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fcv::flowfc {

namespace compose_detail {

Eigen::Vector3f clamp01(const Eigen::Vector3d& c) { return c.cwiseMax(0.0).cwiseMin(1.0).cast<float>(); }

// One lit iso contribution to a voxel.
struct IsoEntry {
  std::size_t voxel;
  int surface, mapping;
  float alpha;
  Eigen::Vector3f colour;
};

}  // namespace compose_detail

using namespace compose_detail;

void ComposeCounters::add_to(std::map<std::string, double>& c) const {
  c["volume_voxels"] = double(volume_voxels);
  c["iso_voxels"] = double(iso_voxels);
  c["line_voxels"] = double(line_voxels);
  c["volume_overridden"] = double(volume_overridden);
  c["iso_over_line"] = double(iso_over_line);
  c["line_over_iso"] = double(line_over_iso);
}

RenderModeSettings parse_render_settings(const JsonFields& scene) {
  RenderModeSettings r;
  if (!scene.has("render")) return r;
  const JsonFields f = scene.child("render");
  f.warn_unknown({"ambient", "diffuse", "specular", "shininess", "global"});
  r.material.ambient = f.number("ambient", r.material.ambient, 0.0);
  r.material.diffuse = f.number("diffuse", r.material.diffuse, 0.0);
  r.material.specular = f.number("specular", r.material.specular, 0.0);
  r.material.shininess = f.number("shininess", r.material.shininess, 0.0);
  r.global = f.choice("global", {"dvr", "mip"}, "dvr") == "dvr" ? GlobalMode::Dvr : GlobalMode::Mip;
  return r;
}

std::string mapping_object_name(const MappingSpec& m) {
  std::ostringstream s;
  switch (m.type) {
    case MappingType::Iso: s << "iso " << m.attribute << " = " << m.value; break;
    case MappingType::Triplet: s << "triplet " << m.attribute; break;
    case MappingType::Quintuplet: s << "quintuplet " << m.attribute; break;
    case MappingType::DoiVolume: s << "doi-volume " << (m.doi_brush.empty() ? "doi" : m.doi_brush); break;
    case MappingType::Streamlines: s << "streamlines"; break;
  }
  return s.str();
}

Grid renderer_grid(const VoxelGrid& grid) {
  Grid g;
  g.dims = grid.dims;
  g.spacing = Eigen::Vector3d(grid.spacing[0], grid.spacing[1], grid.spacing[2]);
  g.origin = Eigen::Vector3d(grid.origin[0], grid.origin[1], grid.origin[2]);
  return g;
}

VoxelObjects compose_voxel_objects(const VoxelGrid& grid, const std::vector<MappingSpec>& mappings, const LineVoxels* lines,
                                   const Eigen::Vector3d& view_dir, int threads, ComposeCounters* counters,
                                   const PhongMaterial& material) {
  VoxelObjects out;
  out.grid = renderer_grid(grid);
  const std::size_t voxels = grid.voxels();
  // Zeroed in parallel, slab by slab (Eigen's default constructor leaves rgba uninitialised
  // here), which also spreads the first touch of the memory over the threads.
  out.labels.resize(voxels);
  out.rgba.resize(voxels);
  const std::size_t slab_voxels = std::size_t(grid.dims[0]) * std::size_t(grid.dims[1]);
  parallel_for(0, std::size_t(grid.dims[2]), threads, [&](std::size_t k) {
    std::fill(out.rgba.begin() + std::ptrdiff_t(k * slab_voxels), out.rgba.begin() + std::ptrdiff_t((k + 1) * slab_voxels),
              Eigen::Vector4f::Zero());
  });
  for (std::size_t m = 0; m < mappings.size(); ++m) {
    ObjectStyle style;
    style.name = mapping_object_name(mappings[m]);
    style.label = std::uint16_t(m + 1);
    style.voxel_colours = true;
    out.objects.push_back(style);
  }
  ComposeCounters cnt;
  const auto& d = grid.dims;
  const std::size_t nx = std::size_t(d[0]), ny = std::size_t(d[1]);

  // DOI volumes, densely: the most opaque object per voxel, ties the earlier mapping (its
  // opacity now, its lit colour at the end, for the voxels no iso or line voxel overrides).
  std::vector<const GridArray*> doi_of(mappings.size(), nullptr);
  for (std::size_t m = 0; m < mappings.size(); ++m) {
    if (mappings[m].type != MappingType::DoiVolume) continue;
    const GridArray* doi = doi_of[m] = grid.find(doi_array_name(mappings[m]));
    if (!doi) fail_input(mappings[m].field, "the grid has no array '" + doi_array_name(mappings[m]) + "'");
    const double max_opacity = mappings[m].max_opacity;
    parallel_for(0, std::size_t(d[2]), threads, [&](std::size_t k) {
      for (std::size_t v = k * nx * ny; v < (k + 1) * nx * ny; ++v) {
        const float value = doi->values[v];
        if (!(value > 0)) continue;  // 0, NaN
        const float alpha = float(std::min(1.0, double(value) * max_opacity));
        if (!(alpha > out.rgba[v][3])) continue;
        out.rgba[v][3] = alpha;
        out.labels[v] = std::uint16_t(m + 1);
      }
    });
  }

  // Iso voxels of every surface, lit, in surface order, then sorted by voxel (stable: surface order kept).
  const std::vector<IsoSurface> surfaces = iso_surfaces(mappings, grid);
  std::vector<IsoEntry> iso;
  for (std::size_t s = 0; s < surfaces.size(); ++s) {
    const GridArray* values = grid.find(surfaces[s].attribute);
    if (!values)
      fail_input(mappings[std::size_t(surfaces[s].mapping)].field + ".attribute", "the grid has no array '" + surfaces[s].attribute + "'");
    const IsoVoxels iv = iso_voxels(grid, *values, nullptr, surfaces[s], threads);
    const std::size_t first = iso.size();
    iso.resize(first + iv.voxel.size());
    parallel_for(0, iv.voxel.size(), threads, [&](std::size_t n) {
      iso[first + n] = {iv.voxel[n], int(s), surfaces[s].mapping, iv.alpha[n], Eigen::Vector3f::Zero()};
      if (!(iv.alpha[n] > 0)) return;  // not a voxel of the surface's (the merge passes over it): not lit
      const Eigen::Vector3d normal = normal_from_gradient(voxel_gradient(grid, *values, iv.voxel[n]));
      iso[first + n].colour = clamp01(phong_headlight(iv.colour[n].cast<double>(), normal, view_dir, material));
    });
  }
  std::stable_sort(iso.begin(), iso.end(), [](const IsoEntry& a, const IsoEntry& b) { return a.voxel < b.voxel; });

  // The streamline mapping (at most one: parse_mappings).
  int line_mapping = -1;
  for (std::size_t m = 0; m < mappings.size(); ++m)
    if (mappings[m].type == MappingType::Streamlines) line_mapping = int(m);
  const std::size_t line_count = lines ? lines->size() : 0;
  if (line_count && line_mapping < 0) fail_input("mappings", "streamline voxels without a \"streamlines\" mapping");
  const Eigen::Vector3d headlight = -view_dir;

  // Merge the sorted iso groups and line voxels, voxel by voxel (each voxel written once).
  std::size_t a = 0, b = 0;
  while (a < iso.size() || b < line_count) {
    const std::size_t va = a < iso.size() ? iso[a].voxel : voxels;
    const std::size_t vb = b < line_count ? std::size_t(lines->voxel[b]) : voxels;
    const std::size_t v = std::min(va, vb);
    // The iso side of voxel v.
    MixedVoxel mix;
    int iso_label = -1, latest_iso = -1;
    float best = -1;
    for (; a < iso.size() && iso[a].voxel == v; ++a) {
      if (!(iso[a].alpha > 0)) continue;
      mix_iso_voxel(mix, iso[a].alpha, iso[a].colour);
      if (iso[a].alpha > best) {
        best = iso[a].alpha;
        iso_label = iso[a].mapping;
      }
      latest_iso = std::max(latest_iso, iso[a].mapping);
    }
    // The line side.
    float line_alpha = 0;
    Eigen::Vector3f line_colour = Eigen::Vector3f::Zero();
    if (vb == v) {
      line_alpha = std::min(1.0f, lines->coverage[b] * lines->doi[b]);
      if (line_alpha > 0)
        line_colour = clamp01(illuminated_line_colour(mappings[std::size_t(line_mapping)].colour, lines->tangent[b].cast<double>(),
                                                      headlight, headlight, material));
      ++b;
    }
    const bool has_iso = iso_label >= 0, has_line = line_alpha > 0;
    if (!has_iso && !has_line) continue;
    const bool line_wins = has_line && (!has_iso || line_mapping > latest_iso);
    if (has_iso && has_line) ++(line_wins ? cnt.line_over_iso : cnt.iso_over_line);
    if (out.labels[v] != 0) ++cnt.volume_overridden;
    if (line_wins) {
      out.rgba[v] << line_colour, line_alpha;
      out.labels[v] = std::uint16_t(line_mapping + 1);
      ++cnt.line_voxels;
    } else {
      out.rgba[v] << mix.colour.cwiseMax(0.0f).cwiseMin(1.0f), std::min(1.0f, mix.alpha);
      out.labels[v] = std::uint16_t(iso_label + 1);
      ++cnt.iso_voxels;
    }
  }
  // The DOI volumes' colours where they are left: the hue Phong-lit with the DOI gradient.
  std::vector<Eigen::Vector3d> hues(mappings.size());
  for (std::size_t m = 0; m < mappings.size(); ++m) hues[m] = hue_colour(mappings[m].hue);
  std::vector<std::size_t> volume_per_slab(std::size_t(d[2]), 0);
  parallel_for(0, std::size_t(d[2]), threads, [&](std::size_t k) {
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const std::size_t v = (k * ny + j) * nx + i;
        if (!out.labels[v]) continue;
        const std::size_t m = out.labels[v] - 1u;
        if (!doi_of[m]) continue;  // an iso or line voxel
        const Eigen::Vector3d n = normal_from_gradient(gradient_at(grid, *doi_of[m], int(i), int(j), int(k)));
        out.rgba[v].head<3>() = clamp01(phong_headlight(hues[m], n, view_dir, material));
        ++volume_per_slab[k];
      }
  });
  for (std::size_t n : volume_per_slab) cnt.volume_voxels += n;
  if (counters) *counters = cnt;
  return out;
}

}  // namespace fcv::flowfc
