// The "vtk-probe" and "vtk-resample-to-image" peers of flowfc's resample mode (thesis §4.3, TECHNIQUES.md §3 "peers"): VTK's
// own way to resample an unstructured grid onto an image, configured as its users would for
// speed. The mesh as VTK sees it (datasets/vtk_mesh.h mesh_to_vtk) with one cell-data array
// "cell_id" (vtkIntArray, the cell's index) in place of its attributes; the voxel centres as a
// vtkImageData (resample.h grid_over's geometry). The probed "cell_id" is the containing cell (the
// probe copies a cell's data to the points it finds in it), the valid-point mask == 0 marks a
// voxel outside every cell. The attributes and DOI by lookup through the cell (lookup_arrays).
//
// How VTK 9.1 probes an image (vtkProbeFilter::ProbePointsImageData, taken whenever the input is a
// vtkImageData): no point location at all. vtkSMPTools::For over the source's cells; each cell
// takes the image points inside its bounding box, keeps those its EvaluatePosition accepts
// (vtkTetra: barycentric coordinates down to -1e-3, hard-coded, and distance^2 <= 1e-6 of the
// cell's diagonal^2) and writes its ID there. A point that several cells accept (within that band
// of a shared face) keeps the last writer: at 1 thread the largest such ID, at 2 threads whichever
// thread wrote last (a benign race: the answer differs between runs, each answer one of the cells
// VTK accepts). So the voxels where VTK differs from the exact reference all lie within that band
// (measured 0.93 % of the voxels on a jittered tetrahedral flow at grid 24, none at ties), and
// the 1- and 2-thread grids differ only at voxels two cells accept (there 1.6 % of the voxels;
// measured 0 to 1 voxel of 3456 differing, ~1 run in 4 under load; tests/flowfc/peer_test.cpp). VTK's header says so too ("image data probing never
// uses a locator"): a vtkFindCellStrategy or vtkStaticCellLocator would be built and ignored, so
// these peers build none and their locate time is the whole filter.
//
// Threads: the filters run on vtkSMPTools, whose backend is reported (code_path; this VTK's
// default is TBB) and set to `threads` with vtkSMPTools' Initialize, again at every frame (another
// variant may have changed it since prepare).
//
// "vtk-probe" is vtkProbeFilter with the image of the voxel centres as input and the mesh as
// source. "vtk-resample-to-image" is the filter ParaView's "Resample To Image" runs
// (vtkResampleToImage: a vtkCompositeDataProbeFilter over an image it builds itself, the same
// ProbePointsImageData path), sampling the same voxel centres (SamplingBounds from the first to
// the last centre, SamplingDimensions the grid's).
#include "core/error.h"
#include "core/parallel.h"
#include "core/registry.h"
#include "datasets/vtk_mesh.h"
#include "reference/flowfc/flowfc_scene.h"
#include "reference/flowfc/resample.h"

#include <vtkCellData.h>
#include <vtkCharArray.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkProbeFilter.h>
#include <vtkResampleToImage.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
// What vtkSMPTools::Initialize / GetBackend forward to: VTK 9.1's vtkSMPTools.h itself does not
// compile as C++20 (constructors declared with template-ids, ill-formed since C++20).
#include <SMP/Common/vtkSMPToolsAPI.h>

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

// What both peers share: the scene, the grid's geometry, the DOI per cell and the mesh in VTK's
// form (prepare, untimed); per frame the thread count, one VTK filter run (probe()), the cells it
// found, and the lookup of the attributes through them.
class VtkImageProbePeer : public Variant {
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
    vtk_smp().Initialize(threads_);  // another variant may have changed it since prepare
    VoxelGrid grid = geometry_;
    const auto t_locate = std::chrono::steady_clock::now();
    const std::size_t inside = probe(grid);
    const double locate_ms = vtk_probe_ms_since(t_locate);

    const auto t_lookup = std::chrono::steady_clock::now();
    lookup_arrays(scene_.lookup_cells, scene_.mesh->cell_count(), doi_, grid, threads_, scene_.file);
    const double lookup_ms = vtk_probe_ms_since(t_lookup);

