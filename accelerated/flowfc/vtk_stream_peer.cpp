// The "vtk-stream-tracer-rk4" and "vtk-stream-tracer-rk45" peers of flowfc's trace mode (thesis
// §4.4.3, streamlines.h; issue 18 "Peers"): VTK 9.1's vtkStreamTracer from the very seeds fcv
// integrates, configured as its users would for speed.
//   - Seeds (prepare, untimed): the seed of every line the fast variant makes (compute_streamlines
//     with the table lookup over the redirection table's grid and its DOI, as table-streamlines
//     does), so the peer and fcv integrate the same seeds in the same order; a vtkPolyData of
//     those points is the tracer's source.
//   - The mesh (prepare, untimed): mesh_to_vtk (datasets/vtk_mesh.h) with only the velocity
//     attribute kept (the tracer interpolates every point array onto its output points).
//   - The tracer: VTK's default interpolator (vtkInterpolatedVelocityField: vtkPointSet::FindCell
//     from the previous cell, with the point locator VTK caches on the mesh, built in the first
//     frame and reused), integration direction BOTH, steps in LENGTH_UNIT: initial step
//     min(step, h_max) (RK4's fixed step), minimum kMinStepVoxels voxels, maximum h_max (fcv's
//     step cap, streamline_max_step), MaximumError the fast variant's absolute error per step
//     (max(tolerance, kTableTolerance) x the domain's diagonal: VTK's RK45 error is the norm of
//     the position error of one step, the same quantity), MaximumPropagation max_length / 2 (VTK's
//     is per direction, fcv's per line), TerminalSpeed = min_speed, MaximumNumberOfSteps
//     kMaxStepsPerDirection, vorticity off (ComputeVorticity defaults on and costs a gradient per
//     point).
//     Not the cell-locator interpolator (SetInterpolatorTypeToCellLocator,
//     vtkCellLocatorInterpolatedVelocityField, even with a vtkStaticCellLocator prototype): VTK 9.1
//     clones it and builds a new cell locator inside every Update, measured 0.80-0.96 s per Update
//     against 0.19-0.26 s for the default on the 10^6-cell rotation, lattice 8 (128 seeds),
//     max_length 1, RK45, the same 14336 points: the default is how a user gets VTK's speed here.
//   - integrate_ms is Update() alone; the frame (render()) also joins VTK's halves and measures
//     the analytic distances, as fcv's own frames do (streamline_output).
//   - Output: VTK gives a polyline per seed and direction (cell data "SeedIds"), its points in
//     single precision (vtkPoints' default, so positions carry ~6e-8 of rounding at |x| ~ 1).
//     Each seed's backward line reversed, then its forward line without the repeated seed, make
//     one fcv polyline, the direction told by the first step against the seed's velocity; point
//     attribute "speed" (|velocity| interpolated by VTK). On the procedural flow,
//     analytic_mean_distance / analytic_max_distance as fcv's (add_analytic_distances).
// Threads: VTK 9.1's vtkStreamTracer is serial: its Integrate runs the seeds one after another
// and uses no vtkSMPTools (VTK threads it over seeds only in later releases). vtkSMPTools is still
// set to `threads` (smp_threads, code_path) so the 1- and all-thread rows say what ran; both rows
// measure the same single-threaded tracer.
// Counters: lines, points, vtk_steps (accepted steps: points - 1 per direction), seeds,
// integrate_ms, h_max, smp_threads, analytic distances.
#include "accelerated/flowfc/redirection_table.h"
#include "core/error.h"
#include "core/parallel.h"
#include "core/registry.h"
#include "datasets/vtk_mesh.h"
#include "reference/flowfc/flowfc_scene.h"
#include "reference/flowfc/resample.h"
#include "reference/flowfc/streamlines.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDataObject.h>
#include <vtkIdList.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStreamTracer.h>
#include <vtkUnstructuredGrid.h>
// vtkSMPTools' Initialize / GetBackend without vtkSMPTools.h (not C++20-clean in VTK 9.1).
#include <SMP/Common/vtkSMPToolsAPI.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace fcv::flowfc {
namespace vtk_stream_detail {

vtk::detail::smp::vtkSMPToolsAPI& vtk_smp() { return vtk::detail::smp::vtkSMPToolsAPI::GetInstance(); }

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The mesh in VTK's form with the velocity as its only attribute (a point or a cell array).
vtkSmartPointer<vtkUnstructuredGrid> velocity_source(const Mesh& mesh, const StreamlineSettings& s) {
  auto source = mesh_to_vtk(mesh);
  vtkDataSetAttributes* keep = s.velocity_at_points ? static_cast<vtkDataSetAttributes*>(source->GetPointData())
                                                    : static_cast<vtkDataSetAttributes*>(source->GetCellData());
  vtkSmartPointer<vtkDataArray> velocity = keep->GetArray(s.velocity.c_str());
  if (!velocity || velocity->GetNumberOfComponents() != 3)
    throw InputError("vtk-stream-tracer: VTK's mesh has no 3-component array '" + s.velocity + "'");
  source->GetPointData()->Initialize();
  source->GetCellData()->Initialize();
  keep->AddArray(velocity);
  return source;
}

// The seeds as a vtkPolyData of points (the tracer reads only its points).
vtkSmartPointer<vtkPolyData> seed_source(const std::vector<std::array<double, 3>>& seeds) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  for (const auto& p : seeds) points->InsertNextPoint(p[0], p[1], p[2]);
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  return poly;
}

