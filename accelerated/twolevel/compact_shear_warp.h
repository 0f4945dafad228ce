// Shear-warp projection of the compact voxel lists (compact_lists.h; thesis §2.4
// "Implementation", Lacroute & Levoy 1994): the renderer of shear_warp.h, with the same
// factorization, two-level base-plane buffers (local object buffer, global buffer, flush on a
// change of style or a new crossing), every local and global mode, clipping (by the lists'
// style runs), voxel colours, early ray termination and warp; only the walk differs. It walks
// each style run's spans: one base-plane row per span and, in parallel views, one base-plane
// pixel per voxel along it; behind an opaque base-plane pixel it passes over the span's voxels
// up to the next open pixel of the row by arithmetic (Lacroute & Levoy §4.1: the run-length
// encoded voxel scanline traversed against the opaque-pixel links of the intermediate image)
// instead of searching a key per voxel.
//
// Accuracy contract: from the same float classification (CompactLists made from VoxelLists)
// the image is the same bit for bit as ShearWarpRenderer's over those VoxelLists, and so are
// the counters voxels_processed and voxels_visited (the same voxels are projected and passed
// over); voxels_stored counts the voxels of the style runs (without those clipped away).
// Threads own bands of base-plane scanlines: images do not depend on the thread count.
#pragma once
#include "accelerated/twolevel/compact_lists.h"
#include "accelerated/twolevel/projection_kernels.h"
#include "accelerated/twolevel/shear_warp.h"

#include <map>
#include <string>
#include <vector>

namespace fcv::shearwarp {

// The classification bits of the quantized variant (shearwarp-compact-q-ert), and the largest
// difference of an image channel from the float classification's image that the tests accept:
// kQuantizedImageBound without early ray termination (measured, not derived: the rounding of
// opacities accumulates along a ray through the opacity correction, whose slope grows without
// bound towards opacity 1 on the half steps of the front and back slices; measured at most
// 2.5e-4 on the random DVR scenes of tests/twolevel/compact_lists_test.cpp, where 4 bits give
// 0.1 or more), plus, with termination at opacity t, what a pixel that now terminates one
// voxel earlier leaves out: at most its remaining transparency 1 - t times the brightest shaded
// colour (ambient + diffuse + specular for white), as in the shear-warp termination test.
constexpr int kQuantizedClassificationBits = 12;
constexpr double kQuantizedImageBound = 1e-3;
inline double quantized_image_bound(double termination_opacity, const PhongMaterial& m) {
  const double terminated = termination_opacity <= 1 ? (1 - termination_opacity) * (m.ambient + m.diffuse + m.specular) : 0;
  return kQuantizedImageBound + terminated;
}

class CompactShearWarpRenderer {
 public:
  // `scene` and `lists` must outlive the renderer. options.record_order is not supported (ignored).
  CompactShearWarpRenderer(const BoundScene& scene, const CompactLists& lists, ShearWarpOptions options = {});

  // One frame: premultiplied RGBA over transparent black; counters as ShearWarpRenderer's,
  // plus spans_stored (spans of the view's principal axis).
  Image render(const Camera& camera, int threads, std::map<std::string, double>* counters = nullptr);
  const Factorization& factorization() const { return factorization_; }

 private:
  struct LocalPixel {
    int style = -1;      // the style whose representative is being accumulated; -1 none
    int last_depth = 0;  // the slice of the last voxel added
    float state[kernels::kStateSize] = {0, 0, 0, 0, 0, 0};
  };
  struct GlobalPixel {
    float rgba[4] = {0, 0, 0, 0};
    float best = -1;     // global MIP: intensity of the representative kept
  };
  using Frame = kernels::Frame;
  struct PendingVoxel {  // a voxel of a run found on an open pixel
    std::uint32_t at, pixel;
    int column, row;
  };

  void project_band(const Frame& frame, int row_begin, int row_end, std::size_t& processed, std::size_t& visited);
  template <int K, bool Perspective, bool Coded>
  std::size_t project_run(const Frame& frame, const CompactEntry& entry, const CompactRun& run, int row_begin,
                          int row_end, std::size_t& visited, std::vector<PendingVoxel>& pending);
  void flush(const Frame& frame, std::size_t pixel);

  const BoundScene* scene_;
  const CompactLists* lists_;
  ShearWarpOptions options_;
  kernels::ViewTables tables_;
  std::vector<int> kernel_of_style_;
  Factorization factorization_;
  std::vector<LocalPixel> local_;
  std::vector<GlobalPixel> global_;
  kernels::OpaqueLinks opaque_;
};

}  // namespace fcv::shearwarp
