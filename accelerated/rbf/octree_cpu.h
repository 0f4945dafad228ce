// Variant "octree-cpu" of technique "rbf": the octree of §5 (octree.h), fragments reconstructed
// cell by cell on all cores (octree_fragments.h), composited as the reference does. The OpenCL
// variants fall back to it when no OpenCL device is there.
#pragma once
#include "accelerated/rbf/gaussian_batch.h"
#include "accelerated/rbf/octree.h"
#include "core/registry.h"
#include "reference/rbf/render_frame.h"

#include <memory>

namespace fcv::rbf {

class OctreeCpu : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override;
  RenderOutput render() override;
  std::size_t model_bytes() const override { return octree_ ? octree_->bytes() : 0; }

 private:
  int threads_ = 0;
  GaussianPath path_;  // selected_gaussian_path() at prepare (FCV_ISA or the widest ISA the CPU has)
  bool forced_ = false;
  LoadedRbfScene scene_;
  std::unique_ptr<Octree> octree_;
};

struct OctreeWork;
// The counters every octree variant reports: "cells" (leaves), "max_rbfs_per_cell", "rbfs_listed",
// "fragments", "gaussians_evaluated" (padding included; isosurface gradients are counted in
// "gradients"), "gaussians_padding", "fragment_passes", "gaussian_lane_slots" (what the batches
// compute, idle lanes included: it depends on the batch width), "gaussian_flops" (25 per lane slot,
// gaussian_batch.h), "gaussian_fmas" (8 of them per lane slot, kFmasPerGaussian: the work an FMA
// peak measures) and "gradients". octree-cpu adds "kernel_cpu_ms" (time in the batches, summed
// over threads) and "kernel_gflop_per_s_per_core" (gaussian_flops / kernel_cpu_ms), rates that
// fcv compare does not judge as work.
void add_octree_counters(const Octree& octree, const RenderFrame& frame, const OctreeWork& work, std::size_t gradients,
                         RenderOutput& out);

}  // namespace fcv::rbf
