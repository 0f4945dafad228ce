// Interest-dependent streamlines (thesis §4.4.3, TECHNIQUES.md §3; issue 18): evenly spaced
// streamlines after Jobard & Lefer (1997, "Creating evenly-spaced streamlines of arbitrary
// density"), extended to 3D and seeded only where the DOI is 1, and streamlines traced from given
// seeds (the peers' mode). Modes "streamlines" and "trace" of technique flowfc.
//
// Scene field "streamlines" (scenes/flowfc/README.md), world units are the mesh's coordinates:
//   velocity    a 3-component point or cell attribute (default "velocity")
//   separation  d_sep > 0: no two lines closer than d_sep at a seed (default longest extent / 20)
//   test_ratio  d_test = test_ratio d_sep, in (0, 1]: a line stops within d_test of another (0.5)
//   step        the initial step > 0 (default half a voxel)
//   max_length  > 0, the length of a line, half of it each way from the seed (default 4 x longest extent)
//   tolerance   > 0, the reference's RK45 error per step relative to the domain's diagonal (1e-8)
//   min_speed   >= 0, a line stops where |v| falls below it (default 1e-6 x the largest |v|)
//   max_lines   >= 1, the most lines (default 100000)
//   seeds       trace: [[x, y, z], ...] inside the mesh's bounds
//   lattice     trace: n >= 1, seeds at the centres of the DOI = 1 voxels of the grid with n
//               voxels along the longest side (grid_over); the default when no "seeds" (8)
//   width       the line width in voxels (the render mode's rasterization; default 1)
//
// Design.
//  - Velocity: the located cell's velocity interpolated at the point: a point attribute
//    barycentrically in a tetrahedron (exact for the linear rotation and saddle fields), in any
//    other cell barycentrically in the tetrahedron of its conforming decomposition that holds the
//    point (flow_cells.h cell_tet_indices, the centroid carrying the mean of the cell's point
//    values: piecewise linear, continuous across the decomposition); a cell attribute constant
//    per cell.
//  - Location. Exact: ReferenceLocator (the smallest containing cell ID). Table: the cell of the
//    voxel nearest to the point (the grid's cell IDs, the redirection table) when it contains the
//    point, the line's previous cell first of all; else, on a mesh of tetrahedra, a visibility
//    walk across faces from that cell (Devillers, Pion & Teillaud 2002; a tetrahedron too small
//    to hold a voxel centre is in no voxel of the table); else the cells of the 26 neighbour
//    voxels in index order, and on other meshes the cells sharing a point with the guess; none
//    containing the point (or a walk leaving through the boundary) counts as outside.
//  - Integration: the direction field v / |v| in arc length (Jobard & Lefer), Dormand–Prince
//    RK5(4) with FSAL and per-step error control, the error bound tolerance x the domain's
//    diagonal; Exact uses the scene's tolerance, Table max(tolerance, kTableTolerance) (the
//    cheaper setting). Steps are capped at h_max = min(one voxel, d_test / 2) so that the
//    separation and loop tests see dense points; a step whose stages leave the domain is halved
//    down to kMinStepVoxels voxels, below which the line ends there ("domain").
//  - Each line runs forward then backward from its seed, each way until it leaves the domain,
//    comes within d_test of another line's point (evenly spaced only: a uniform hash grid of
//    every line point), passes max_length / 2, reaches |v| < min_speed (a critical point),
//    comes back within h_max of its own points more than kLoopArcSteps x h_max of arc away (a
//    closed orbit: then the backward half is not traced, the orbit is complete), or passes
//    kMaxStepsPerDirection steps. A seed giving fewer than two points makes no line.
//  - Jobard–Lefer placement, sequential and deterministic: candidate seeds are first at d_sep
//    from the points of the lines already made (at arc spacing d_sep / 2 along each, four
//    directions perpendicular to the tangent), the lines taken in the order they were made; when
//    those are used up, the next centre of the DOI = 1 voxels of a lattice of stride
//    max(1, round(d_sep / voxel)) in index order. A candidate is accepted when it lies in the
//    domain, its voxel has DOI >= 1, its speed is >= min_speed, and no line point lies within
//    d_sep. DOI = 1 nowhere: no lines, counter no_doi_seeds = 1 and a warning.
//  - Threads: trace lines are independent and traced in parallel (each written by one index:
//    bit-identical for any thread count); evenly spaced placement is sequential.
#pragma once
#include "core/geometry.h"
#include "core/registry.h"
#include "core/scene.h"
#include "core/voxel_grid.h"
#include "reference/flowfc/flowfc_scene.h"
#include "reference/flowfc/resample.h"

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace fcv::flowfc {

struct StreamlineSettings {
  std::string velocity = "velocity";
  bool velocity_at_points = true;  // a point attribute (else a cell attribute)
  double separation = 0;           // d_sep, world
  double test_ratio = 0.5;         // d_test = test_ratio * d_sep
  double step = 0;                 // initial step, world
  double max_length = 0;           // per line, world
  double tolerance = 1e-8;         // RK45 error per step relative to the domain's diagonal
  double min_speed = 0;            // |v| below this: a critical point
  int max_lines = 100000;
  std::vector<std::array<double, 3>> seeds;  // trace: given seeds
  int lattice = 0;                           // trace: seeds at DOI = 1 voxel centres of this lattice (0: use seeds)
  double width = 1;                          // line width in voxels (the render mode's rasterization)
  double d_test() const { return test_ratio * separation; }
};

// The loosest per-step tolerance of the Table lookup (relative to the domain's diagonal).
constexpr double kTableTolerance = 1e-5;
// A step whose stages leave the domain is halved down to this many voxels.
constexpr double kMinStepVoxels = 1e-4;
// Loop detection: a point within h_max of the line's own points more than this many h_max of arc away.
constexpr double kLoopArcSteps = 6;
constexpr int kMaxStepsPerDirection = 200000;

// Parses the scene's "streamlines" (above) against its mesh: InputError naming the scene file
// and the field ("s.json: streamlines.separation: expected a number > 0, got -1") for a
// separation, step, length or tolerance <= 0, a test_ratio outside (0, 1], a velocity that is
// not a 3-component point or cell attribute, a seed that is not 3 numbers or lies outside the
// mesh's bounds, a lattice below 1; unknown keys warn.
StreamlineSettings parse_streamline_settings(const Scene& scene, const FlowScene& flow);

enum class VelocityLookup { Exact, Table };  // exact point location; the grid's cell IDs (redirection table)

struct StreamlineResult {
  std::vector<Polyline> lines;               // points in world coordinates; attributes "doi", "speed"
  std::vector<std::array<double, 3>> seeds;  // the seed of every line, in line order
  std::map<std::string, double> counters;    // lines, points, steps, seeds_tried, ends by reason, ...
};

// The cells of every point (CSR; ascending cell IDs per point): what the Table lookup walks
// through. Built once per mesh (a variant's prepare); compute_streamlines builds it when not given.
struct PointCells {
  std::vector<std::int64_t> start;  // per point, into cells; points + 1 entries
  std::vector<std::int32_t> cells;
};
PointCells point_cells(const Mesh& mesh);

// The scene's streamlines over its resampled grid (cell per voxel and a "doi" array: the
// reference's grid for Exact, the table's for Table): evenly spaced (mode streamlines) or from
// the given seeds (mode trace). Exact builds a ReferenceLocator unless `locator` is given, Table
// the point_cells unless `links` is given.
// Counters: lines, points, steps, rejected_steps, velocity_samples, seeds_tried, seeds_accepted,
// seeds_outside, no_doi_seeds, ends_domain, ends_separation, ends_length, ends_critical,
// ends_loop, ends_step_cap, mean_line_length, h_max, and for Table locate_walk_steps,
// locate_walk_hits, locate_neighbour_hits and locate_misses (samples found by none: outside).
StreamlineResult compute_streamlines(const FlowScene& scene, const VoxelGrid& grid, const StreamlineSettings& s,
                                     VelocityLookup lookup, bool evenly_spaced, int threads,
                                     const ReferenceLocator* locator = nullptr, const PointCells* links = nullptr);

// The velocity at p by `lookup` (the same sampler the lines use; Exact builds a locator unless
// given), or nullopt outside the domain: for tests and one-off use.
std::optional<std::array<double, 3>> velocity_at(const FlowScene& scene, const VoxelGrid& grid, const StreamlineSettings& s,
                                                 VelocityLookup lookup, const std::array<double, 3>& p,
                                                 const ReferenceLocator* locator = nullptr);

// The distance of every line point to the analytic path through its line's seed, on the
// procedural flow's field `field` (datasets/flow_fields.h): rotation, the circle about the z
// axis through the box's centre; any other field, a Dormand–Prince path of flow::velocity to
// 1e-10 per step (steps <= h_max / 4: chords within h_max^2 curvature / 128 of the path), matched by arc length (a window of 4 h_max).
// Adds analytic_mean_distance and analytic_max_distance to `counters`; nothing for an unknown field.
void add_analytic_distances(const StreamlineResult& r, const std::string& field, double h_max,
                            std::map<std::string, double>& counters);

// A frame of either mode: the lines as polylines, the result's counters, integrate_ms (the
// time of compute_streamlines, `integrate_ms` measured by the caller) and, on the procedural
// flow, the analytic distances (add_analytic_distances, after the integration).
RenderOutput streamline_output(StreamlineResult r, const FlowScene& scene, const VoxelGrid& grid, const StreamlineSettings& s,
                               bool evenly_spaced, double integrate_ms);

// The step cap h_max of a grid and settings (above).
double streamline_max_step(const VoxelGrid& grid, const StreamlineSettings& s, bool evenly_spaced);

// The streamlines and trace modes' conformance cases (small flows, grid <= 24) with budgets
// against the reference, for the technique's list (reference/flowfc/technique.cpp).
std::vector<ConformanceCase> streamline_conformance_cases();

// The counters the technique's report shows for these modes.
std::vector<std::string> streamline_report_counters();

}  // namespace fcv::flowfc
