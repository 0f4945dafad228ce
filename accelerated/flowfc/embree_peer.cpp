// The "embree-bvh" peer of flowfc's resample mode (thesis §4.3, TECHNIQUES.md §3 "peers"):
// voxel centres located the way Embree's users locate points in a mesh. A user geometry of one
// primitive per cell, its bounding box (rtcNewGeometry RTC_GEOMETRY_TYPE_USER with a bounds
// callback; the boxes widened to cover every point cell_contains accepts), Embree's BVH over them
// (default build quality), and one rtcPointQuery of radius 0 per voxel centre; the query
// callback tests each cell whose box holds the centre with the reference's exact test
// (flow_cells.h cell_contains) and keeps the smallest containing cell ID (the reference's tie
// rule), so the answer is the reference's and independent of Embree's traversal order. Threads
// over z layers (rtcPointQuery is thread-safe): every voxel is written by one thread, the same grid
// for any thread count. The attributes and the DOI by lookup through the cell (resample.h
// lookup_arrays), as every variant. The locator is built inside the frame (users build it for
// each resample): its time and Embree's memory (rtcSetDeviceMemoryMonitorFunction) are counters.
#include "core/error.h"
#include "core/parallel.h"
#include "core/registry.h"
#include "reference/flowfc/flow_cells.h"
#include "reference/flowfc/flowfc_scene.h"
#include "reference/flowfc/resample.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace fcv::flowfc {
namespace embree_detail {

// Relative widening of a cell's box (its extent times this, and at least a few float ulps): the
// points cell_contains accepts within kContainmentTolerance just outside the cell, and the
// rounding of the double corners to Embree's floats, stay inside the box.
constexpr double kEmbreeBoxPadding = 1e-6;
// The same relative to the coordinates' magnitude: far above a float's rounding (6e-8 relative).
constexpr double kEmbreeFloatPadding = 1e-6;

double embree_ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Embree's allocations as the device reports them (bytes now and the peak).
struct EmbreeMemory {
  std::atomic<long long> current{0}, peak{0};
};
bool embree_memory_monitor(void* user, ssize_t bytes, bool /*post*/) {
  auto* m = static_cast<EmbreeMemory*>(user);
  const long long now = m->current.fetch_add(bytes) + bytes;
  long long p = m->peak.load();
  while (now > p && !m->peak.compare_exchange_weak(p, now)) {
  }
  return true;
}

// The cells' float boxes, the user geometry's primitives.
struct CellBoxes {
  std::vector<RTCBounds> boxes;
};
void embree_cell_bounds(const RTCBoundsFunctionArguments* args) {
  const auto* c = static_cast<const CellBoxes*>(args->geometryUserPtr);
  *args->bounds_o = c->boxes[args->primID];
}

CellBoxes make_cell_boxes(const Mesh& mesh, int threads) {
  CellBoxes c;
  const std::size_t cells = mesh.cell_count();
  c.boxes.resize(cells);
  constexpr std::size_t kCellsPerTask = 1 << 14;
  parallel_for(0, (cells + kCellsPerTask - 1) / kCellsPerTask, threads, [&](std::size_t task) {
    std::vector<Eigen::Vector3d> pts;
    for (std::size_t cell = task * kCellsPerTask; cell < std::min(cells, (task + 1) * kCellsPerTask); ++cell) {
      if (mesh.is_structured()) {
        pts = cell_points(mesh, cell);
      } else {
        pts.clear();
        for (auto k = mesh.cell_offsets[cell]; k < mesh.cell_offsets[cell + 1]; ++k) pts.push_back(mesh.points[std::size_t(mesh.connectivity[std::size_t(k)])]);
      }
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
      for (const auto& p : pts) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      RTCBounds& b = c.boxes[cell];
      if (pts.empty()) {  // no points: an empty box far away from every query (never a candidate)
        b = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(), std::numeric_limits<float>::max(), 0,
             std::numeric_limits<float>::max(), std::numeric_limits<float>::max(), std::numeric_limits<float>::max(), 0};
        continue;
      }
      const Eigen::Vector3d pad = ((hi - lo) * kEmbreeBoxPadding).cwiseMax(lo.cwiseAbs().cwiseMax(hi.cwiseAbs()) * kEmbreeFloatPadding);
      const Eigen::Vector3d l = lo - pad, h = hi + pad;
      b.lower_x = std::nextafter(float(l.x()), -std::numeric_limits<float>::infinity());
      b.lower_y = std::nextafter(float(l.y()), -std::numeric_limits<float>::infinity());
      b.lower_z = std::nextafter(float(l.z()), -std::numeric_limits<float>::infinity());
      b.upper_x = std::nextafter(float(h.x()), std::numeric_limits<float>::infinity());
      b.upper_y = std::nextafter(float(h.y()), std::numeric_limits<float>::infinity());
      b.upper_z = std::nextafter(float(h.z()), std::numeric_limits<float>::infinity());
      b.align0 = b.align1 = 0;
    }
  });
  return c;
}

