// The "vtk-probe" and "vtk-resample-to-image" peers of flowfc's resample mode (thesis §4.3, TECHNIQUES.md §3 "peers"): VTK's
// own way to resample an unstructured grid onto an image, configured as its users would for
// speed. The mesh as VTK sees it (datasets/vtk_mesh.h mesh_to_vtk) with one cell-data array
// "cell_id" (vtkIntArray, the cell's index) in place of its attributes; a vtkImageData of the
// voxel centres (resample.h grid_over's geometry); a vtkStaticCellLocator built on the mesh and
// handed to vtkProbeFilter through a vtkCellLocatorStrategy (SetFindCellStrategy, as VTK 9.1
// allows); the probe's default tolerance. The probed "cell_id" is the containing cell (the
// probe copies a cell's data to the points it finds in it), vtkValidPointMask == 0 marks a voxel
// outside every cell. VTK's containment and tie rule differ from the reference's: the static
// locator returns the first cell of its bucket that the cell's EvaluatePosition accepts, and
// vtkTetra accepts parametric (barycentric) coordinates down to -1e-3 (hard-coded in VTK, not
// the probe's Tolerance, which only matters outside every cell), so a voxel centre within 1e-3
// of a face (in its tetrahedron's barycentric units) may take the neighbour: measured 0.9 % of
// the voxels on a jittered tetrahedral flow at grid 24, none at ties (tests/flowfc/peer_test.cpp).
//
// Threads: vtkProbeFilter and the locator's build run on vtkSMPTools, whose backend is reported
// (code_path; this VTK's default is TBB) and set to `threads` with vtkSMPTools' Initialize.
// The locator is built inside the frame (users build one per resample): its time and its heap
// size (glibc mallinfo2 before and after BuildLocator) are counters, next to the VTK mesh's own
// size (GetActualMemorySize). The attributes and DOI by lookup through the cell (lookup_arrays).
//
// "vtk-resample-to-image" is the filter ParaView's "Resample To Image" runs (vtkResampleToImage:
// a vtkCompositeDataProbeFilter with VTK's default cell search, vtkPointSet::FindCell, on the
// same mesh), sampling the same voxel centres (SamplingBounds from the first to the last centre,
// SamplingDimensions the grid's); its locator is built and freed inside the filter (its time is
// in locate_ms).
#include "core/error.h"
#include "core/parallel.h"
#include "core/registry.h"
#include "datasets/vtk_mesh.h"
#include "reference/flowfc/flowfc_scene.h"
#include "reference/flowfc/resample.h"

#include <vtkCellData.h>
#include <vtkCellLocatorStrategy.h>
#include <vtkCharArray.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkProbeFilter.h>
#include <vtkResampleToImage.h>
#include <vtkSmartPointer.h>
#include <vtkStaticCellLocator.h>
#include <vtkUnstructuredGrid.h>
// What vtkSMPTools::Initialize / GetBackend forward to: VTK 9.1's vtkSMPTools.h itself does not
// compile as C++20 (constructors declared with template-ids, ill-formed since C++20).
#include <SMP/Common/vtkSMPToolsAPI.h>

#include <malloc.h>

#include <chrono>
#include <memory>
#include <string>

