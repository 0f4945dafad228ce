// The fast variant of pre-classified voxel objects (thesis §4.5; the model is documented in
// reference/twolevel/voxel_objects.h): shear-warp projection of the voxel lists (shear_warp.h,
// voxel_lists.h), each object a DVR object whose voxels carry the caller's colour and opacity
// (ObjectStyle::voxel_colours). Only voxels of positive opacity are stored; every stored voxel is
// projected onto its nearest base-plane pixel with its opacity corrected for the slice step,
// no interpolation and no shading, and the representatives combine by the global mode as in
// the reference. Images do not depend on the thread count (shear_warp.h).
//
// The lists are built by the direct build for pre-classified voxels (VoxelLists::pre_classified),
// one principal axis at a time, when a view first needs it (Lacroute & Levoy §4.1 keep three
// copies because the view changes while the volume stays; in the interaction loop of §4.5 the
// objects change with every brush, so a frame builds only the copy its view reads: a third of
// the work). The lists are the same, voxel for voxel, as the generic builder's.
#pragma once
#include "accelerated/twolevel/shear_warp.h"
#include "accelerated/twolevel/voxel_lists.h"
#include "reference/twolevel/voxel_objects.h"

#include <array>
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace fcv::shearwarp {

class VoxelObjectsShearWarp {
 public:
  // Validates the objects (InputError naming "voxel objects") and binds them; no list is built yet.
  VoxelObjectsShearWarp(const VoxelObjects& objects, int threads, ShearWarpOptions options = {});

  // Builds the voxel list of the principal axis of `camera`'s view, unless it is built
  // (render does it when needed; this lets a caller time it apart).
  void build_lists_for(const Camera& camera, int threads) const;
  // One frame: premultiplied RGBA over transparent black; `counters` as ShearWarpRenderer::render.
  Image render(const Camera& camera, int threads, std::map<std::string, double>* counters = nullptr) const;
  // The voxel lists built so far (at most three principal axes).
  std::size_t bytes() const;
  // Voxels stored per principal axis (those of positive opacity in a visible object).
  std::size_t stored() const { return stored_; }

 private:
  const VoxelLists& lists_of(int axis, int threads) const;

  std::unique_ptr<BoundScene> bound_;
  std::size_t stored_ = 0;
  ShearWarpOptions options_;
  mutable std::array<std::once_flag, 3> built_;
  mutable std::array<std::unique_ptr<VoxelLists>, 3> lists_;  // lists_[a]: only axis a built
};

}  // namespace fcv::shearwarp