// What one point query carries: the exact centre, the best cell so far, the tests made.
struct EmbreeQuery {
  const Mesh* mesh = nullptr;
  Eigen::Vector3d p;
  std::int32_t best = kOutsideCell;
  std::size_t tests = 0;
};
bool embree_locate_callback(RTCPointQueryFunctionArguments* args) {
  auto* q = static_cast<EmbreeQuery*>(args->userPtr);
  const auto cell = std::int32_t(args->primID);
  if (q->best != kOutsideCell && cell >= q->best) return false;  // cannot win the tie rule
  ++q->tests;
  if (cell_contains(*q->mesh, std::size_t(cell), q->p).inside) q->best = cell;
  return false;  // the query's radius is unchanged
}

class EmbreeBvhPeer : public Variant {
 public:
  ~EmbreeBvhPeer() override {
    if (device_) rtcReleaseDevice(device_);
  }

  void prepare(const Scene& scene, const RenderSettings& settings) override {
    scene_ = load_flow_scene(scene);
    threads_ = resolve_threads(settings.threads);
    const std::string config = "threads=" + std::to_string(threads_);
    device_ = rtcNewDevice(config.c_str());
    if (!device_) throw std::runtime_error("embree-bvh: rtcNewDevice failed (error " + std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
    rtcSetDeviceMemoryMonitorFunction(device_, embree_memory_monitor, &memory_);
    geometry_ = grid_over(*scene_.mesh, scene_.longest_side, scene_.file);
    doi_ = doi_per_cell_blocked(scene_, threads_);
  }

  RenderOutput render() override {
    RenderOutput out;
    const Mesh& mesh = *scene_.mesh;
    const auto t_build = std::chrono::steady_clock::now();
    const long long bytes_before = memory_.current.load();
    CellBoxes boxes = make_cell_boxes(mesh, threads_);
    RTCScene rtc_scene = rtcNewScene(device_);
    RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(geom, unsigned(boxes.boxes.size()));
    rtcSetGeometryUserData(geom, &boxes);
    rtcSetGeometryBoundsFunction(geom, embree_cell_bounds, &boxes);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(rtc_scene, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(rtc_scene);
    const double build_ms = embree_ms_since(t_build);
    const long long bvh_bytes = memory_.current.load() - bytes_before;
    const std::size_t locator_bytes = std::size_t(std::max(0LL, bvh_bytes)) + boxes.boxes.size() * sizeof(RTCBounds);

    const auto t_locate = std::chrono::steady_clock::now();
    VoxelGrid grid = geometry_;
    grid.cell.assign(grid.voxels(), kOutsideCell);
    std::vector<std::size_t> tests(std::size_t(grid.dims[2]), 0);
    parallel_for(0, std::size_t(grid.dims[2]), threads_, [&](std::size_t k) {
      RTCPointQueryContext context;
      for (int j = 0; j < grid.dims[1]; ++j)
        for (int i = 0; i < grid.dims[0]; ++i) {
          const auto c = grid.centre(i, j, int(k));
          EmbreeQuery q;
          q.mesh = &mesh;
          q.p = {c[0], c[1], c[2]};
          RTCPointQuery query;
          query.x = float(c[0]);
          query.y = float(c[1]);
          query.z = float(c[2]);
          query.time = 0;
          query.radius = 0;
          rtcInitPointQueryContext(&context);
          rtcPointQuery(rtc_scene, &query, &context, embree_locate_callback, &q);
          grid.cell[grid.index(i, j, int(k))] = q.best;
          tests[k] += q.tests;
        }
    });
    const double locate_ms = embree_ms_since(t_locate);
    rtcReleaseScene(rtc_scene);

    const auto t_lookup = std::chrono::steady_clock::now();
    lookup_arrays(scene_.lookup_cells, mesh.cell_count(), doi_, grid, threads_, scene_.file);
    const double lookup_ms = embree_ms_since(t_lookup);

    std::size_t inside = 0, candidate_tests = 0;
    for (auto c : grid.cell) inside += c != kOutsideCell;
    for (auto t : tests) candidate_tests += t;
    out.counters = {{"voxels", double(grid.voxels())},
                    {"voxels_inside", double(inside)},
                    {"cells", double(mesh.cell_count())},
                    {"candidate_tests", double(candidate_tests)},
                    {"locator_build_ms", build_ms},
                    {"locate_ms", locate_ms},
                    {"lookup_ms", lookup_ms},
                    {"locator_bytes", double(locator_bytes)},
                    {"embree_peak_bytes", double(memory_.peak.load())},
                    {"bytes_per_voxel", double(locator_bytes) / double(std::max<std::size_t>(1, grid.voxels()))}};
    out.grid = std::move(grid);
    return out;
  }

  std::size_t model_bytes() const override { return scene_.mesh ? scene_.mesh->bytes() : 0; }

 private:
  FlowScene scene_;
  int threads_ = 1;
  RTCDevice device_ = nullptr;
  EmbreeMemory memory_;
  VoxelGrid geometry_;
  std::vector<double> doi_;
};

}  // namespace embree_detail

FCV_REGISTER_VARIANT_FOR_MODES(flowfc_embree_bvh, "flowfc", "embree-bvh",
                               "peer: Embree 3's BVH over the cells' bounding boxes (user geometry), one rtcPointQuery of radius 0 per voxel "
                               "centre, the exact cell test in the callback, smallest containing ID",
                               true, {"resample"}, [] { return std::make_unique<embree_detail::EmbreeBvhPeer>(); });

}  // namespace fcv::flowfc
