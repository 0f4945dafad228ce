// The redirection table (accelerated/flowfc/redirection_table.h; thesis §4.3, TECHNIQUES.md §3)
// against the exact reference locator (reference/flowfc/resample.h locate_voxels_reference):
// fresh random jittered procedural meshes (bound: no voxel in another cell, at ties or away from
// them: both use tet_contains and the smallest-ID rule), voxel centres exactly on the vertices,
// edges and faces of a hand-built lattice (every tie resolved to the smallest ID, checked against
// a brute-force minimum over all tetrahedra), outside voxels and holes (kOutsideCell),
// determinism at 1 and 2 threads, the span rasterizer against the per-voxel one (the same
// table, on meshes and on random slivers down to the quality threshold), degenerate tetrahedra,
// and cell_at.
#include "accelerated/flowfc/redirection_table.h"
#include "core/error.h"
#include "datasets/procedural.h"
#include "reference/flowfc/resample.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

namespace fcv::flowfc {
namespace {

Mesh procedural_flow(int cells, int seed, double jitter, const std::string& cell = "tet") {
  const Dataset d = make_procedural("flow", {{"cells", std::to_string(cells)}, {"jitter", std::to_string(jitter)},
                                             {"seed", std::to_string(seed)}, {"cell", cell}}, "test");
  return *d.mesh();
}

// The cube [0, n h]^3 as n^3 cubes of side h, each split into the 6 Kuhn tetrahedra around its
// main diagonal (000 -> 111 through one axis permutation each): conforming across cubes.
Mesh kuhn_lattice(int n, double h) {
  Mesh m;
  auto id = [n](int i, int j, int k) { return std::int64_t((k * (n + 1) + j) * (n + 1) + i); };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) m.points.emplace_back(i * h, j * h, k * h);
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& p : perms) {
          std::array<int, 3> v{i, j, k};
          m.connectivity.push_back(id(v[0], v[1], v[2]));
          for (int s = 0; s < 3; ++s) {
            ++v[std::size_t(p[s])];
            m.connectivity.push_back(id(v[0], v[1], v[2]));
          }
          m.cell_types.push_back(CellType::Tetra);
          m.cell_offsets.push_back(std::int64_t(m.connectivity.size()));
        }
  return m;
}

VoxelGrid geometry(std::array<int, 3> dims, std::array<double, 3> origin, double spacing) {
  VoxelGrid g;
  g.dims = dims;
  g.origin = origin;
  g.spacing = {spacing, spacing, spacing};
  return g;
}

struct CellComparison {
  std::size_t off_tie = 0, at_tie = 0, ties = 0, inside = 0;
};
CellComparison compare(const VoxelGrid& reference, const std::vector<std::int32_t>& cells) {
  CellComparison c;
  EXPECT_EQ(reference.cell.size(), cells.size());
  for (std::size_t v = 0; v < cells.size(); ++v) {
    const bool tie = v < reference.tie.size() && reference.tie[v];
    c.ties += tie;
    c.inside += reference.cell[v] != kOutsideCell;
    if (reference.cell[v] != cells[v]) ++(tie ? c.at_tie : c.off_tie);
  }
  return c;
}

VoxelGrid reference_grid(const Mesh& mesh, const VoxelGrid& g) {
  VoxelGrid r = g;
  locate_voxels_reference(mesh, r, 2, "test");
  return r;
}

TEST(FlowRedirectionTable, EqualsTheReferenceOnRandomJitteredMeshes) {
  std::mt19937 rng(1707);
  for (int trial = 0; trial < 3; ++trial) {
    const int seed = int(rng() % 100000), cells = 600 + int(rng() % 2400);
    SCOPED_TRACE("seed " + std::to_string(seed) + " cells " + std::to_string(cells));
    const Mesh mesh = procedural_flow(cells, seed, 0.35);
    const VoxelGrid g = grid_over(mesh, 32, "test");
    const VoxelGrid ref = reference_grid(mesh, g);
    for (TetRaster method : {TetRaster::PerVoxel, TetRaster::Span}) {
      const RedirectionTable t(mesh, g, 2, "test", method);
      const CellComparison c = compare(ref, t.cells);
      EXPECT_EQ(c.off_tie, 0u);
      EXPECT_EQ(c.at_tie, 0u);  // the same tie rule: the smallest ID among the containing tetrahedra
      EXPECT_GT(c.inside, g.voxels() / 2);
      EXPECT_EQ(t.counters.tets, mesh.cell_count());
    }
    // Negative control: another seed's mesh puts many voxels in other cells.
    const RedirectionTable other(procedural_flow(cells, seed + 1, 0.35), g, 2, "test");
    EXPECT_GT(compare(ref, other.cells).off_tie, g.voxels() / 10);
  }
}

