// The flowfc resampling peers (accelerated/flowfc/embree_peer.cpp, vtk_probe_peer.cpp) against the
// exact reference locator (resample.h locate_voxels_reference) on small procedural flows
// (datasets/flow_fields.h): the cell per voxel away from the reference's face ties, the arrays
// looked up through it, and the grids at 1 and 2 threads.
//   embree-bvh tests every candidate with the reference's own cell test and keeps the smallest ID:
//     its grid must equal the reference's voxel for voxel, ties included, at any thread count.
//   vtk-probe and vtk-resample-to-image run VTK's image probe (vtkProbeFilter::ProbePointsImageData):
//     in parallel over the cells, each cell writes its ID to the voxel centres its EvaluatePosition
//     accepts (vtkTetra: barycentric coordinates down to -1e-3), the last writer wins. So at 1
//     thread a voxel holds the largest ID VTK accepts there (checked voxel by voxel against VTK's
//     own cell test); where that differs from the reference, VTK's tetrahedron holds the centre
//     within the band, at most kVtkMismatchMax of the voxels (measured 0.93 % on the tetrahedra,
//     0 on the hexahedra). At 2 threads the writes to a voxel that two cells accept race: the grid
//     may differ from the 1-thread one there and only there (measured: 1 voxel of 3456 in about
//     1 run of 4 under load, of the 56 (1.6 %) such voxels on the tetrahedra; the hexahedra have
//     none, so their grids are the same at any thread count).
#include "core/error.h"
#include "core/registry.h"
#include "core/scene.h"
#include "reference/flowfc/flow_cells.h"
#include "reference/flowfc/flowfc_scene.h"
#include "reference/flowfc/resample.h"
#include "datasets/vtk_mesh.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <vtkCell.h>
#include <vtkGenericCell.h>
#include <vtkNew.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace fcv::test::flowfc_peer_test {
namespace {

using nlohmann::json;

// The conformance cases' flows (reference/flowfc/technique.cpp): jittered tetrahedra, jittered hexahedra.
const std::string kTets = "flow:cells=3000,field=rotation,jitter=0.3,seed=3";
const std::string kHexes = "flow:cells=2000,field=abc,cell=hex,jitter=0.3,seed=5";
constexpr int kGrid = 24;
// VTK's probe: voxels in another cell than the reference's, away from ties (measured 0.0093 on
// kTets at grid 24: the voxels within VTK's band of a face), and VTK's parametric tolerance
// (vtkTetra::EvaluatePosition accepts coordinates >= -1e-3).
constexpr double kVtkMismatchMax = 0.02;
constexpr double kVtkTetraTolerance = 1e-3;

// The smallest barycentric coordinate of p in the tetrahedral cell `cell`.
double min_barycentric(const Mesh& mesh, std::size_t cell, const std::array<double, 3>& p) {
  const auto c = flowfc::cell_points(mesh, cell);
  Eigen::Matrix3d m;
  m << c[1] - c[0], c[2] - c[0], c[3] - c[0];
  const Eigen::Vector3d l = m.inverse() * (Eigen::Vector3d(p[0], p[1], p[2]) - c[0]);
  return std::min({l[0], l[1], l[2], 1 - l[0] - l[1] - l[2]});
}

Scene resample_scene(const std::string& dataset, int grid = kGrid) {
  const json j = {{"technique", "flowfc"},
                  {"mode", "resample"},
                  {"dataset", dataset},
                  {"grid", grid},
                  {"lookup", {"velocity", "pressure"}},
                  {"brushes", {{"brushes", json::array({{{"type", "range"}, {"axis", "pressure"}, {"range", {0.1, 0.3}}, {"smooth", 20}}})}}}};
  return Scene::parse(j, "peer.json");
}

RenderOutput run_variant(const std::string& name, const Scene& scene, int threads) {
  auto v = VariantRegistry::find("flowfc", name).create();
  v->prepare(scene, RenderSettings{threads});
  return v->render();
}

// The reference's grid: cells and tie flags by the exact locator.
VoxelGrid reference_grid(const Scene& scene) {
  const flowfc::FlowScene fs = flowfc::load_flow_scene(scene);
  VoxelGrid g = flowfc::grid_over(*fs.mesh, fs.longest_side, fs.file);
  flowfc::locate_voxels_reference(*fs.mesh, g, 2, fs.file);
  return g;
}

struct Mismatch {
  std::size_t off_tie = 0, at_tie = 0, ties = 0, inside = 0;
};
Mismatch mismatch(const VoxelGrid& ref, const VoxelGrid& got) {
  Mismatch m;
  EXPECT_EQ(ref.dims, got.dims);
  EXPECT_EQ(ref.cell.size(), got.cell.size());
  for (std::size_t v = 0; v < std::min(ref.cell.size(), got.cell.size()); ++v) {
    const bool tie = ref.tie.size() == ref.cell.size() && ref.tie[v];
    m.ties += tie;
    m.inside += ref.cell[v] != kOutsideCell;
    if (ref.cell[v] != got.cell[v]) ++(tie ? m.at_tie : m.off_tie);
  }
  return m;
}

// The cells VTK's image probe accepts at each voxel centre, ascending (the rule of
// vtkProbeFilter::ProbeImagePointsInCell: the centres within the cell's bounding box whose
// EvaluatePosition says inside, at a distance^2 <= 1e-6 of the cell's diagonal^2).
std::vector<std::vector<int>> vtk_accepting_cells(const Mesh& mesh, const VoxelGrid& g) {
  const auto source = mesh_to_vtk(mesh);
  std::vector<std::vector<int>> accepting(g.voxels());
  vtkNew<vtkGenericCell> cell;
  std::vector<double> weights(std::size_t(source->GetMaxCellSize()));
  for (vtkIdType c = 0; c < source->GetNumberOfCells(); ++c) {
    source->GetCell(c, cell);
    double b[6];
    cell->GetBounds(b);
    std::array<int, 3> lo{}, hi{};
    for (std::size_t a = 0; a < 3; ++a) {
      lo[a] = std::max(0, int(std::ceil((b[2 * a] - g.origin[a]) / g.spacing[a])));
      hi[a] = std::min(g.dims[a] - 1, int(std::floor((b[2 * a + 1] - g.origin[a]) / g.spacing[a])));
    }
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i) {
          double x[3] = {g.origin[0] + i * g.spacing[0], g.origin[1] + j * g.spacing[1], g.origin[2] + k * g.spacing[2]};
          double pcoords[3], dist2 = 0;
          int sub = 0;
          if (cell->EvaluatePosition(x, nullptr, sub, pcoords, dist2, weights.data()) == 1 && dist2 <= 1e-6 * cell->GetLength2())
            accepting[g.index(i, j, k)].push_back(int(c));
        }
  }
  return accepting;
}

