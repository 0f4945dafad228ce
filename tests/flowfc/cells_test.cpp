// Cell geometry of flowfc (reference/flowfc/flow_cells.h): point location against barycentric
// and parametric answers on hand-built cells (a unit tetrahedron, a box, a non-planar
// hexahedron by Newton, a voxel, a wedge, a pyramid), face and vertex ties, the conforming
// decomposition of two hexahedra sharing a face, and the rule for cells with repeated points.
#include "core/error.h"
#include "reference/flowfc/flow_cells.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

namespace fcv::test::cells_test {

using flowfc::cell_contains;
using V = Eigen::Vector3d;

Mesh single_cell(CellType type, const std::vector<V>& pts) {
  Mesh m;
  m.points = pts;
  m.cell_types = {type};
  for (std::size_t i = 0; i < pts.size(); ++i) m.connectivity.push_back(std::int64_t(i));
  m.cell_offsets = {0, std::int64_t(pts.size())};
  return m;
}

// The trilinear map of a hexahedron (VTK order), written out independently of the library.
V trilinear(const std::vector<V>& h, double r, double s, double t) {
  return (1 - r) * (1 - s) * (1 - t) * h[0] + r * (1 - s) * (1 - t) * h[1] + r * s * (1 - t) * h[2] + (1 - r) * s * (1 - t) * h[3] +
         (1 - r) * (1 - s) * t * h[4] + r * (1 - s) * t * h[5] + r * s * t * h[6] + (1 - r) * s * t * h[7];
}

std::vector<V> box_hex(const V& lo, const V& hi) {
  return {{lo.x(), lo.y(), lo.z()}, {hi.x(), lo.y(), lo.z()}, {hi.x(), hi.y(), lo.z()}, {lo.x(), hi.y(), lo.z()},
          {lo.x(), lo.y(), hi.z()}, {hi.x(), lo.y(), hi.z()}, {hi.x(), hi.y(), hi.z()}, {lo.x(), hi.y(), hi.z()}};
}

double tet_volume(const std::array<V, 4>& c) { return std::abs((c[1] - c[0]).dot((c[2] - c[0]).cross(c[3] - c[0]))) / 6; }

TEST(FlowCells, UnitTetBarycentricCoordinates) {
  const std::array<V, 4> t{V(0, 0, 0), V(1, 0, 0), V(0, 1, 0), V(0, 0, 1)};
  const auto l = flowfc::tet_barycentric(t, V(0.1, 0.2, 0.3));
  EXPECT_NEAR(l[0], 0.4, 1e-15);
  EXPECT_NEAR(l[1], 0.1, 1e-15);
  EXPECT_NEAR(l[2], 0.2, 1e-15);
  EXPECT_NEAR(l[3], 0.3, 1e-15);
  bool boundary = true;
  EXPECT_TRUE(flowfc::tet_contains(t, V(0.1, 0.2, 0.3), &boundary));
  EXPECT_FALSE(boundary);
  EXPECT_FALSE(flowfc::tet_contains(t, V(0.5, 0.5, 0.1), &boundary));  // l0 = -0.1
  EXPECT_FALSE(boundary);
  // On a face (l0 = 0), on an edge, on a vertex: inside and on the boundary.
  for (const V& p : {V(0.2, 0.3, 0.5), V(0.5, 0.5, 0), V(0, 0, 1)}) {
    EXPECT_TRUE(flowfc::tet_contains(t, p, &boundary)) << p.transpose();
    EXPECT_TRUE(boundary) << p.transpose();
  }
  // Just beyond the tolerance is outside, just within it inside.
  EXPECT_FALSE(flowfc::tet_contains(t, V(-3 * flowfc::kContainmentTolerance, 0.2, 0.2)));
  EXPECT_TRUE(flowfc::tet_contains(t, V(-0.5 * flowfc::kContainmentTolerance, 0.2, 0.2)));
  // The mesh path gives the same answer.
  const Mesh m = single_cell(CellType::Tetra, {t[0], t[1], t[2], t[3]});
  EXPECT_TRUE(cell_contains(m, 0, V(0.1, 0.2, 0.3)).inside);
  EXPECT_TRUE(cell_contains(m, 0, V(0.2, 0.3, 0.5)).on_boundary);
}

TEST(FlowCells, ZeroVolumeTetContainsNothing) {
  const std::array<V, 4> flat{V(0, 0, 0), V(1, 0, 0), V(0, 1, 0), V(1, 1, 0)};
  EXPECT_TRUE(std::isnan(flowfc::tet_barycentric(flat, V(0.2, 0.2, 0))[0]));
  EXPECT_FALSE(flowfc::tet_contains(flat, V(0.2, 0.2, 0)));
}

TEST(FlowCells, BoxHexahedronAndVoxel) {
  const std::vector<V> h = box_hex(V(0, 0, 0), V(2, 1, 3));
  const Mesh hex = single_cell(CellType::Hexahedron, h);
  EXPECT_TRUE(cell_contains(hex, 0, V(1, 0.5, 1.5)).inside);
  EXPECT_FALSE(cell_contains(hex, 0, V(1, 0.5, 1.5)).on_boundary);
  EXPECT_FALSE(cell_contains(hex, 0, V(2.001, 0.5, 1.5)).inside);
  EXPECT_TRUE(cell_contains(hex, 0, V(2, 0.5, 1.5)).on_boundary);  // a face
  EXPECT_TRUE(cell_contains(hex, 0, V(2, 1, 3)).on_boundary);      // a vertex
  // The same box as a voxel (points x fastest).
  const Mesh vox = single_cell(CellType::Voxel, {h[0], h[1], h[3], h[2], h[4], h[5], h[7], h[6]});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.2, 1.2);
  for (int i = 0; i < 200; ++i) {
    const V p(2 * u(rng), u(rng), 3 * u(rng));
    const bool expected = p.x() >= 0 && p.x() <= 2 && p.y() >= 0 && p.y() <= 1 && p.z() >= 0 && p.z() <= 3;
    EXPECT_EQ(cell_contains(hex, 0, p).inside, expected) << p.transpose();
    EXPECT_EQ(cell_contains(vox, 0, p).inside, expected) << p.transpose();
  }
}