// Centres on the lattice's vertices, edges, face centres and cube centres (spacing h/2, exact in
// binary; the face and cube centres lie on the Kuhn diagonals): nearly all lie on shared faces; each takes the smallest ID of the tetrahedra that contain it
// (brute force over all of them), as the reference does.
TEST(FlowRedirectionTable, FaceTiesResolveToTheSmallestCellId) {
  const int n = 4;
  const double h = 0.25;
  const Mesh mesh = kuhn_lattice(n, h);
  const VoxelGrid g = geometry({2 * n + 1, 2 * n + 1, 2 * n + 1}, {0, 0, 0}, h / 2);
  const std::vector<CellTet> tets = decompose_into_tets(mesh, "test");
  const RedirectionTable table(tets, g, 2);
  const RedirectionTable spans(tets, g, 2, TetRaster::Span);
  const VoxelGrid ref = reference_grid(mesh, g);
  std::size_t multiple = 0;
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i) {
        const auto c = g.centre(i, j, k);
        const Eigen::Vector3d p(c[0], c[1], c[2]);
        std::int32_t smallest = kOutsideCell;
        int containing = 0;
        for (const CellTet& t : tets)
          if (tet_contains(t.corners, p)) {
            ++containing;
            if (smallest == kOutsideCell || t.cell < smallest) smallest = t.cell;
          }
        multiple += containing > 1;
        const std::size_t v = g.index(i, j, k);
        ASSERT_EQ(table.cells[v], smallest) << i << " " << j << " " << k;
        ASSERT_EQ(spans.cells[v], smallest) << i << " " << j << " " << k;
        ASSERT_EQ(ref.cell[v], smallest) << i << " " << j << " " << k;
        if (containing > 1) {
          EXPECT_TRUE(ref.tie[v]);
        }
      }
  EXPECT_GT(multiple, 9 * g.voxels() / 10);  // nearly every centre is on a shared face, edge or vertex
  // The order of the tetrahedra does not matter.
  const std::vector<CellTet> reversed(tets.rbegin(), tets.rend());
  EXPECT_EQ(RedirectionTable(reversed, g, 2).cells, table.cells);
  EXPECT_EQ(RedirectionTable(reversed, g, 2, TetRaster::Span).cells, table.cells);
}

TEST(FlowRedirectionTable, OutsideVoxelsAndHolesAreOutsideCell) {
  const Mesh full = procedural_flow(2000, 77, 0.3);
  const VoxelGrid inner = grid_over(full, 24, "test");
  // A grid twice as large around the mesh: the centres beyond its bounds are outside.
  VoxelGrid wide = inner;
  for (std::size_t a = 0; a < 3; ++a) {
    wide.dims[a] = 2 * inner.dims[a];
    wide.origin[a] -= (inner.dims[a] / 2) * inner.spacing[a];
  }
  const auto bounds = full.bounds();
  const RedirectionTable t(full, wide, 2, "test", TetRaster::Span);
  std::size_t outside = 0;
  for (int k = 0; k < wide.dims[2]; ++k)
    for (int j = 0; j < wide.dims[1]; ++j)
      for (int i = 0; i < wide.dims[0]; ++i) {
        const auto c = wide.centre(i, j, k);
        bool beyond = false;
        for (int a = 0; a < 3; ++a) beyond |= c[std::size_t(a)] < bounds[0][a] - 1e-9 || c[std::size_t(a)] > bounds[1][a] + 1e-9;
        if (beyond) {
          ++outside;
          ASSERT_EQ(t.cells[wide.index(i, j, k)], kOutsideCell);
        }
      }
  EXPECT_GT(outside, wide.voxels() / 2);
  EXPECT_EQ(compare(reference_grid(full, wide), t.cells).off_tie, 0u);

  // A hole: the cells whose first point lies in a ball about the centre removed.
  const Eigen::Vector3d centre = 0.5 * (bounds[0] + bounds[1]);
  const double radius = 0.25 * (bounds[1] - bounds[0]).minCoeff();
  Mesh holed;
  holed.points = full.points;
  std::vector<bool> removed(full.cell_count());
  for (std::size_t c = 0; c < full.cell_count(); ++c) {
    const auto first = std::size_t(full.cell_offsets[c]), last = std::size_t(full.cell_offsets[c + 1]);
    removed[c] = (full.points[std::size_t(full.connectivity[first])] - centre).norm() < radius;
    if (removed[c]) continue;
    holed.connectivity.insert(holed.connectivity.end(), full.connectivity.begin() + long(first), full.connectivity.begin() + long(last));
    holed.cell_types.push_back(full.cell_types[c]);
    holed.cell_offsets.push_back(std::int64_t(holed.connectivity.size()));
  }
  ASSERT_LT(holed.cell_count(), full.cell_count());
  const VoxelGrid ref = reference_grid(holed, inner);
  const VoxelGrid full_ref = reference_grid(full, inner);
  for (TetRaster method : {TetRaster::PerVoxel, TetRaster::Span}) {
    const RedirectionTable h(holed, inner, 2, "test", method);
    EXPECT_EQ(compare(ref, h.cells).off_tie, 0u);
    std::size_t in_hole = 0;
    for (std::size_t v = 0; v < h.cells.size(); ++v)
      if (full_ref.cell[v] != kOutsideCell && removed[std::size_t(full_ref.cell[v])] && !full_ref.tie[v]) {
        ++in_hole;
        EXPECT_EQ(h.cells[v], kOutsideCell);
      }
    EXPECT_GT(in_hole, 20u);
  }
}