TEST(FlowfcPeer, EmbreeBvhFindsTheReferencesCellEverywhere) {
  for (const std::string& ds : {kTets, kHexes}) {
    const Scene scene = resample_scene(ds);
    const VoxelGrid ref = reference_grid(scene);
    const RenderOutput out = run_variant("embree-bvh", scene, 1);
    const Mismatch m = mismatch(ref, out.grid);
    EXPECT_GT(m.inside, ref.voxels() / 2) << ds;  // the case has voxels inside
    EXPECT_EQ(m.off_tie, 0u) << ds;
    EXPECT_EQ(m.at_tie, 0u) << ds << " (the same tie rule: the smallest containing ID)";
    // the arrays by lookup through the cell: the reference's lookup on the reference's cells
    VoxelGrid looked = ref;
    const flowfc::FlowScene fs = flowfc::load_flow_scene(scene);
    flowfc::lookup_arrays(*fs.mesh, fs.lookup, flowfc::doi_per_cell_blocked(fs, 1), looked, 1, fs.file);
    ASSERT_EQ(out.grid.arrays.size(), looked.arrays.size());
    for (std::size_t a = 0; a < looked.arrays.size(); ++a) {
      EXPECT_EQ(out.grid.arrays[a].name, looked.arrays[a].name);
      const auto& x = out.grid.arrays[a].values;
      const auto& y = looked.arrays[a].values;
      ASSERT_EQ(x.size(), y.size());
      for (std::size_t i = 0; i < x.size(); ++i) {
        if (std::isnan(x[i]) && std::isnan(y[i])) continue;
        ASSERT_EQ(x[i], y[i]) << looked.arrays[a].name << " value " << i;
      }
    }
    EXPECT_NE(out.grid.find("doi"), nullptr);
    EXPECT_GT(out.counters.at("locator_build_ms"), 0);
    EXPECT_GT(out.counters.at("locator_bytes"), 0);
  }
}

TEST(FlowfcPeer, EmbreeBvhIsTheSameAtOneAndTwoThreads) {
  const Scene scene = resample_scene(kTets);
  const RenderOutput one = run_variant("embree-bvh", scene, 1), two = run_variant("embree-bvh", scene, 2);
  EXPECT_EQ(one.grid.cell, two.grid.cell);
  EXPECT_EQ(one.counters.at("candidate_tests"), two.counters.at("candidate_tests"));
}