TEST(FlowCells, NonPlanarHexahedronByNewton) {
  std::vector<V> h = box_hex(V(0, 0, 0), V(1, 1, 1));
  h[6] = V(1.3, 1.2, 1.25);  // the faces through corner 6 become bilinear (non-planar)
  h[1] = V(1.1, -0.1, 0.05);
  const Mesh m = single_cell(CellType::Hexahedron, h);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> inner(0.02, 0.98);
  for (int i = 0; i < 100; ++i) {
    const double r = inner(rng), s = inner(rng), t = inner(rng);
    const auto c = cell_contains(m, 0, trilinear(h, r, s, t));
    EXPECT_TRUE(c.inside && !c.on_boundary) << r << " " << s << " " << t;
  }
  // Parametric points just outside a face map outside; points on a bilinear face are on the boundary.
  EXPECT_FALSE(cell_contains(m, 0, trilinear(h, 1.02, 0.6, 0.7)).inside);
  EXPECT_FALSE(cell_contains(m, 0, trilinear(h, 0.4, 0.5, 1.03)).inside);
  const auto on_face = cell_contains(m, 0, trilinear(h, 1.0, 0.6, 0.7));
  EXPECT_TRUE(on_face.inside);
  EXPECT_TRUE(on_face.on_boundary);
}

