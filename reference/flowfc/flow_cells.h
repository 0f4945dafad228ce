// Cell geometry of unstructured and curvilinear meshes for resampling (thesis §4.3, TECHNIQUES.md
// §3): the decomposition of every volume cell into tetrahedra that carry their cell's ID (what the
// redirection table rasterizes), and exact point-in-cell tests in double (what the reference
// locates voxel centres with).
#pragma once
#include "core/mesh.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace fcv::flowfc {

// A tetrahedron of a cell's decomposition: its four corner positions and the cell it belongs to.
struct CellTet {
  std::array<Eigen::Vector3d, 4> corners;
  std::int32_t cell = 0;
};

// The decomposition, conforming across shared faces so that no point falls between two cells'
// tetrahedra: a tetrahedron is itself; every quadrilateral face of a hexahedron, voxel, wedge or
// pyramid is split into two triangles along the diagonal through its smallest global point index
// (the same split seen from both cells), and each of the cell's boundary triangles is joined to
// the cell's centroid (the mean of its points): 12 tetrahedra per hexahedron, 8 per wedge, 6 per
// pyramid. Exact for convex cells with planar faces; on a non-planar face the two triangles
// approximate the bilinear face (the reference tests the true cell: such voxels are the
// "rest on faces" of the issue). Curvilinear grids have their implied hexahedra. 2-D cells
// (triangles, quads, ...) and cells with repeated points (zero volume) give no tetrahedra.
// Throws InputError naming `where` for an index out of range.
std::vector<CellTet> decompose_into_tets(const Mesh& mesh, const std::string& where);

// The points of a cell (curvilinear grids: the implied hexahedron in VTK's node order) and its type.
CellType cell_type(const Mesh& mesh, std::size_t cell);
std::vector<std::int64_t> cell_point_ids(const Mesh& mesh, std::size_t cell);  // global point indices
std::vector<Eigen::Vector3d> cell_points(const Mesh& mesh, std::size_t cell);

// Result of an exact containment test.
struct Containment {
  bool inside = false;       // within the tolerance
  bool on_boundary = false;  // inside, and within the tolerance of the cell's boundary
};

// The containment tolerance, relative to the cell's size: a point is inside when its barycentric
// (tetrahedron) or parametric (other cells) coordinates lie in the reference cell to within
// kContainmentTolerance (dimensionless, i.e. relative to the cell's extent).
constexpr double kContainmentTolerance = 1e-9;

// Barycentric coordinates (l0, l1, l2, l3) of p in the tetrahedron c (p = sum l_i c_i, sum l_i = 1),
// by Cramer's rule on the edge vectors c1 - c0, c2 - c0, c3 - c0 in double. A zero-volume
// tetrahedron (determinant 0) gives NaN coordinates.
std::array<double, 4> tet_barycentric(const std::array<Eigen::Vector3d, 4>& c, const Eigen::Vector3d& p);

// The one containment rule of tetrahedra (the reference's cell_contains and the redirection table
// both use it): inside when every barycentric coordinate is >= -kContainmentTolerance; on the
// boundary (a face, edge or vertex) when inside and some coordinate is within the tolerance of 0.
// A zero-volume tetrahedron contains nothing.
bool tet_contains(const std::array<Eigen::Vector3d, 4>& c, const Eigen::Vector3d& p, bool* on_boundary = nullptr);

// The tetrahedra of one cell's decomposition (above) as indices into cell_points(mesh, cell), the
// index cell_points(...).size() standing for the cell's centroid (the mean of its points). Empty
// for 2-D cells and cells with repeated points. Shared by decompose_into_tets and by everything
// that needs per-tetrahedron values (the derived gradients: the centroid's value is the mean of
// the cell's point values).
std::vector<std::array<int, 4>> cell_tet_indices(const Mesh& mesh, std::size_t cell);

// A volume cell whose point list repeats a point index (a zero-volume cell where a volume is
// needed): the rule is that it gets no tetrahedra and cell_contains never locates a point in it;
// the variants count such cells ("degenerate_cells").
bool has_repeated_points(const Mesh& mesh, std::size_t cell);
bool is_volume_cell(CellType t);
std::size_t degenerate_cell_count(const Mesh& mesh);

// Exact tests in double:
//   tetrahedron: barycentric coordinates from the 3x3 system (Cramer's rule on the edge vectors);
//   hexahedron, voxel, wedge, pyramid: the isoparametric map (trilinear, linear x bilinear, the
//   collapsed-hexahedron pyramid) inverted by Newton's method until the step is below 1e-12 in
//   parametric units (at most kMaxNewtonSteps steps; no convergence counts as outside).
constexpr int kMaxNewtonSteps = 50;
Containment cell_contains(const Mesh& mesh, std::size_t cell, const Eigen::Vector3d& p);

}  // namespace fcv::flowfc
