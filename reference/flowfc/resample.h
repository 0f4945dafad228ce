// Resampling a mesh to a Cartesian voxel grid (thesis §4.3, TECHNIQUES.md §3): the grid that
// covers a mesh, the exact reference locator of voxel centres, and attributes and DOI looked up
// per voxel through its cell ID (the redirection table's second half, shared by every variant).
#pragma once
#include "core/mesh.h"
#include "core/voxel_grid.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace fcv::flowfc {

// Voxels along the mesh's longest side by default, and at most (beyond, every count would still
// fit in 64 bits, but no machine holds the grid).
constexpr int kDefaultLongestSide = 512;
constexpr int kMaxLongestSide = 1 << 16;

// The grid over the mesh's bounds with `longest_side` voxels along the longest extent: spacing
// s = longest extent / longest_side (one s on every axis), dims[a] = max(1, round(extent[a] / s)),
// voxel centres at min + (i + 1/2) s - (dims[a] s - extent[a]) / 2 (the grid centred on the
// bounds). Cells and arrays are left empty. Throws InputError naming `where` and "grid" for a
// side below 1 or a grid whose cell IDs would need more than half this machine's memory (saying
// how much).
VoxelGrid grid_over(const Mesh& mesh, int longest_side, const std::string& where);

// Exact point location by brute force over candidates: the cells' bounding boxes binned on a
// uniform grid (about one cell per bin); locate(p) tests every candidate whose box holds p with
// cell_contains and returns the smallest ID of the cells that contain p (the tie rule for points
// on shared faces, edges and vertices), or kOutsideCell; `tie` tells whether two or more did, or
// one did with p within the tolerance of its boundary (the mesh's outer boundary).
class ReferenceLocator {
 public:
  ReferenceLocator(const Mesh& mesh, const std::string& where);
  std::int32_t locate(const Eigen::Vector3d& p, bool* tie = nullptr) const;
  // The same, adding the number of cell_contains calls made to *candidate_tests.
  std::int32_t locate(const Eigen::Vector3d& p, bool* tie, std::size_t* candidate_tests) const;
  std::size_t bytes() const;

 private:
  const Mesh* mesh_;
  Eigen::Vector3d lo_, bin_size_;
  std::array<int, 3> bins_{1, 1, 1};
  std::vector<std::uint32_t> bin_start_;  // CSR over bins
  std::vector<std::int32_t> bin_cells_;
  std::vector<Eigen::Vector3d> box_lo_, box_hi_;
};

// The work of a reference location pass (the variant's counters).
struct LocateStats {
  std::size_t voxels_inside = 0, tie_voxels = 0, candidate_tests = 0, locator_bytes = 0;
};

// Fills grid.cell (and grid.tie) by locating every voxel centre with the reference locator;
// slabs of z in parallel (each voxel written by one thread: the same grid for any thread count).
// A voxel is a tie when two or more cells contain its centre, or one does with the centre within
// the tolerance of its boundary (on the mesh's outer boundary, inside versus outside is the
// convention).
LocateStats locate_voxels_reference(const Mesh& mesh, VoxelGrid& grid, int threads, const std::string& where);
// The same with a locator built beforehand (the reference variant builds it untimed).
LocateStats locate_voxels_reference(const ReferenceLocator& locator, VoxelGrid& grid, int threads);

// The value of a mesh attribute per cell: a cell attribute as it is; a point attribute averaged
// over the cell's points (VTK's vtkPointDataToCellData rule, as core/attribute_table.h does).
std::vector<double> attribute_per_cell(const Mesh& mesh, const Attribute& attribute, bool at_points, int threads = 0);

// An attribute's value per cell, ready to be looked up through a cell per voxel (the redirection
// table's second half: computed once per data set, in the scene's untimed preparation).
struct CellArray {
  std::string name;
  int components = 1;
  std::vector<double> values;  // cell-major
};
// The named point or cell attributes per cell; InputError naming `where` and "lookup" for an
// unknown name.
std::vector<CellArray> cell_arrays(const Mesh& mesh, const std::vector<std::string>& attributes, int threads, const std::string& where);

// Appends one GridArray per cell array (components kept) and, if `doi_per_cell` is not empty,
// "doi": each voxel takes its cell's value, NaN outside. Threaded, deterministic; one pass over
// the voxels per array.
void lookup_arrays(const std::vector<CellArray>& arrays, std::size_t cells, const std::vector<double>& doi_per_cell, VoxelGrid& grid,
                   int threads, const std::string& where);
// The same from the mesh's attributes by name (cell_arrays first: for tests and one-off use).
void lookup_arrays(const Mesh& mesh, const std::vector<std::string>& attributes, const std::vector<double>& doi_per_cell,
                   VoxelGrid& grid, int threads, const std::string& where);

}  // namespace fcv::flowfc
