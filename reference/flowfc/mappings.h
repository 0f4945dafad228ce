// The flow mappings of thesis §4.4.1-4.4.2 and their composition (§4.5; TECHNIQUES.md §3, second
// half): gradient-dependent isosurfaces, isosurface triplets and quintuplets, DOI volume
// rendering and (rasterized) DOI streamlines, parsed from the scene's "mappings" array
// (scenes/flowfc/README.md), turned into voxels on the resampled grid.
//
// The iso voxels of an iso-value v on a grid array f (the rule of this file, every mode and
// peer compares against it): voxel x is an iso voxel when f(x) >= v and at least one of its six
// face neighbours y lies in the grid with a finite value f(y) < v. So the iso voxels are the
// one-voxel layer on the high side of the level set f = v ("inside" is f >= v: the thesis'
// attributes increase outside-in); on a linear field f = a.x + b with iso-value v they are the
// voxels with v <= f(x) < v + max_axis |a_axis| h (away from the grid's border, where the
// neighbour below may be missing). A voxel outside the mesh (NaN) is never an
// iso voxel and never makes a neighbour one (no surface along the mesh boundary).
//
// The gradient of a grid array (for the gradient opacity, the colour by gradient and the Phong
// normals): central differences (f(x+h e) - f(x-h e)) / 2h per axis on the resampled grid; where
// one of the two neighbours is outside the grid or NaN, the one-sided difference with the other;
// where both are, 0 on that axis; NaN at a NaN voxel.
#pragma once
#include "core/registry.h"
#include "core/voxel_grid.h"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace fcv {
class JsonFields;
}