// One direction of one seed's line in VTK's output: its points and speeds from the seed outwards.
struct Half {
  std::vector<std::array<double, 3>> points;
  std::vector<double> speed;
};

// VTK's output as one polyline per seed that has one (in seed order): backward half reversed,
// then the forward half without its repeated seed. `seeds_out` receives each line's seed (VTK's
// first point, as VTK stored it); `steps` the accepted steps.
std::vector<Polyline> join_halves(vtkPolyData* out, const std::string& velocity_name, std::size_t seeds,
                                  std::vector<std::array<double, 3>>& seeds_out, double& steps) {
  std::vector<Half> forward(seeds), backward(seeds);
  auto* ids = out->GetCellData()->GetArray("SeedIds");
  auto* velocity = out->GetPointData()->GetArray(velocity_name.c_str());
  vtkCellArray* lines = out->GetLines();
  if (!ids || !velocity || !lines) throw InputError("vtk-stream-tracer: VTK's output has no SeedIds, velocity or lines");
  steps = 0;
  auto cell_pts = vtkSmartPointer<vtkIdList>::New();
  lines->InitTraversal();
  for (vtkIdType cell = 0; lines->GetNextCell(cell_pts); ++cell) {
    const vtkIdType n = cell_pts->GetNumberOfIds();
    if (n < 2) continue;
    const auto seed = std::size_t(ids->GetTuple1(cell));  // the output's cells are its lines
    if (seed >= seeds) continue;
    Half h;
    for (vtkIdType i = 0; i < n; ++i) {
      std::array<double, 3> p{};
      out->GetPoint(cell_pts->GetId(i), p.data());
      double v[3];
      velocity->GetTuple(cell_pts->GetId(i), v);
      h.points.push_back(p);
      h.speed.push_back(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
    }
    steps += double(n - 1);
    // forward when the first step goes along the velocity at the seed
    double v0[3];
    velocity->GetTuple(cell_pts->GetId(0), v0);
    const double along = (h.points[1][0] - h.points[0][0]) * v0[0] + (h.points[1][1] - h.points[0][1]) * v0[1] +
                         (h.points[1][2] - h.points[0][2]) * v0[2];
    std::vector<Half>* half = along >= 0 ? &forward : &backward;
    if (!(*half)[seed].points.empty()) half = half == &forward ? &backward : &forward;  // both told the same way: keep both
    (*half)[seed] = std::move(h);
  }
  std::vector<Polyline> joined;
  seeds_out.clear();
  for (std::size_t s = 0; s < seeds; ++s) {
    const Half& f = forward[s];
    const Half& b = backward[s];
    if (f.points.empty() && b.points.empty()) continue;
    Polyline line;
    std::vector<double> speed;
    for (std::size_t i = b.points.size(); i-- > 0;) {
      line.points.push_back(b.points[i]);
      speed.push_back(b.speed[i]);
    }
    for (std::size_t i = b.points.empty() ? 0 : 1; i < f.points.size(); ++i) {
      line.points.push_back(f.points[i]);
      speed.push_back(f.speed[i]);
    }
    line.attributes["speed"] = std::move(speed);
    seeds_out.push_back(b.points.empty() ? f.points.front() : b.points.front());
    joined.push_back(std::move(line));
  }
  return joined;
}

class VtkStreamTracerPeer : public Variant {
 public:
  explicit VtkStreamTracerPeer(bool adaptive) : adaptive_(adaptive) {}

  void prepare(const Scene& scene, const RenderSettings& settings) override {
    threads_ = resolve_threads(settings.threads);
    scene_ = load_flow_scene(scene);
    settings_ = parse_streamline_settings(scene, scene_);
    // fcv's seeds: those of the fast variant's lines (table-streamlines' grid and DOI)
    grid_ = grid_over(*scene_.mesh, scene_.longest_side, scene_.file);
    {
      RedirectionTable table(*scene_.mesh, grid_, threads_, scene_.file, TetRaster::Span);
      grid_.cell = std::move(table.cells);
    }
    lookup_arrays({}, scene_.mesh->cell_count(), doi_per_cell_blocked(scene_, threads_), grid_, threads_, scene_.file);
    seeds_ = compute_streamlines(scene_, grid_, settings_, VelocityLookup::Table, false, threads_).seeds;
    source_ = velocity_source(*scene_.mesh, settings_);
    seed_points_ = seed_source(seeds_);

    const auto b = scene_.mesh->bounds();
    const double voxel = std::min({grid_.spacing[0], grid_.spacing[1], grid_.spacing[2]});
    h_max_ = streamline_max_step(grid_, settings_, false);
    tracer_ = vtkSmartPointer<vtkStreamTracer>::New();
    tracer_->SetInputData(source_);
    tracer_->SetSourceData(seed_points_);
    tracer_->SetInputArrayToProcess(0, 0, 0,
                                    settings_.velocity_at_points ? vtkDataObject::FIELD_ASSOCIATION_POINTS
                                                                 : vtkDataObject::FIELD_ASSOCIATION_CELLS,
                                    settings_.velocity.c_str());
    tracer_->SetInterpolatorTypeToDataSetPointLocator();
    if (adaptive_)
      tracer_->SetIntegratorTypeToRungeKutta45();
    else
      tracer_->SetIntegratorTypeToRungeKutta4();
    tracer_->SetIntegrationDirectionToBoth();
    tracer_->SetIntegrationStepUnit(vtkStreamTracer::LENGTH_UNIT);
    tracer_->SetInitialIntegrationStep(std::min(settings_.step, h_max_));
    tracer_->SetMinimumIntegrationStep(kMinStepVoxels * voxel);
    tracer_->SetMaximumIntegrationStep(h_max_);
    tracer_->SetMaximumError(std::max(settings_.tolerance, kTableTolerance) * (b[1] - b[0]).norm());
    tracer_->SetMaximumPropagation(settings_.max_length / 2);
    tracer_->SetMaximumNumberOfSteps(kMaxStepsPerDirection);
    tracer_->SetTerminalSpeed(settings_.min_speed);
    tracer_->SetComputeVorticity(false);
    vtk_smp().Initialize(threads_);
  }

  RenderOutput render() override {
    vtk_smp().Initialize(threads_);  // another variant may have changed it since prepare
    tracer_->Modified();             // every frame traces again
    const auto t0 = std::chrono::steady_clock::now();
    tracer_->Update();
    const double integrate_ms = ms_since(t0);

    StreamlineResult r;
    double steps = 0;
    r.lines = join_halves(tracer_->GetOutput(), settings_.velocity, seeds_.size(), r.seeds, steps);
    std::size_t points = 0;
    for (const Polyline& l : r.lines) points += l.points.size();
    RenderOutput out;
    out.counters = {{"lines", double(r.lines.size())},
                    {"points", double(points)},
                    {"seeds", double(seeds_.size())},
                    {"vtk_steps", steps},
                    {"integrate_ms", integrate_ms},
                    {"h_max", h_max_},
                    {"smp_threads", double(vtk_smp().GetEstimatedNumberOfThreads())}};
    add_analytic_distances(r, scene_.analytic_field, h_max_, out.counters);
    out.polylines = std::move(r.lines);
    out.code_path = std::string("vtkStreamTracer ") + (adaptive_ ? "RK45" : "RK4") + " (serial in VTK 9.1), vtkSMPTools " +
                    vtk_smp().GetBackend() + " " + std::to_string(vtk_smp().GetEstimatedNumberOfThreads()) + " threads";
    return out;
  }

  std::size_t model_bytes() const override { return source_ ? std::size_t(source_->GetActualMemorySize()) * 1024 : 0; }

 private:
  bool adaptive_ = true;
  int threads_ = 1;
  FlowScene scene_;
  StreamlineSettings settings_;
  VoxelGrid grid_;
  std::vector<std::array<double, 3>> seeds_;
  vtkSmartPointer<vtkUnstructuredGrid> source_;
  vtkSmartPointer<vtkPolyData> seed_points_;
  vtkSmartPointer<vtkStreamTracer> tracer_;
  double h_max_ = 0;
};

}  // namespace vtk_stream_detail

FCV_REGISTER_VARIANT_FOR_MODES(flowfc_vtk_stream_tracer_rk4, "flowfc", "vtk-stream-tracer-rk4",
                               "peer: VTK 9.1 vtkStreamTracer, fixed-step RK4, its default interpolator (cached point locator), "
                               "both directions, from fcv's seeds",
                               true, {"trace"}, [] { return std::make_unique<vtk_stream_detail::VtkStreamTracerPeer>(false); });
FCV_REGISTER_VARIANT_FOR_MODES(flowfc_vtk_stream_tracer_rk45, "flowfc", "vtk-stream-tracer-rk45",
                               "peer: VTK 9.1 vtkStreamTracer, adaptive RK45 at fcv's fast tolerance, its default interpolator "
                               "(cached point locator), both directions, from fcv's seeds",
                               true, {"trace"}, [] { return std::make_unique<vtk_stream_detail::VtkStreamTracerPeer>(true); });

}  // namespace fcv::flowfc