namespace fcv::flowfc {
namespace vtk_probe_detail {

constexpr const char* kCellIdArray = "cell_id";

vtk::detail::smp::vtkSMPToolsAPI& vtk_smp() { return vtk::detail::smp::vtkSMPToolsAPI::GetInstance(); }

double vtk_probe_ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Bytes in use on the heap (every arena, and mmapped blocks).
long long heap_bytes_in_use() {
  const struct mallinfo2 m = mallinfo2();
  return (long long)(m.uordblks + m.hblkhd);
}

// The mesh in VTK's form with only the cell IDs as cell data: the probe then interpolates nothing else.
vtkSmartPointer<vtkUnstructuredGrid> cell_id_source(const Mesh& mesh) {
  auto source = mesh_to_vtk(mesh);
  source->GetPointData()->Initialize();
  source->GetCellData()->Initialize();
  auto ids = vtkSmartPointer<vtkIntArray>::New();
  ids->SetName(kCellIdArray);
  ids->SetNumberOfTuples(source->GetNumberOfCells());
  for (vtkIdType c = 0; c < source->GetNumberOfCells(); ++c) ids->SetValue(c, int(c));
  source->GetCellData()->AddArray(ids);
  return source;
}

// The probed cell per voxel: "cell_id" where the valid-point mask is set, kOutsideCell elsewhere.
// Returns the voxels inside; InputError naming `file` when the filter gave no such arrays.
std::size_t probed_cells(vtkDataSet* probed, const char* mask_name, const std::string& file, const std::string& variant, VoxelGrid& grid) {
  auto* ids = vtkArrayDownCast<vtkIntArray>(probed->GetPointData()->GetArray(kCellIdArray));
  auto* mask = vtkArrayDownCast<vtkCharArray>(probed->GetPointData()->GetArray(mask_name));
  if (!ids || !mask || ids->GetNumberOfTuples() != vtkIdType(grid.voxels()) || mask->GetNumberOfTuples() != vtkIdType(grid.voxels()))
    throw InputError(file + ": " + variant + ": VTK gave no '" + std::string(kCellIdArray) + "' or valid-point mask per voxel");
  grid.cell.assign(grid.voxels(), kOutsideCell);
  std::size_t inside = 0;
  for (std::size_t v = 0; v < grid.voxels(); ++v) {
    if (!mask->GetValue(vtkIdType(v))) continue;
    grid.cell[v] = ids->GetValue(vtkIdType(v));
    ++inside;
  }
  return inside;
}

std::string smp_code_path() {
  return std::string("vtkSMPTools ") + vtk_smp().GetBackend() + ", " + std::to_string(vtk_smp().GetEstimatedNumberOfThreads()) + " threads";
}

class VtkProbePeer : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    scene_ = load_flow_scene(scene);
    threads_ = resolve_threads(settings.threads);
    geometry_ = grid_over(*scene_.mesh, scene_.longest_side, scene_.file);
    doi_ = doi_per_cell_blocked(scene_, threads_);
    source_ = cell_id_source(*scene_.mesh);
    // The voxel centres as an image: point (i, j, k) at origin + (i, j, k) spacing, x fastest as VoxelGrid.
    centres_ = vtkSmartPointer<vtkImageData>::New();
    centres_->SetDimensions(geometry_.dims[0], geometry_.dims[1], geometry_.dims[2]);
    centres_->SetOrigin(geometry_.origin[0], geometry_.origin[1], geometry_.origin[2]);
    centres_->SetSpacing(geometry_.spacing[0], geometry_.spacing[1], geometry_.spacing[2]);
    vtk_smp().Initialize(threads_);
  }

  RenderOutput render() override {
    RenderOutput out;
    vtk_smp().Initialize(threads_);  // another variant may have changed it since prepare
    const Mesh& mesh = *scene_.mesh;

    const auto t_build = std::chrono::steady_clock::now();
    const long long heap_before = heap_bytes_in_use();
    auto locator = vtkSmartPointer<vtkStaticCellLocator>::New();
    locator->SetDataSet(source_);
    locator->BuildLocator();
    const long long locator_bytes = std::max(0LL, heap_bytes_in_use() - heap_before);
    const double build_ms = vtk_probe_ms_since(t_build);

    const auto t_probe = std::chrono::steady_clock::now();
    auto strategy = vtkSmartPointer<vtkCellLocatorStrategy>::New();
    strategy->SetCellLocator(locator);
    auto probe = vtkSmartPointer<vtkProbeFilter>::New();
    probe->SetInputData(centres_);
    probe->SetSourceData(source_);
    probe->SetFindCellStrategy(strategy);
    probe->Update();
    VoxelGrid grid = geometry_;
    const std::size_t inside = probed_cells(probe->GetOutput(), probe->GetValidPointMaskArrayName(), scene_.file, "vtk-probe", grid);
    const double probe_ms = vtk_probe_ms_since(t_probe);

    const auto t_lookup = std::chrono::steady_clock::now();
    lookup_arrays(scene_.lookup_cells, mesh.cell_count(), doi_, grid, threads_, scene_.file);
    const double lookup_ms = vtk_probe_ms_since(t_lookup);

    out.code_path = smp_code_path();
    out.counters = {{"voxels", double(grid.voxels())},
                    {"voxels_inside", double(inside)},
                    {"cells", double(mesh.cell_count())},
                    {"locator_build_ms", build_ms},
                    {"locate_ms", probe_ms},
                    {"lookup_ms", lookup_ms},
                    {"locator_bytes", double(locator_bytes)},
                    {"vtk_mesh_bytes", double(source_->GetActualMemorySize()) * 1024.0},
                    {"smp_threads", double(vtk_smp().GetEstimatedNumberOfThreads())},
                    {"bytes_per_voxel", double(locator_bytes) / double(std::max<std::size_t>(1, grid.voxels()))}};
    out.grid = std::move(grid);
    return out;
  }

