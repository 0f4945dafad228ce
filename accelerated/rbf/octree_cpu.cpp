#include "accelerated/rbf/octree_cpu.h"

#include "accelerated/rbf/octree_fragments.h"

namespace fcv::rbf {

void OctreeCpu::prepare(const Scene& scene, const RenderSettings& settings) {
  threads_ = settings.threads;
  model_ = load_scene_model(scene, threads_);
  rbf_ = parse_rbf_scene(scene, *model_);
  frame_.emplace(scene, *model_, rbf_);
  octree_ = std::make_unique<Octree>(*model_, rbf_.octree);
}

RenderOutput OctreeCpu::render() {
  RenderOutput out;
  OctreeWork work;
  out.field = evaluate_fragments(*octree_, *frame_, threads_, &work);
  std::size_t hits = 0;
  out.image = compose_image(*frame_, rbf_, out.field, [&](int, int, const Eigen::Vector3d& x) { return octree_->gradient(x); },
                            threads_, &hits);
  out.counters["fragments"] = double(frame_->fragment_count());
  out.counters["gaussians_evaluated"] = work.gaussians;  // isosurface gradients are counted in "gradients"
  out.counters["gaussians_padding"] = work.padding;
  out.counters["fragment_passes"] = work.passes;
  out.counters["gradients"] = double(hits);
  add_octree_counters(*octree_, out);
  return out;
}

void add_octree_counters(const Octree& octree, RenderOutput& out) {
  out.counters["cells"] = double(octree.leaf_count());
  out.counters["max_rbfs_per_cell"] = double(octree.max_rbfs_per_cell());
  double listed = 0;
  for (const OctreeCell& c : octree.cells())
    if (c.leaf()) listed += c.count;
  out.counters["rbfs_listed"] = listed;
}

FCV_REGISTER_VARIANT(rbf_octree_cpu, "rbf", "octree-cpu",
                     "adaptive octree of per-cell RBF lists (radius of influence for eps), cell-wise front-to-back "
                     "traversal, threaded float SoA batches; optional n-truncation with corner error, fixed programs",
                     false, [] { return std::make_unique<OctreeCpu>(); });

}  // namespace fcv::rbf