TEST(FlowRedirectionTable, BitIdenticalAtOneAndTwoThreads) {
  const Mesh mesh = procedural_flow(3000, 4242, 0.4);
  VoxelGrid g = grid_over(mesh, 37, "test");  // z not a multiple of the slab height
  for (TetRaster method : {TetRaster::PerVoxel, TetRaster::Span}) {
    const RedirectionTable one(mesh, g, 1, "test", method), two(mesh, g, 2, "test", method);
    EXPECT_EQ(one.cells, two.cells);
    EXPECT_EQ(one.counters.voxel_tests, two.counters.voxel_tests);
  }
}

// Both rasterizers on hexahedral meshes (12 tetrahedra per cell, centroid corners) and finer
// grids: the same table; spans test far fewer centres.
TEST(FlowRedirectionTable, SpansEqualPerVoxelTestsWithFewerTests) {
  for (int seed : {5, 6}) {
    const Mesh mesh = procedural_flow(1500, seed, 0.3, seed % 2 ? "tet" : "hex");
    const VoxelGrid g = grid_over(mesh, 64, "test");
    const RedirectionTable per_voxel(mesh, g, 2, "test"), spans(mesh, g, 2, "test", TetRaster::Span);
    EXPECT_EQ(per_voxel.cells, spans.cells);
    EXPECT_LT(spans.counters.voxel_tests * 3, per_voxel.counters.voxel_tests);
    EXPECT_GT(spans.counters.voxels_untested, g.voxels() / 4);
    EXPECT_EQ(spans.counters.fallback_tets, 0u);
  }
}