TEST(FlowCells, WedgeAndPyramid) {
  // Wedge: triangle (0,0,0) (2,0,0) (0,1,0) extruded to z = 1, with a tilted top.
  const Mesh w = single_cell(CellType::Wedge, {V(0, 0, 0), V(2, 0, 0), V(0, 1, 0), V(0, 0, 1), V(2, 0, 1.5), V(0, 1, 1)});
  EXPECT_TRUE(cell_contains(w, 0, V(0.4, 0.3, 0.5)).inside);   // r = 0.2, s = 0.3
  EXPECT_FALSE(cell_contains(w, 0, V(1.2, 0.6, 0.5)).inside);  // r + s = 1.2
  EXPECT_FALSE(cell_contains(w, 0, V(0.4, 0.3, 1.2)).inside);  // above the top
  EXPECT_TRUE(cell_contains(w, 0, V(1.0, 0.5, 0.5)).on_boundary);  // on the quad face r + s = 1
  // Pyramid: unit square base, apex (0.5, 0.5, 1): the cross-section at height z is [z/2, 1 - z/2]^2.
  const Mesh p = single_cell(CellType::Pyramid, {V(0, 0, 0), V(1, 0, 0), V(1, 1, 0), V(0, 1, 0), V(0.5, 0.5, 1)});
  EXPECT_TRUE(cell_contains(p, 0, V(0.5, 0.5, 0.5)).inside);
  EXPECT_TRUE(cell_contains(p, 0, V(0.3, 0.7, 0.5)).inside);
  EXPECT_FALSE(cell_contains(p, 0, V(0.2, 0.5, 0.5)).inside);
  EXPECT_FALSE(cell_contains(p, 0, V(0.5, 0.5, -0.01)).inside);
  EXPECT_TRUE(cell_contains(p, 0, V(0.25, 0.5, 0.5)).on_boundary);
  EXPECT_TRUE(cell_contains(p, 0, V(0.5, 0.5, 0.0)).on_boundary);
}

TEST(FlowCells, DecompositionVolumesAndContainment) {
  // Every cell type: the tetrahedra fill the cell (volumes add up; planar faces) and a random
  // point lies in some tetrahedron exactly when the cell contains it (away from the boundary).
  std::vector<V> par = box_hex(V(0, 0, 0), V(1, 1, 1));
  Eigen::Matrix3d a;
  a << 1.0, 0.3, 0.1, 0.0, 0.8, 0.2, 0.1, 0.0, 1.2;  // an affine map: planar faces
  for (auto& q : par) q = a * q + V(0.5, -0.2, 0.1);
  const std::vector<std::pair<Mesh, double>> cases = {
      {single_cell(CellType::Hexahedron, par), std::abs(a.determinant())},
      {single_cell(CellType::Wedge, {V(0, 0, 0), V(2, 0, 0), V(0, 1, 0), V(0, 0, 1), V(2, 0, 1), V(0, 1, 1)}), 1.0},
      {single_cell(CellType::Pyramid, {V(0, 0, 0), V(1, 0, 0), V(1, 1, 0), V(0, 1, 0), V(0.5, 0.5, 1)}), 1.0 / 3},
  };
  const std::size_t expected_tets[] = {12, 8, 6};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.5, 2.5);
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Mesh& m = cases[k].first;
    const auto tets = flowfc::decompose_into_tets(m, "test");
    ASSERT_EQ(tets.size(), expected_tets[k]);
    double volume = 0;
    for (const auto& t : tets) volume += tet_volume(t.corners);
    EXPECT_NEAR(volume, cases[k].second, 1e-12) << k;
    for (int i = 0; i < 500; ++i) {
      const V p(u(rng), u(rng), u(rng));
      const auto c = cell_contains(m, 0, p);
      bool in_tet = false;
      for (const auto& t : tets) in_tet = in_tet || flowfc::tet_contains(t.corners, p);
      if (!c.on_boundary) {
        EXPECT_EQ(c.inside, in_tet) << k << ": " << p.transpose();
      }
    }
  }
}