  std::size_t model_bytes() const override { return source_ ? std::size_t(source_->GetActualMemorySize()) * 1024 : 0; }

 private:
  FlowScene scene_;
  int threads_ = 1;
  VoxelGrid geometry_;
  std::vector<double> doi_;
  vtkSmartPointer<vtkUnstructuredGrid> source_;
  vtkSmartPointer<vtkImageData> centres_;
};

class VtkResampleToImagePeer : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    scene_ = load_flow_scene(scene);
    threads_ = resolve_threads(settings.threads);
    geometry_ = grid_over(*scene_.mesh, scene_.longest_side, scene_.file);
    doi_ = doi_per_cell_blocked(scene_, threads_);
    source_ = cell_id_source(*scene_.mesh);
    vtk_smp().Initialize(threads_);
  }

  RenderOutput render() override {
    RenderOutput out;
    vtk_smp().Initialize(threads_);
    const auto t_resample = std::chrono::steady_clock::now();
    // a shallow copy per frame: the filter caches its cell search structure on its input, and
    // every frame builds its own (as the first resample of a user's mesh does)
    auto input = vtkSmartPointer<vtkUnstructuredGrid>::New();
    input->ShallowCopy(source_);
    auto resample = vtkSmartPointer<vtkResampleToImage>::New();
    resample->SetInputDataObject(input);
    resample->SetUseInputBounds(false);
    double bounds[6];
    for (int a = 0; a < 3; ++a) {
      bounds[2 * a] = geometry_.origin[std::size_t(a)];
      bounds[2 * a + 1] = geometry_.origin[std::size_t(a)] + (geometry_.dims[std::size_t(a)] - 1) * geometry_.spacing[std::size_t(a)];
    }
    resample->SetSamplingBounds(bounds);
    resample->SetSamplingDimensions(geometry_.dims[0], geometry_.dims[1], geometry_.dims[2]);
    resample->Update();
    VoxelGrid grid = geometry_;
    const std::size_t inside = probed_cells(resample->GetOutput(), resample->GetMaskArrayName(), scene_.file, "vtk-resample-to-image", grid);
    const double resample_ms = vtk_probe_ms_since(t_resample);

    const auto t_lookup = std::chrono::steady_clock::now();
    lookup_arrays(scene_.lookup_cells, scene_.mesh->cell_count(), doi_, grid, threads_, scene_.file);
    const double lookup_ms = vtk_probe_ms_since(t_lookup);
    out.code_path = smp_code_path();
    out.counters = {{"voxels", double(grid.voxels())},      {"voxels_inside", double(inside)},
                    {"cells", double(scene_.mesh->cell_count())}, {"locate_ms", resample_ms},
                    {"lookup_ms", lookup_ms},                 {"smp_threads", double(vtk_smp().GetEstimatedNumberOfThreads())}};
    out.grid = std::move(grid);
    return out;
  }

  std::size_t model_bytes() const override { return source_ ? std::size_t(source_->GetActualMemorySize()) * 1024 : 0; }

 private:
  FlowScene scene_;
  int threads_ = 1;
  VoxelGrid geometry_;
  std::vector<double> doi_;
  vtkSmartPointer<vtkUnstructuredGrid> source_;
};

}  // namespace vtk_probe_detail

FCV_REGISTER_VARIANT_FOR_MODES(flowfc_vtk_probe, "flowfc", "vtk-probe",
                               "peer: VTK 9.1 vtkProbeFilter of the voxel centres with a vtkStaticCellLocator (vtkCellLocatorStrategy), "
                               "the probed cell ID per voxel, vtkValidPointMask for outside",
                               true, {"resample"}, [] { return std::make_unique<vtk_probe_detail::VtkProbePeer>(); });
FCV_REGISTER_VARIANT_FOR_MODES(flowfc_vtk_resample_to_image, "flowfc", "vtk-resample-to-image",
                               "peer: VTK 9.1 vtkResampleToImage (ParaView's Resample To Image) of the mesh onto the voxel centres, "
                               "the probed cell ID per voxel, its valid-point mask for outside",
                               true, {"resample"}, [] { return std::make_unique<vtk_probe_detail::VtkResampleToImagePeer>(); });

}  // namespace fcv::flowfc
