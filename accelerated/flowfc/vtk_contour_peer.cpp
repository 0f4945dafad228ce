// The "vtk-flying-edges" peer of flowfc's isosurface mode (thesis §4.4.1, mappings.h; issue 18
// "Peers"): VTK 9.1's vtkFlyingEdges3D surfaces of the same resampled attributes, turned into
// iso voxels by fcv's rule so that the grid metrics compare, and the distance of fcv's iso voxels
// to VTK's surfaces.
//   - prepare (untimed): the grid by the redirection table (span rasterizer, as the fast variants)
//     with the mappings' arrays looked up through it (lookup_mapping_arrays, the blocked DOI);
//     every attribute a surface reads as a vtkImageData of the voxel centres (origin = voxel 0's
//     centre, the grid's spacing), float point scalars, 0 outside the mesh (what vtkProbeFilter
//     and vtkResampleToImage leave there: a VTK user's image of a resampled mesh).
//   - render (timed): per surface (iso-value) one vtkFlyingEdges3D (the image-data contouring
//     filter of VTK; vtkContourFilter delegates image data to it or to synchronized templates),
//     normals, gradients and scalars off (the geometry is all the iso voxels need); its time is
//     vtk_contour_ms. Then the iso voxels: every VTK vertex lies on a grid edge between two voxel
//     centres, and the edge's end with f >= v becomes an iso voxel (mappings.h's rule: x with
//     f(x) >= v next to y with f(y) < v) unless either end is outside the mesh (VTK's surface
//     along the mesh boundary, from the 0 fill: fcv draws none there; "skin"); opacity by the
//     surface's rule (its alpha, or gradient_opacity of |∇f| at the voxel), mixed per voxel in
//     surface order (mix_iso_voxel); output the grid with "iso_alpha" and "iso_surface" as the
//     reference's.
//   - Distances (untimed, in prepare from a run of the same filters: flying edges gives the same
//     surface every run): fcv's iso voxels (iso_voxel_indices on the same grid) against VTK's
//     surface of the same iso-value without its skin triangles (those whose three vertices are
//     all skin; one straddling the wall is kept, it holds a vertex of the true surface), by
//     vtkStaticCellLocator FindClosestPoint: fcv_iso_voxel_distance_mean / _max in world units
//     (each fcv iso voxel has a crossing edge to a neighbour, and VTK a kept vertex on it: at most
//     one voxel spacing; measured 0.42 and 0.99 voxel on the linear temperature at grid 24,
//     tests/flowfc/vtk_part2_peer_test.cpp).
// Threads: vtkFlyingEdges3D runs on vtkSMPTools (set to `threads`, smp_threads); its output is the
// same for any thread count (its passes write by prefix-summed offsets; tested).
// Counters: voxels, surfaces, iso_voxels, vtk_triangles, vtk_skin_triangles (all-skin ones), vtk_contour_ms,
// fcv_iso_voxel_distance_mean, fcv_iso_voxel_distance_max, smp_threads.
#include "accelerated/flowfc/redirection_table.h"
#include "core/error.h"
#include "core/parallel.h"
#include "core/registry.h"
#include "reference/flowfc/flowfc_scene.h"
#include "reference/flowfc/mappings.h"
#include "reference/flowfc/resample.h"

