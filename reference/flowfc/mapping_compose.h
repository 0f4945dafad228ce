// The composition of the flow mappings into pre-classified voxel objects (thesis §4.5: "we
// build up RTVR-objects for every representation of a user's particular interest"), one object
// per mapping (label = mapping index + 1), drawn by the two-level renderers
// (reference/twolevel/voxel_objects.h). Per voxel (straight colour, lit, and opacity per voxel):
//
//  - DOI volume (§4.4.2): opacity = DOI · max_opacity, colour = the hue's full colour
//    Phong-lit (core/shading.h phong_headlight) with the normalised DOI gradient (mappings.h
//    gradient_at) as normal. Several DOI objects in one voxel: the thesis picks at random; here
//    the most opaque one wins, ties going to the earlier mapping (deterministic).
//  - Iso voxels (§4.4.1; mappings.h iso_voxels): each surface's colour Phong-lit with its
//    attribute's gradient, then the surfaces of the voxel mixed in surface order (mix_iso_voxel:
//    α = 1 − Π(1 − α_i), colour the α-weighted mean). The voxel's label is the mapping of the
//    surface contributing the largest α (ties: the earlier surface).
//  - Streamline voxels (§4.4.3; line_raster.h): opacity = coverage · DOI along the line, colour
//    = illuminated_line_colour of the mapping's colour with light = view = the headlight.
//  - Overlaps (§4.5): iso and streamline voxels override volume voxels; where a voxel has both,
//    the later mapping in the list wins (the iso side's latest iso mapping in that voxel against
//    the streamline mapping). Iso or line contributions of opacity 0 are not voxels of theirs
//    (they override nothing).
// Lighting is evaluated for the frame's camera: the headlight's direction is the camera's
// view_dir (exact for orthographic views; for perspective ones the centre's direction).
#pragma once
#include "core/camera.h"
#include "core/json_fields.h"
#include "core/shading.h"
#include "core/voxel_grid.h"
#include "reference/flowfc/line_raster.h"
#include "reference/flowfc/mappings.h"
#include "reference/twolevel/voxel_objects.h"

#include <map>
#include <string>
#include <vector>

namespace fcv::flowfc {

struct ComposeCounters {
  std::size_t volume_voxels = 0;      // voxels drawn by a DOI-volume object
  std::size_t iso_voxels = 0;         // voxels drawn by an iso object
  std::size_t line_voxels = 0;        // voxels drawn by the streamline object
  std::size_t volume_overridden = 0;  // volume voxels overridden by an iso or line voxel
  std::size_t iso_over_line = 0;      // voxels with both where the iso side won
  std::size_t line_over_iso = 0;      // ... where the line won
  void add_to(std::map<std::string, double>& c) const;
};

// The voxel objects of `mappings` on `grid` (its cells and the arrays mapping_arrays names looked
// up), with `lines` the rasterized streamlines (null or empty: none; needs a streamlines mapping
// when not empty), lit for `view_dir` (unit; Camera::view_dir). Deterministic, any thread count.
VoxelObjects compose_voxel_objects(const VoxelGrid& grid, const std::vector<MappingSpec>& mappings, const LineVoxels* lines,
                                   const Eigen::Vector3d& view_dir, int threads, ComposeCounters* counters = nullptr,
                                   const PhongMaterial& material = {});

// The scene's "render" field (scenes/flowfc/README.md): {"ambient", "diffuse", "specular",
// "shininess"} of the Phong material (core/shading.h defaults), "global": "dvr" | "mip" (dvr).
// InputError naming the field for negative coefficients.
struct RenderModeSettings {
  PhongMaterial material;
  GlobalMode global = GlobalMode::Dvr;
};
RenderModeSettings parse_render_settings(const JsonFields& scene);

// A mapping's object name ("iso temperature = 313.3", "triplet doi", "doi-volume warm", "streamlines").
std::string mapping_object_name(const MappingSpec& m);

// The Grid of the two-level renderers for a VoxelGrid (dims, spacing, origin).
Grid renderer_grid(const VoxelGrid& grid);

}  // namespace fcv::flowfc