    out.code_path = smp_code_path();
    out.counters = {{"voxels", double(grid.voxels())},
                    {"voxels_inside", double(inside)},
                    {"cells", double(scene_.mesh->cell_count())},
                    {"locate_ms", locate_ms},
                    {"lookup_ms", lookup_ms},
                    {"vtk_mesh_bytes", double(source_->GetActualMemorySize()) * 1024.0},
                    {"smp_threads", double(vtk_smp().GetEstimatedNumberOfThreads())}};
    out.grid = std::move(grid);
    return out;
  }

  std::size_t model_bytes() const override { return source_ ? std::size_t(source_->GetActualMemorySize()) * 1024 : 0; }

 protected:
  // Runs the VTK filter onto `grid`'s voxel centres and sets grid.cell; returns the voxels inside.
  virtual std::size_t probe(VoxelGrid& grid) = 0;

  FlowScene scene_;
  int threads_ = 1;
  VoxelGrid geometry_;
  std::vector<double> doi_;
  vtkSmartPointer<vtkUnstructuredGrid> source_;
};

class VtkProbePeer : public VtkImageProbePeer {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    VtkImageProbePeer::prepare(scene, settings);
    // The voxel centres as an image: point (i, j, k) at origin + (i, j, k) spacing, x fastest as VoxelGrid.
    centres_ = vtkSmartPointer<vtkImageData>::New();
    centres_->SetDimensions(geometry_.dims[0], geometry_.dims[1], geometry_.dims[2]);
    centres_->SetOrigin(geometry_.origin[0], geometry_.origin[1], geometry_.origin[2]);
    centres_->SetSpacing(geometry_.spacing[0], geometry_.spacing[1], geometry_.spacing[2]);
  }

 protected:
  std::size_t probe(VoxelGrid& grid) override {
    auto probe = vtkSmartPointer<vtkProbeFilter>::New();
    probe->SetInputData(centres_);
    probe->SetSourceData(source_);
    probe->Update();
    return probed_cells(probe->GetOutput(), probe->GetValidPointMaskArrayName(), scene_.file, "vtk-probe", grid);
  }

 private:
  vtkSmartPointer<vtkImageData> centres_;
};

class VtkResampleToImagePeer : public VtkImageProbePeer {
 protected:
  std::size_t probe(VoxelGrid& grid) override {
    // a shallow copy per frame: the filter's pipeline keeps state on its input, and every frame
    // resamples as the first resample of a user's mesh does
    auto input = vtkSmartPointer<vtkUnstructuredGrid>::New();
    input->ShallowCopy(source_);
    auto resample = vtkSmartPointer<vtkResampleToImage>::New();
    resample->SetInputDataObject(input);
    resample->SetUseInputBounds(false);
    double bounds[6];
    for (std::size_t a = 0; a < 3; ++a) {
      bounds[2 * a] = geometry_.origin[a];
      bounds[2 * a + 1] = geometry_.origin[a] + (geometry_.dims[a] - 1) * geometry_.spacing[a];
    }
    resample->SetSamplingBounds(bounds);
    resample->SetSamplingDimensions(geometry_.dims[0], geometry_.dims[1], geometry_.dims[2]);
    resample->Update();
    return probed_cells(resample->GetOutput(), resample->GetMaskArrayName(), scene_.file, "vtk-resample-to-image", grid);
  }
};

}  // namespace vtk_probe_detail

FCV_REGISTER_VARIANT_FOR_MODES(flowfc_vtk_probe, "flowfc", "vtk-probe",
                               "peer: VTK 9.1 vtkProbeFilter of the voxel centres as a vtkImageData (its cell-parallel image path), "
                               "the probed cell ID per voxel, vtkValidPointMask for outside",
                               true, {"resample"}, [] { return std::make_unique<vtk_probe_detail::VtkProbePeer>(); });
FCV_REGISTER_VARIANT_FOR_MODES(flowfc_vtk_resample_to_image, "flowfc", "vtk-resample-to-image",
                               "peer: VTK 9.1 vtkResampleToImage (ParaView's Resample To Image) of the mesh onto the voxel centres, "
                               "the probed cell ID per voxel, its valid-point mask for outside",
                               true, {"resample"}, [] { return std::make_unique<vtk_probe_detail::VtkResampleToImagePeer>(); });

}  // namespace fcv::flowfc