#include <vtkCellArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStaticCellLocator.h>
// vtkSMPTools' Initialize / GetBackend without vtkSMPTools.h (not C++20-clean in VTK 9.1).
#include <SMP/Common/vtkSMPToolsAPI.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace fcv::flowfc {
namespace vtk_contour_detail {

vtk::detail::smp::vtkSMPToolsAPI& vtk_smp() { return vtk::detail::smp::vtkSMPToolsAPI::GetInstance(); }

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// A grid array as VTK image point data: float scalars, 0 at NaN (outside the mesh).
vtkSmartPointer<vtkImageData> image_of(const VoxelGrid& g, const GridArray& a) {
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(g.dims[0], g.dims[1], g.dims[2]);
  image->SetOrigin(g.origin[0], g.origin[1], g.origin[2]);
  image->SetSpacing(g.spacing[0], g.spacing[1], g.spacing[2]);
  auto scalars = vtkSmartPointer<vtkFloatArray>::New();
  scalars->SetName(a.name.c_str());
  scalars->SetNumberOfTuples(vtkIdType(g.voxels()));
  for (std::size_t v = 0; v < g.voxels(); ++v) scalars->SetValue(vtkIdType(v), std::isnan(a.values[v]) ? 0.0f : a.values[v]);
  image->GetPointData()->SetScalars(scalars);
  return image;
}

// One VTK surface of one iso-value: flying edges, normals, gradients and scalars off.
vtkSmartPointer<vtkPolyData> flying_edges(vtkImageData* image, double value) {
  auto fe = vtkSmartPointer<vtkFlyingEdges3D>::New();
  fe->SetInputData(image);
  fe->SetValue(0, value);
  fe->ComputeNormalsOff();
  fe->ComputeGradientsOff();
  fe->ComputeScalarsOff();
  fe->Update();
  vtkSmartPointer<vtkPolyData> out = fe->GetOutput();
  return out;
}

// The iso voxels a VTK vertex at p makes on iso-value `value` of `f` (see the top): the high end
// of its grid edge; at a voxel centre (t within 1e-3 of 0 or 1, where the edge cannot be told),
// that voxel when f >= value there, else its face neighbours with f >= value (each of which then
// is an iso voxel by the rule). Returns false for a skin vertex (an end outside the mesh).
template <class Mark>
bool vertex_iso_voxels(const VoxelGrid& g, const GridArray& f, double value, const double p[3], Mark&& mark) {
  std::array<double, 3> u{};
  std::array<int, 3> r{};
  int axis = 0;
  double off = -1;
  for (std::size_t a = 0; a < 3; ++a) {
    u[a] = (p[a] - g.origin[a]) / g.spacing[a];
    r[a] = int(std::lround(u[a]));
    if (std::abs(u[a] - r[a]) > off) off = std::abs(u[a] - r[a]), axis = int(a);
  }
  auto inside = [&](const std::array<int, 3>& x) {
    return x[0] >= 0 && x[1] >= 0 && x[2] >= 0 && x[0] < g.dims[0] && x[1] < g.dims[1] && x[2] < g.dims[2] &&
           g.cell[g.index(x[0], x[1], x[2])] != kOutsideCell;
  };
  auto at = [&](const std::array<int, 3>& x) { return double(f.values[g.index(x[0], x[1], x[2])]); };
  if (off < 1e-3) {  // at a voxel centre
    if (!inside(r)) return false;
    if (at(r) >= value) {
      mark(g.index(r[0], r[1], r[2]));
      return true;
    }
    bool skin = false;
    for (std::size_t a = 0; a < 3; ++a)
      for (int d : {-1, 1}) {
        std::array<int, 3> y = r;
        y[a] += d;
        if (y[a] < 0 || y[a] >= g.dims[a]) continue;
        if (!inside(y)) {
          skin = true;
          continue;
        }
        if (at(y) >= value) mark(g.index(y[0], y[1], y[2]));
      }
    return !skin;
  }
  std::array<int, 3> lo = r, hi = r;
  lo[std::size_t(axis)] = int(std::floor(u[std::size_t(axis)]));
  hi[std::size_t(axis)] = lo[std::size_t(axis)] + 1;
  if (!inside(lo) || !inside(hi)) return false;
  if (at(lo) >= value)
    mark(g.index(lo[0], lo[1], lo[2]));
  else if (at(hi) >= value)
    mark(g.index(hi[0], hi[1], hi[2]));
  return true;
}

class VtkFlyingEdgesPeer : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    threads_ = resolve_threads(settings.threads);
    flow_ = load_flow_scene(scene);
    mappings_ = parse_mappings(scene.fields(), flow_);
    grid_ = grid_over(*flow_.mesh, flow_.longest_side, flow_.file);
    {
      RedirectionTable table(*flow_.mesh, grid_, threads_, flow_.file, TetRaster::Span);
      grid_.cell = std::move(table.cells);
    }
    lookup_mapping_arrays(flow_, mapping_arrays(mappings_), false, grid_, threads_);
    surfaces_ = iso_surfaces(mappings_, grid_);  // at least one: parse_mappings checks the mode's needs
    for (const IsoSurface& s : surfaces_) {
      if (images_.count(s.attribute)) continue;
      const GridArray* a = grid_.find(s.attribute);
      if (!a) fail_input(mappings_[std::size_t(s.mapping)].field + ".attribute", "the grid has no array '" + s.attribute + "'");
      images_[s.attribute] = image_of(grid_, *a);
    }
    vtk_smp().Initialize(threads_);
    measure_distances();
  }

  RenderOutput render() override {
    vtk_smp().Initialize(threads_);  // another variant may have changed it since prepare
    RenderOutput out;
    std::vector<vtkSmartPointer<vtkPolyData>> surfaces;
    const auto t0 = std::chrono::steady_clock::now();
    for (const IsoSurface& s : surfaces_) surfaces.push_back(flying_edges(images_.at(s.attribute), s.surface.value));
    const double contour_ms = ms_since(t0);

    out.grid = grid_;
    out.grid.arrays.clear();
    std::vector<MixedVoxel> mixed(grid_.voxels());
    std::vector<float> index(grid_.voxels(), -1.0f);
    std::vector<char> mark(grid_.voxels(), 0);
    double triangles = 0;
    for (std::size_t s = 0; s < surfaces_.size(); ++s) {
      const IsoSurface& surface = surfaces_[s];
      const GridArray& f = *grid_.find(surface.attribute);
      triangles += double(surfaces[s]->GetNumberOfPolys());
      std::vector<std::size_t> voxels;
      auto add = [&](std::size_t v) {
        if (!mark[v]) mark[v] = 1, voxels.push_back(v);
      };
      vtkPoints* points = surfaces[s]->GetPoints();
      for (vtkIdType i = 0; points && i < points->GetNumberOfPoints(); ++i) {
        double p[3];
        points->GetPoint(i, p);
        vertex_iso_voxels(grid_, f, surface.surface.value, p, add);
      }
      std::sort(voxels.begin(), voxels.end());
      for (std::size_t v : voxels) {
        mark[v] = 0;
        const double alpha = iso_voxel_alpha(surface, surface.gradient ? voxel_gradient(grid_, f, v).norm() : 0.0);
        mix_iso_voxel(mixed[v], float(alpha), surface.surface.colour.cast<float>());
        if (index[v] < 0) index[v] = float(s);
      }
    }
    GridArray alpha{"iso_alpha", 1, {}}, surface_index{"iso_surface", 1, {}};
    alpha.values.resize(grid_.voxels());
    surface_index.values.assign(index.begin(), index.end());
    double iso = 0;
    for (std::size_t v = 0; v < grid_.voxels(); ++v) {
      alpha.values[v] = mixed[v].alpha;
      iso += surface_index.values[v] >= 0;
    }
    out.grid.arrays.push_back(std::move(alpha));
    out.grid.arrays.push_back(std::move(surface_index));
    out.counters = {{"voxels", double(grid_.voxels())},
                    {"surfaces", double(surfaces_.size())},
                    {"iso_voxels", iso},
                    {"vtk_triangles", triangles},
                    {"vtk_skin_triangles", skin_triangles_},
                    {"vtk_contour_ms", contour_ms},
                    {"fcv_iso_voxel_distance_mean", distance_mean_},
                    {"fcv_iso_voxel_distance_max", distance_max_},
                    {"smp_threads", double(vtk_smp().GetEstimatedNumberOfThreads())}};
    out.code_path = std::string("vtkFlyingEdges3D, vtkSMPTools ") + vtk_smp().GetBackend() + " " +
                    std::to_string(vtk_smp().GetEstimatedNumberOfThreads()) + " threads";
    return out;
  }

  std::size_t model_bytes() const override {
    std::size_t bytes = 0;
    for (const auto& [name, image] : images_) bytes += std::size_t(image->GetActualMemorySize()) * 1024;
    return bytes;
  }

 private:
  // fcv's iso voxels against VTK's surfaces without their skin (see the top).
  void measure_distances() {
    double sum = 0, worst = 0;
    std::size_t n = 0;
    skin_triangles_ = 0;
    for (const IsoSurface& s : surfaces_) {
      const GridArray& f = *grid_.find(s.attribute);
      const vtkSmartPointer<vtkPolyData> surface = flying_edges(images_.at(s.attribute), s.surface.value);
      vtkPoints* points = surface->GetPoints();
      std::vector<char> skin(std::size_t(points ? points->GetNumberOfPoints() : 0), 0);
      for (std::size_t i = 0; i < skin.size(); ++i) {
        double p[3];
        points->GetPoint(vtkIdType(i), p);
        skin[i] = !vertex_iso_voxels(grid_, f, s.surface.value, p, [](std::size_t) {});
      }
      auto kept = vtkSmartPointer<vtkCellArray>::New();
      vtkNew<vtkIdList> tri;
      vtkCellArray* polys = surface->GetPolys();
      polys->InitTraversal();
      while (polys->GetNextCell(tri)) {
        bool all_skin = true;
        for (vtkIdType k = 0; k < tri->GetNumberOfIds(); ++k) all_skin &= skin[std::size_t(tri->GetId(k))] != 0;
        if (all_skin)
          skin_triangles_ += 1;
        else
          kept->InsertNextCell(tri);
      }
      const std::vector<std::size_t> fcv_voxels = iso_voxel_indices(grid_, f, s.surface.value, threads_);
      if (fcv_voxels.empty()) continue;
      if (kept->GetNumberOfCells() == 0) {  // fcv has iso voxels, VTK no surface: say so by an infinite distance
        worst = std::numeric_limits<double>::infinity();
        continue;
      }
      auto body = vtkSmartPointer<vtkPolyData>::New();
      body->SetPoints(points);
      body->SetPolys(kept);
      auto locator = vtkSmartPointer<vtkStaticCellLocator>::New();
      locator->SetDataSet(body);
      locator->BuildLocator();
      vtkNew<vtkGenericCell> cell;
      const std::size_t nx = std::size_t(grid_.dims[0]), ny = std::size_t(grid_.dims[1]);
      for (std::size_t v : fcv_voxels) {
        const auto c = grid_.centre(int(v % nx), int(v / nx % ny), int(v / (nx * ny)));
        double x[3] = {c[0], c[1], c[2]}, closest[3], d2 = 0;
        vtkIdType cell_id = -1;
        int sub = 0;
        locator->FindClosestPoint(x, closest, cell, cell_id, sub, d2);
        const double d = std::sqrt(d2);
        sum += d;
        worst = std::max(worst, d);
        ++n;
      }
    }
    distance_mean_ = n ? sum / double(n) : 0.0;
    distance_max_ = worst;
  }

  int threads_ = 1;
  FlowScene flow_;
  std::vector<MappingSpec> mappings_;
  VoxelGrid grid_;
  std::vector<IsoSurface> surfaces_;
  std::map<std::string, vtkSmartPointer<vtkImageData>> images_;
  double skin_triangles_ = 0, distance_mean_ = 0, distance_max_ = 0;
};

}  // namespace vtk_contour_detail

FCV_REGISTER_VARIANT_FOR_MODES(flowfc_vtk_flying_edges, "flowfc", "vtk-flying-edges",
                               "peer: VTK 9.1 vtkFlyingEdges3D per iso-value on the resampled attribute (0 outside the mesh), "
                               "the high-side voxel of every VTK vertex's grid edge as fcv's iso voxels",
                               true, {"isosurface"}, [] { return std::make_unique<vtk_contour_detail::VtkFlyingEdgesPeer>(); });

}  // namespace fcv::flowfc
