// Variant "octree-cpu" of technique "rbf": the octree of §5 (octree.h), fragments reconstructed
// cell by cell on all cores (octree_fragments.h), composited as the reference does. The OpenCL
// variants fall back to it when no OpenCL device is there.
#pragma once
#include "accelerated/rbf/octree.h"
#include "core/registry.h"
#include "reference/rbf/render_frame.h"

#include <memory>
#include <optional>

namespace fcv::rbf {

class OctreeCpu : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override;
  RenderOutput render() override;
  std::size_t model_bytes() const override { return octree_ ? octree_->bytes() : 0; }

 private:
  int threads_ = 0;
  std::shared_ptr<const Model> model_;
  RbfScene rbf_;
  std::optional<RenderFrame> frame_;
  std::unique_ptr<Octree> octree_;
};

// The counters every octree variant reports: "cells" (leaves), "max_rbfs_per_cell", "rbfs_listed".
void add_octree_counters(const Octree& octree, RenderOutput& out);

}  // namespace fcv::rbf