TEST(FlowCells, DecompositionConformsAcrossASharedFace) {
  // Two hexahedra sharing the face x = 1, listed so that each sees the face's points in a different
  // order; the shared face's smallest index (here point 1) decides the diagonal for both.
  Mesh m;
  const std::vector<V> left = box_hex(V(0, 0, 0), V(1, 1, 1)), right = box_hex(V(1, 0, 0), V(2, 1, 1));
  m.points = {left[0], left[1], left[2], left[3], left[4], left[5], left[6], left[7], right[1], right[2], right[5], right[6]};
  m.points[6] += V(0.05, 0.1, -0.05);  // a non-planar shared face
  m.cell_types = {CellType::Hexahedron, CellType::Hexahedron};
  m.connectivity = {0, 1, 2, 3, 4, 5, 6, 7, /* right: */ 1, 8, 9, 2, 5, 10, 11, 6};
  m.cell_offsets = {0, 8, 16};
  const auto tets = flowfc::decompose_into_tets(m, "test");
  ASSERT_EQ(tets.size(), 24u);
  // The triangles of each cell on the shared face {1, 2, 5, 6}.
  const std::set<std::size_t> shared = {1, 2, 5, 6};
  auto index_of = [&](const V& p) {
    for (std::size_t i = 0; i < m.points.size(); ++i)
      if ((m.points[i] - p).norm() == 0) return i;
    return std::size_t(-1);
  };
  std::set<std::set<std::size_t>> faces[2];
  for (const auto& t : tets) {
    std::set<std::size_t> tri;
    for (const auto& c : t.corners)
      if (shared.count(index_of(c))) tri.insert(index_of(c));
    if (tri.size() == 3) faces[t.cell].insert(tri);
  }
  EXPECT_EQ(faces[0].size(), 2u);
  EXPECT_EQ(faces[0], faces[1]);
  // The diagonal through the smallest index, point 1: triangles {1, 2, 6} and {1, 5, 6}... both contain 1.
  for (const auto& tri : faces[0]) EXPECT_TRUE(tri.count(1)) << "diagonal not through the smallest index";
}

TEST(FlowCells, RepeatedPointsGiveNoTetrahedraAndAreNeverLocated) {
  Mesh m = single_cell(CellType::Hexahedron, box_hex(V(0, 0, 0), V(1, 1, 1)));
  m.connectivity[7] = 4;  // a hexahedron with a repeated point (a collapsed corner)
  EXPECT_TRUE(flowfc::has_repeated_points(m, 0));
  EXPECT_TRUE(flowfc::decompose_into_tets(m, "test").empty());
  EXPECT_FALSE(cell_contains(m, 0, V(0.5, 0.5, 0.5)).inside);
  EXPECT_EQ(flowfc::degenerate_cell_count(m), 1u);
}

TEST(FlowCells, IndexOutOfRangeNamesTheSource) {
  Mesh m = single_cell(CellType::Tetra, {V(0, 0, 0), V(1, 0, 0), V(0, 1, 0), V(0, 0, 1)});
  m.connectivity[2] = 9;
  try {
    flowfc::decompose_into_tets(m, "mesh.vtu");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mesh.vtu"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("9"), std::string::npos) << e.what();
  }
}

TEST(FlowCells, CurvilinearCellsAreHexahedra) {
  Mesh m;
  m.structured_dims = {3, 2, 2};
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 3; ++i) m.points.push_back(V(i, j, k));
  ASSERT_EQ(m.cell_count(), 2u);
  EXPECT_EQ(flowfc::cell_type(m, 1), CellType::Hexahedron);
  EXPECT_TRUE(cell_contains(m, 0, V(0.5, 0.5, 0.5)).inside);
  EXPECT_FALSE(cell_contains(m, 0, V(1.5, 0.5, 0.5)).inside);
  EXPECT_TRUE(cell_contains(m, 1, V(1.5, 0.5, 0.5)).inside);
  EXPECT_EQ(flowfc::decompose_into_tets(m, "test").size(), 24u);
}

}  // namespace fcv::test::cells_test
