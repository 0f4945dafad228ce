#include "accelerated/rbf/octree_cpu.h"

#include "accelerated/rbf/octree_fragments.h"

namespace fcv::rbf {

void OctreeCpu::prepare(const Scene& scene, const RenderSettings& settings) {
  threads_ = settings.threads;
  path_ = selected_gaussian_path(&forced_);
  scene_ = load_rbf_scene(scene, threads_);
  octree_ = std::make_unique<Octree>(*scene_.model, scene_.rbf.octree);
}

RenderOutput OctreeCpu::render() {
  RenderOutput out;
  OctreeWork work;
  double kernel_ms = 0;
  out.field = evaluate_fragments(*octree_, *scene_.frame, threads_, &work, path_, &kernel_ms);
  std::size_t hits = 0;
  out.image = compose_image(*scene_.frame, scene_.rbf, out.field,
                            [&](int, int, const Eigen::Vector3d& x) { return octree_->gradient(x); }, threads_, &hits);
  add_octree_counters(*octree_, *scene_.frame, work, hits, out);
  out.counters["kernel_cpu_ms"] = kernel_ms;
  if (kernel_ms > 0) out.counters["kernel_gflop_per_s_per_core"] = out.counters["gaussian_flops"] / (kernel_ms * 1e6);
  out.code_path = "cpu: " + path_.describe() + (forced_ ? " (FCV_ISA)" : "");
  return out;
}

void add_octree_counters(const Octree& octree, const RenderFrame& frame, const OctreeWork& work, std::size_t gradients,
                         RenderOutput& out) {
  out.counters["fragments"] = double(frame.fragment_count());
  out.counters["gaussians_evaluated"] = work.gaussians;
  out.counters["gaussians_padding"] = work.padding;
  out.counters["gaussian_lane_slots"] = work.lane_slots;
  out.counters["gaussian_flops"] = 25 * work.lane_slots;  // gaussian_batch.h: 25 flops per lane and Gaussian
  out.counters["gaussian_fmas"] = kFmasPerGaussian * work.lane_slots;  // of which FMAs: what an FMA peak measures
  out.counters["fragment_passes"] = work.passes;
  out.counters["gradients"] = double(gradients);
  out.counters["cells"] = double(octree.leaf_count());
  out.counters["max_rbfs_per_cell"] = double(octree.max_rbfs_per_cell());
  double listed = 0;
  for (const OctreeCell& c : octree.cells())
    if (c.leaf()) listed += c.count;
  out.counters["rbfs_listed"] = listed;
}

FCV_REGISTER_VARIANT_FOR_MODES(rbf_octree_cpu, "rbf", "octree-cpu",
                     "adaptive octree of per-cell RBF lists (radius of influence for eps), cell-wise front-to-back "
                     "traversal, threaded float SoA batches; optional n-truncation with corner error, fixed programs",
                     false, kRbfRenderModes, [] { return std::make_unique<OctreeCpu>(); });

}  // namespace fcv::rbf