// Random tetrahedra flattened to shape qualities from 1 down to below kSpanMinQuality, some with
// faces through voxel centres: the span rasterizer (or its per-voxel fallback below the
// threshold) gives the per-voxel table; a zero-volume tetrahedron covers nothing.
TEST(FlowRedirectionTable, SliversAndDegenerateTetrahedra) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(0, 1);
  const VoxelGrid g = geometry({32, 32, 32}, {0.5 / 32, 0.5 / 32, 0.5 / 32}, 1.0 / 32);
  std::vector<CellTet> tets;
  for (int n = 0; n < 300; ++n) {
    CellTet t;
    const Eigen::Vector3d base(0.1 + 0.8 * u(rng), 0.1 + 0.8 * u(rng), 0.1 + 0.8 * u(rng));
    const double size = 0.05 + 0.2 * u(rng);
    for (int c = 0; c < 3; ++c) t.corners[std::size_t(c)] = base + size * Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    if (n % 5 == 0)  // snap a face's corners onto voxel centres: faces through centres
      for (int c = 0; c < 3; ++c)
        for (int a = 0; a < 3; ++a) t.corners[std::size_t(c)][a] = (std::floor(t.corners[std::size_t(c)][a] * 32) + 0.5) / 32;
    const Eigen::Vector3d normal = (t.corners[1] - t.corners[0]).cross(t.corners[2] - t.corners[0]).normalized();
    const double height = size * (n % 2 ? 0.2 + 0.6 * u(rng) : std::pow(10.0, -7.0 * u(rng)));  // half slivers, qualities to ~1e-7
    t.corners[3] = (t.corners[0] + t.corners[1] + t.corners[2]) / 3 + height * normal;
    t.cell = n;
    tets.push_back(t);
  }
  CellTet flat = tets[0];
  flat.corners[3] = (flat.corners[0] + flat.corners[1]) / 2;  // zero volume
  flat.cell = 1000;
  tets.push_back(flat);
  const RedirectionTable per_voxel(tets, g, 2), spans(tets, g, 2, TetRaster::Span);
  EXPECT_EQ(per_voxel.cells, spans.cells);
  EXPECT_GT(spans.counters.fallback_tets, 0u);
  EXPECT_LT(spans.counters.fallback_tets, tets.size() / 2);
  std::size_t covered = 0;
  for (std::int32_t c : per_voxel.cells) {
    EXPECT_NE(c, 1000);
    covered += c != kOutsideCell;
  }
  EXPECT_GT(covered, 500u);
  EXPECT_GT(spans.counters.voxels_untested, 100u);
  const RedirectionTable only_flat(std::vector<CellTet>{flat}, g, 2, TetRaster::Span);
  for (std::int32_t c : only_flat.cells) EXPECT_EQ(c, kOutsideCell);
}

// The parallel decomposition of a mesh of tetrahedra: decompose_into_tets's list, in its order,
// at 1 and 2 threads; a cell repeating a point gives no tetrahedron; a bad index its InputError.
TEST(FlowRedirectionTable, ParallelDecompositionEqualsTheReferenceDecomposition) {
  Mesh mesh = procedural_flow(3000, 8, 0.3);
  mesh.connectivity[std::size_t(mesh.cell_offsets[17]) + 2] = mesh.connectivity[std::size_t(mesh.cell_offsets[17])];
  const std::vector<CellTet> expected = decompose_into_tets(mesh, "test");
  ASSERT_EQ(expected.size(), mesh.cell_count() - 1);
  for (int threads : {1, 2}) {
    const std::vector<CellTet> got = decompose_for_table(mesh, "test", threads);
    ASSERT_EQ(got.size(), expected.size());
    for (std::size_t t = 0; t < got.size(); ++t) {
      ASSERT_EQ(got[t].cell, expected[t].cell);
      for (std::size_t c = 0; c < 4; ++c) ASSERT_EQ(got[t].corners[c], expected[t].corners[c]);
    }
  }
  mesh.connectivity[5] = std::int64_t(mesh.points.size());
  EXPECT_THROW(decompose_for_table(mesh, "bad.vtu", 2), InputError);
}

TEST(FlowRedirectionTable, CellAtReadsTheNearestVoxel) {
  const Mesh mesh = kuhn_lattice(2, 0.5);  // the unit cube, 48 tetrahedra
  const VoxelGrid g = geometry({8, 8, 8}, {1.0 / 16, 1.0 / 16, 1.0 / 16}, 1.0 / 8);
  const RedirectionTable t(mesh, g, 1, "test");
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int n = 0; n < 200; ++n) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const int i = std::min(7, int(p[0] * 8)), j = std::min(7, int(p[1] * 8)), k = std::min(7, int(p[2] * 8));
    EXPECT_EQ(t.cell_at(p), t.cells[g.index(i, j, k)]);
  }
  // Voxel (0, 0, 0)'s centre (1/16, 1/16, 1/16) lies on the main diagonal of the first cube,
  // shared by its six tetrahedra: the smallest ID, 0.
  EXPECT_EQ(t.cell_at({0.06, 0.07, 0.05}), 0);
  EXPECT_EQ(t.cell_at({-0.2, 0.5, 0.5}), kOutsideCell);
  EXPECT_EQ(t.cell_at({0.5, 0.5, 1.2}), kOutsideCell);
  EXPECT_EQ(t.cell_at({std::nan(""), 0.5, 0.5}), kOutsideCell);
  EXPECT_EQ(t.bytes(), g.voxels() * 4);
}

}  // namespace
}  // namespace fcv::flowfc
