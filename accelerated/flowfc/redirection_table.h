// The redirection table (thesis §4.3, TECHNIQUES.md §3 "redirection table"): a 32-bit cell ID per
// voxel of a Cartesian grid, built by decomposing every cell of a mesh into tetrahedra that carry
// their cell's ID (reference/flowfc/flow_cells.h decompose_into_tets) and rasterizing each
// tetrahedron into the grid. A voxel belongs to a tetrahedron when its centre passes the one
// containment rule of the reference (tet_contains, barycentric coordinates to within
// kContainmentTolerance); a voxel covered by several keeps the smallest cell ID, the reference's
// tie rule (locate_voxels_reference), so the table depends neither on the order of the
// tetrahedra nor on the thread count. Any attribute is then a lookup through the table
// (resample.h lookup_arrays). Part 2 (streamlines) looks velocities up through cell_at.
//
// Two rasterizers, the same answer:
//   PerVoxel  every voxel centre inside the tetrahedron's (padded) bounding box is tested with
//             tet_contains;
//   Span      per voxel row (j, k) crossing the tetrahedron, the barycentric coordinates are
//             affine in the row index i, lambda_m(i) = alpha_m i + beta_m, so the row's exact
//             interval inside the tetrahedron is the intersection of four half-lines. Voxels with
//             every lambda_m >= kSpanMargin are filled without a test, voxels with some
//             lambda_m < -kSpanMargin are skipped, and only the few in between (the interval's
//             ends, within kSpanMargin of a face) are tested with tet_contains: the same cells as
//             PerVoxel as long as the two computations of lambda differ by less than
//             kSpanMargin - kContainmentTolerance, which holds for every tetrahedron whose
//             shape quality (below) is above kSpanMinQuality; worse slivers and degenerate
//             tetrahedra are rasterized PerVoxel.
//
// Threads: the grid is cut into slabs of kSlabLayers voxel layers along z; the tetrahedra are
// bucketed by the slabs their bounding boxes overlap, and each slab is rasterized by one thread,
// clipped to its layers (every voxel written by one thread; the minimum is order-independent).
#pragma once
#include "core/registry.h"
#include "core/voxel_grid.h"
#include "reference/flowfc/flowfc_scene.h"
#include "reference/flowfc/flow_cells.h"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace fcv::flowfc {

enum class TetRaster { PerVoxel, Span };

// Voxel layers along z per slab (the unit of parallel work).
constexpr int kSlabLayers = 4;
// Barycentric margin of the Span rasterizer (see above): far above kContainmentTolerance (1e-9)
// and far above the rounding of lambda for tetrahedra of quality >= kSpanMinQuality.
constexpr double kSpanMargin = 1e-7;
// Shape quality of a tetrahedron: 6 |volume| / (longest edge)^3 (1/sqrt(2) for the regular one,
// 0 for a flat one). Below this the Span rasterizer tests every voxel of the box.
constexpr double kSpanMinQuality = 1e-6;
// Relative padding of a tetrahedron's bounding box (its extent times this), so that centres
// tet_contains accepts within its tolerance just outside the box are still tested.
constexpr double kBoxPadding = 1e-6;

// Work done by one build.
struct RasterCounters {
  std::size_t tets = 0;            // tetrahedra rasterized
  std::size_t voxel_tests = 0;     // voxel centres tested with tet_contains
  std::size_t voxels_untested = 0; // voxels filled from a span interior (Span only)
  std::size_t rows = 0;            // voxel rows clipped against a tetrahedron (Span only)
  std::size_t fallback_tets = 0;   // slivers and degenerate tetrahedra rasterized PerVoxel (Span only)
};

// decompose_into_tets (reference/flowfc/flow_cells.h), in parallel for a mesh of tetrahedra only
// (each its own tetrahedron, skipped when it repeats a point: the same list, in the same order);
// any other mesh, or a bad point index (its InputError naming `where`), by decompose_into_tets.
std::vector<CellTet> decompose_for_table(const Mesh& mesh, const std::string& where, int threads);

class RedirectionTable {
 public:
  RedirectionTable() = default;
  // Decomposes the mesh (decompose_for_table; InputError naming `where` for a bad index) and rasterizes it into the
  // grid geometry of `geometry` (dims, origin, spacing; its cells and arrays are not read).
  RedirectionTable(const Mesh& mesh, const VoxelGrid& geometry, int threads, const std::string& where,
                   TetRaster method = TetRaster::PerVoxel);
  // Rasterizes tetrahedra already decomposed.
  RedirectionTable(const std::vector<CellTet>& tets, const VoxelGrid& geometry, int threads,
                   TetRaster method = TetRaster::PerVoxel);

  // The cell of the voxel nearest to p (kOutsideCell outside the grid or in no cell).
  std::int32_t cell_at(const Eigen::Vector3d& p) const;
  std::size_t bytes() const { return cells.size() * sizeof(std::int32_t); }

  std::array<int, 3> dims{0, 0, 0};
  std::array<double, 3> origin{0, 0, 0};
  std::array<double, 3> spacing{1, 1, 1};
  std::vector<std::int32_t> cells;  // per voxel, x fastest (VoxelGrid::index): the cell ID or kOutsideCell
  RasterCounters counters;
};

// The resample mode through a table (the redirection-table and span-table variants; defined in
// redirection_table_variant.cpp): the scene's mesh decomposed and rasterized into `geometry`
// (grid_over), then the "lookup" attributes and the DOI (doi_per_cell_blocked) looked up per voxel
// (lookup_arrays). Counters: voxels, voxels_inside, cells, tets, voxel_tests, voxels_untested,
// table_bytes (= locator_bytes), bytes_per_voxel, rows_clipped and fallback_tets (Span), the phases
// in ms (decompose_ms, raster_ms, build_ms = both, lookup_ms for the attributes, doi_lookup_ms for
// the DOI), build_voxels_per_s, and the lookups' bandwidth lookup_gb_per_s, doi_lookup_gb_per_s:
// bytes moved (per voxel its 4-byte cell ID read and a 4-byte float written per component, per
// voxel inside its cell's 8-byte double read per component) over the lookup's time.
RenderOutput resample_through_table(const FlowScene& scene, const VoxelGrid& geometry, int threads, TetRaster method);

}  // namespace fcv::flowfc
