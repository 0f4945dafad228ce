// Voxel objects by shear-warp (voxel_objects_shear_warp.h): the objects bound as a two-level
// scene (voxel_object_scene), the voxel list of each principal axis built on first use (the
// direct build for pre-classified voxels, VoxelLists::pre_classified), and a renderer per frame.
#include "accelerated/twolevel/voxel_objects_shear_warp.h"

#include "core/parallel.h"

#include <numeric>
#include <vector>

namespace fcv::shearwarp {

VoxelObjectsShearWarp::VoxelObjectsShearWarp(const VoxelObjects& objects, int threads, ShearWarpOptions options)
    : options_(options) {
  validate(objects, "voxel objects");
  VoxelObjectScene s = voxel_object_scene(objects);
  bound_ = std::make_unique<BoundScene>(bind_scene(std::move(s.scene), std::move(s.volume), std::move(s.labels),
                                                   "voxel objects", threads, std::move(s.colours)));
  // The voxels every list stores (VoxelLists: visible object, opacity > 0), counted per slab.
  const BoundScene& b = *bound_;
  const std::size_t slab = std::size_t(b.grid().dims[0]) * std::size_t(b.grid().dims[1]);
  std::vector<std::size_t> per_slab(std::size_t(b.grid().dims[2]), 0);
  parallel_for(0, per_slab.size(), threads, [&](std::size_t k) {
    for (std::size_t v = k * slab; v < (k + 1) * slab; ++v) {
      const int o = b.object_of_label[b.labels.labels[v]];
      per_slab[k] += o >= 0 && b.scene.styles[std::size_t(o)].visible && (*b.voxel_colours)[v][3] > 0;
    }
  });
  stored_ = std::accumulate(per_slab.begin(), per_slab.end(), std::size_t(0));
}

const VoxelLists& VoxelObjectsShearWarp::lists_of(int axis, int threads) const {
  std::call_once(built_[std::size_t(axis)], [&] {
    lists_[std::size_t(axis)] = std::make_unique<VoxelLists>(VoxelLists::pre_classified(*bound_, threads, 1u << axis));
  });
  return *lists_[std::size_t(axis)];
}

void VoxelObjectsShearWarp::build_lists_for(const Camera& camera, int threads) const {
  lists_of(factorize(camera, bound_->grid()).frame.axis, threads);
}

Image VoxelObjectsShearWarp::render(const Camera& camera, int threads, std::map<std::string, double>* counters) const {
  const VoxelLists& lists = lists_of(factorize(camera, bound_->grid()).frame.axis, threads);
  ShearWarpRenderer renderer(*bound_, lists, options_);  // its buffers are per frame
  return renderer.render(camera, threads, counters);
}

std::size_t VoxelObjectsShearWarp::bytes() const {
  std::size_t n = 0;
  for (const auto& l : lists_)
    if (l) n += l->bytes();
  return n;
}

}  // namespace fcv::shearwarp