TEST(FlowfcPeer, VtkPeersAgreeWithTheReferenceAwayFromTies) {
  for (const std::string& ds : {kTets, kHexes}) {
    const Scene scene = resample_scene(ds);
    const VoxelGrid ref = reference_grid(scene);
    const flowfc::FlowScene fs = flowfc::load_flow_scene(scene);
    const std::vector<std::vector<int>> accepting = vtk_accepting_cells(*fs.mesh, ref);
    const std::size_t ambiguous = std::size_t(std::count_if(accepting.begin(), accepting.end(), [](const auto& a) { return a.size() > 1; }));
    RecordProperty(std::string("vtk_ambiguous_voxels_") + (ds == kTets ? "tets" : "hexes"), std::to_string(ambiguous));
    for (const std::string variant : {"vtk-probe", "vtk-resample-to-image"}) {
      SCOPED_TRACE(variant + " on " + ds);
      const RenderOutput one = run_variant(variant, scene, 1);
      const Mismatch m = mismatch(ref, one.grid);
      const double off = double(m.off_tie) / double(ref.voxels());
      RecordProperty(variant + "_off_tie_mismatch_" + std::string(ds == kTets ? "tets" : "hexes"), std::to_string(off));
      EXPECT_LE(off, kVtkMismatchMax) << m.off_tie << " of " << ref.voxels() << " voxels (ties: " << m.ties << ", differing there " << m.at_tie
                                      << ")";
      EXPECT_FALSE(one.code_path.empty());
      // 1 thread: the cells are written in ID order, so each voxel holds the last (largest) cell VTK accepts there
      ASSERT_EQ(one.grid.cell.size(), accepting.size());
      for (std::size_t v = 0; v < accepting.size(); ++v)
        ASSERT_EQ(one.grid.cell[v], accepting[v].empty() ? kOutsideCell : accepting[v].back()) << "voxel " << v;
      if (ds == kTets) {  // where VTK differs, its tetrahedron holds the centre within VTK's band
        std::size_t checked = 0;
        for (int k = 0; k < ref.dims[2]; ++k)
          for (int j = 0; j < ref.dims[1]; ++j)
            for (int i = 0; i < ref.dims[0]; ++i) {
              const std::size_t v = ref.index(i, j, k);
              if (ref.cell[v] == one.grid.cell[v] || one.grid.cell[v] == kOutsideCell) continue;
              const double l = min_barycentric(*fs.mesh, std::size_t(one.grid.cell[v]), ref.centre(i, j, k));
              EXPECT_LT(l, 0) << "voxel " << v << ": the reference missed a containing cell";
              EXPECT_GE(l, -kVtkTetraTolerance * (1 + 1e-6)) << "voxel " << v;
              ++checked;
            }
        EXPECT_EQ(checked, m.off_tie + m.at_tie);
        EXPECT_GT(ambiguous, 0u);  // the race below has voxels to act on
      }
      // 2 threads: a voxel two cells accept keeps whichever thread wrote last (measured 0 to 1
      // voxel differing from the 1-thread grid, of the 56 ambiguous ones); every other voxel is as at 1 thread
      const RenderOutput two = run_variant(variant, scene, 2);
      EXPECT_EQ(two.counters.at("smp_threads"), 2);
      ASSERT_EQ(two.grid.cell.size(), accepting.size());
      std::size_t differing = 0;
      for (std::size_t v = 0; v < accepting.size(); ++v) {
        if (two.grid.cell[v] == one.grid.cell[v]) continue;
        ++differing;
        EXPECT_GT(accepting[v].size(), 1u) << "voxel " << v << " differs between 1 and 2 threads, but only one cell holds it";
        EXPECT_TRUE(std::binary_search(accepting[v].begin(), accepting[v].end(), two.grid.cell[v])) << "voxel " << v;
      }
      EXPECT_LE(differing, ambiguous);
      RecordProperty(variant + "_thread_differing_" + std::string(ds == kTets ? "tets" : "hexes"), std::to_string(differing));
    }
  }
}

TEST(FlowfcPeer, MismatchCountIsNotBlindNegativeControl) {
  // a blank grid (every voxel outside) and a grid with the cells shifted by one voxel both miss
  // far more than the bounds above
  const Scene scene = resample_scene(kTets);
  const VoxelGrid ref = reference_grid(scene);
  VoxelGrid blank = ref;
  blank.cell.assign(blank.cell.size(), kOutsideCell);
  EXPECT_GT(double(mismatch(ref, blank).off_tie) / double(ref.voxels()), 0.4);
  VoxelGrid shifted = ref;
  for (std::size_t v = 1; v < shifted.cell.size(); ++v) shifted.cell[v] = ref.cell[v - 1];
  EXPECT_GT(double(mismatch(ref, shifted).off_tie) / double(ref.voxels()), 10 * kVtkMismatchMax);
}

}  // namespace
}  // namespace fcv::test::flowfc_peer_test