namespace fcv::flowfc {

struct FlowScene;

// ---- Gradient-dependent opacity and colour (thesis §4.4.1, the equation under fig. 4.3) ----

// α = α_min + (α_max − α_min) · clamp((|∇| − g_min) / (g_max − g_min), 0, 1); g_max > g_min.
struct GradientOpacity {
  double g_min = 0, g_max = 1;
  double alpha_min = 0, alpha_max = 1;
};
double gradient_opacity(double gradient_magnitude, const GradientOpacity& g);
// The position t = clamp((|∇| − g_min) / (g_max − g_min), 0, 1) of a gradient in the window.
double gradient_window(double gradient_magnitude, double g_min, double g_max);
// Colour by gradient magnitude (fig. 4.3): green (0,1,0) at t = 0, yellow (1,1,0) at t = 1/2,
// red (1,0,0) at t = 1, linear in between, t = gradient_window(|∇|, g_min, g_max).
Eigen::Vector3d gradient_colour(double gradient_magnitude, double g_min, double g_max);

// A full colour of hue h degrees (HSV, s = v = 1): red 0, yellow 60, green 120, cyan 180, blue
// 240, magenta 300 (the stacks' colours and the DOI objects' hues).
Eigen::Vector3d hue_colour(double hue_deg);

// ---- Isosurface triplets and quintuplets (thesis §4.4.1, "Isosurface triplets") ----

enum class StackMode { ReferenceInside, IntermediateReference };
enum class StackSpacing { Equidistant, Proportional };

// One surface of a stack (or a single iso mapping).
struct StackedSurface {
  double value = 0;
  double alpha = 1;
  Eigen::Vector3d colour{1, 0, 0};
  int rank = 0;  // 0 the reference, +k the k-th inner surface, -k the k-th outer one
};

// The iso-values, opacities and colours of a stack of `count` surfaces (3: triplet, 5:
// quintuplet) around v_ref, in the order reference, then k = 1 .. (count-1)/2 or count-1:
//  reference-inside:   v_k = v_ref − k·v_diff (k = 1..count-1; the reference innermost),
//                      α_k = α_ref − k·α_diff (increasing opacities inwards);
//  intermediate-reference, equidistant:  v_ref ± k·v_diff (k = 1..(count-1)/2),
//                      proportional:     inner v_ref + k·f·(v_max − v_ref), outer
//                      v_ref − k·f·(v_ref − v_min), f = v_diff (thesis: (v_ref − v_1) /
//                      (v_ref − v_min) = (v_2 − v_ref) / (v_max − v_ref)),
//                      (f = 1/2: the outer surface halfway to the minimum, the inner halfway to
//                      the maximum, as in the thesis), α = α_ref − k·α_diff on both sides.
// Colours: reference red, inner green, outer blue (thesis); for quintuplets the k-th surface
// takes the hue k/m of the way from red (0°) towards green (120°) inside or blue (240°, via
// magenta) outside, m the surfaces per side (reference-inside: the count-1 surfaces run red →
// green → blue, hue 240°·k/(count-1)). [v_min, v_max] is the attribute's range on the grid
// (array_range). Throws InputError naming `where` for an opacity outside [0, 1].
std::vector<StackedSurface> stack_surfaces(int count, StackMode mode, StackSpacing spacing, double v_ref, double v_diff,
                                           double alpha_ref, double alpha_diff, double v_min, double v_max,
                                           const std::string& where);

// ---- The scene's "mappings" ----

enum class MappingType { Iso, Triplet, Quintuplet, DoiVolume, Streamlines };

// One entry of "mappings" (scenes/flowfc/README.md):
//  {"type": "iso", "attribute": NAME | "doi", "value": v, "alpha": a (1) | "gradient":
//      {"g_min", "g_max", "alpha_min", "alpha_max"}, "colour": "gradient" | [r,g,b] ([1,1,1])}
//  {"type": "triplet" | "quintuplet", "attribute", "mode": "reference-inside" |
//      "intermediate-reference", "spacing": "equidistant" | "proportional", "reference": v_ref,
//      "difference": v_diff (> 0; proportional, intermediate-reference only: the fraction f in
//      (0, 1/m], m the surfaces per side), "alpha_reference" (0.6), "alpha_difference"
//      (α_ref / 3, quintuplet α_ref / 5); every α_ref − k·α_diff must lie in [0, 1]}
//  {"type": "doi-volume", "doi": BRUSH (a named brush of the scene's brush document; absent =
//      the scene's DOI), "hue": degrees, "max_opacity": a (1)}
//  {"type": "streamlines", "colour": [r,g,b]} (the lines and their width: the scene's
//      "streamlines", streamlines.h)
// The attribute is "doi" (the scene's DOI), "doi:BRUSH" (a named brush's DOI) or one of the
// scene's "lookup" attributes with one component. One "streamlines" mapping at most.
struct MappingSpec {
  MappingType type = MappingType::Iso;
  std::string field;      // "scene.json: mappings[2]", for messages
  std::string attribute;  // iso, triplet, quintuplet: the grid array
  // iso
  double value = 0;
  double alpha = 1;
  std::optional<GradientOpacity> gradient;  // gradient-dependent opacity
  bool colour_by_gradient = false;          // "colour": "gradient" (needs "gradient" for the window)
  Eigen::Vector3d colour{1, 1, 1};          // iso and streamlines
  // triplet, quintuplet
  StackMode stack_mode = StackMode::ReferenceInside;
  StackSpacing spacing = StackSpacing::Equidistant;
  double reference = 0, difference = 0, alpha_reference = 1, alpha_difference = 0;
  // doi-volume
  std::string doi_brush;  // empty: the scene's DOI (grid array "doi")
  double hue = 0;         // degrees
  double max_opacity = 1;
};

// Parses the scene's "mappings" (absent: none). Throws InputError naming the scene file and the
// field ("scene.json: mappings[1].difference: expected a number > 0, got 0"): an unknown type or
// attribute, v_diff <= 0, opacities outside [0, 1], g_max <= g_min, a brush name that does not
// exist, no mapping in mode "render", no iso, triplet or quintuplet in mode "isosurface".
std::vector<MappingSpec> parse_mappings(const JsonFields& scene, const FlowScene& flow);
// The grid array a DOI-volume mapping reads: "doi" or "doi:BRUSH".
std::string doi_array_name(const MappingSpec& m);

// ---- Grid arrays ----

// The DOI per cell of the scene's brush `brush` (empty: the scene's DOI, doi_per_cell_*), by the
// row-wise reference (brush_doi_of_row) or the blocked evaluator (brush_doi): the same values.
std::vector<double> brush_doi_per_cell(const FlowScene& flow, const std::string& brush, bool reference, int threads);
// The grid arrays the mappings read, in first-use order: attributes, "doi", "doi:BRUSH".
std::vector<std::string> mapping_arrays(const std::vector<MappingSpec>& mappings);
// Looks the named arrays up into `grid` (its cells filled; resample.h lookup_arrays): a
// "lookup" attribute from flow.lookup_cells, "doi" and "doi:BRUSH" from brush_doi_per_cell.
// Arrays the grid has already are kept.
void lookup_mapping_arrays(const FlowScene& flow, const std::vector<std::string>& names, bool reference_doi, VoxelGrid& grid,
                           int threads);

// The finite minimum and maximum of a one-component array (0, 0 when none is finite).
std::pair<double, double> array_range(const GridArray& a);
// The gradient of a one-component array (see the top of this file), 3 components, named
// a.name + ":gradient". Threaded over z slabs; the same for any thread count.
GridArray grid_gradient(const VoxelGrid& grid, const GridArray& a, int threads);
// The same at one voxel (i, j, k), and at voxel index v.
Eigen::Vector3d gradient_at(const VoxelGrid& grid, const GridArray& a, int i, int j, int k);
Eigen::Vector3d voxel_gradient(const VoxelGrid& grid, const GridArray& a, std::size_t v);

// ---- Iso voxels ----

// An iso or stack mapping's surfaces, flattened in mapping order (a stack's in stack_surfaces'
// order): the index into this list is the "iso_surface" index of the isosurface mode.
struct IsoSurface {
  int mapping = 0;        // index into the mappings
  std::string attribute;  // the grid array
  StackedSurface surface;
  std::optional<GradientOpacity> gradient;  // opacity by gradient (iso mappings only)
  bool colour_by_gradient = false;
};
std::vector<IsoSurface> iso_surfaces(const std::vector<MappingSpec>& mappings, const VoxelGrid& grid);
// An iso voxel's opacity on `surface`: gradient_opacity of |∇f| with a gradient window, else the
// surface's own α (every iso voxel rule, fcv's and the VTK peer's, uses this one).
inline double iso_voxel_alpha(const IsoSurface& surface, double gradient_magnitude) {
  return surface.gradient ? gradient_opacity(gradient_magnitude, *surface.gradient) : surface.surface.alpha;
}

// The iso voxels of one iso-value (the rule at the top), in increasing voxel order.
std::vector<std::size_t> iso_voxel_indices(const VoxelGrid& grid, const GridArray& values, double iso_value, int threads);

// The iso voxels of one surface with their (unlit) opacity and colour: α the surface's, or
// gradient_opacity(|∇f|) with a gradient window; colour the surface's, or gradient_colour.
// `gradient`: grid_gradient of the attribute, or null (then voxel_gradient at each iso voxel).
struct IsoVoxels {
  std::vector<std::size_t> voxel;
  std::vector<float> alpha;
  std::vector<Eigen::Vector3f> colour;
};
IsoVoxels iso_voxels(const VoxelGrid& grid, const GridArray& values, const GridArray* gradient, const IsoSurface& surface,
                     int threads);

// Pre-integration of several iso voxels in one voxel (§4.5, "preintegration of object values"):
// α = 1 − Π(1 − α_i), colour = Σ α_i c_i / Σ α_i (the α-weighted mean; the first colour when
// every α_i is 0). The same result for any order of the inputs up to rounding; callers mix in
// surface order.
struct MixedVoxel {
  float alpha = 0;
  Eigen::Vector3f colour{0, 0, 0};
  float weight = 0;  // Σ α_i, for mixing further
  int surfaces = 0;  // how many were mixed
};
void mix_iso_voxel(MixedVoxel& into, float alpha, const Eigen::Vector3f& colour);

// The "isosurface" mode's result on the grid: "iso_alpha" (the mixed opacity, 0 where no
// surface) and "iso_surface" (the lowest surface index present, -1 none), for every iso and
// stack mapping; appended to grid.arrays.
void add_isosurface_arrays(VoxelGrid& grid, const std::vector<MappingSpec>& mappings, int threads);

// The whole isosurface mode on a grid whose cells are filled: lookup_mapping_arrays, then
// add_isosurface_arrays, then every other array dropped (the output: cells, "iso_alpha",
// "iso_surface"). Counters: voxels, surfaces, iso_voxels (voxels with some surface).
void isosurface_mode_arrays(const FlowScene& flow, const std::vector<MappingSpec>& mappings, bool reference_doi, VoxelGrid& grid,
                            int threads, std::map<std::string, double>& counters);

// Conformance cases of the "isosurface" and "render" modes (the technique's conformance list).
std::vector<ConformanceCase> mapping_conformance_cases();
// The counters the technique's report shows for these modes, most telling first.
std::vector<std::string> mapping_report_counters();

}  // namespace fcv::flowfc
