// The voxel lists of the shear-warp variants (thesis §2.4 "Implementation", after Lacroute &
// Levoy 1994): every object is stored as the list of its member voxels only (position, value,
// quantized gradient, and the classification its mode needs), replicated for the three
// principal axes and sorted by the coordinate along each. The voxels of one object at one
// depth form a RenderListEntry; the entries of all objects are merged into one RenderList per
// principal axis, sorted by depth. Empty space is never stored, so it is skipped for free.
//
// Beyond membership, a voxel is left out when no style of its object can draw it (a DVR voxel
// the transfer function, or its own voxel colour, makes fully transparent, a contour voxel with
// surfaceness g = 0 — thesis §3.3: "only voxels with g > 0 are stored" —, a surface voxel below
// the iso-value).
// Each voxel keeps the length of its style's run along the axis (run_before/run_after), so
// that the projection still splits a ray where it really leaves the object, as the
// reference's segments do, and not where it merely crosses left-out voxels.
//
// Clipping planes (thesis §2.3.4) are applied by moving the removed voxels of every entry
// behind the entry's end mark; the voxels kept are grouped by the style they are drawn in
// (the object's, or the style of a clipped part). Nothing is re-sorted across entries.
#pragma once
#include "accelerated/twolevel/gradient_code.h"
#include "reference/twolevel/bound_scene.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace fcv::shearwarp {

// The index axes of a principal axis: voxels lie in slices along `axis`, each slice a grid of
// rows (`row` axis) of columns (`column` axis), like Lacroute & Levoy's permuted object space.
struct AxisFrame {
  int axis = 2, column = 0, row = 1;
  static AxisFrame of(int principal) { return {principal, (principal + 1) % 3, (principal + 2) % 3}; }
  // Index coordinates of (column, row) in slice `depth`.
  std::array<int, 3> index(int column_coord, int row_coord, int depth) const {
    std::array<int, 3> p{};
    p[std::size_t(axis)] = depth;
    p[std::size_t(column)] = column_coord;
    p[std::size_t(row)] = row_coord;
    return p;
  }
};

// One stored voxel in the list of one principal axis (32 bytes: two per cache line).
struct ListVoxel {
  std::uint16_t column = 0, row = 0;
  std::uint16_t normal = 0;                     // quantized gradient direction (gradient_code.h)
  std::uint16_t run_before = 0, run_after = 0;  // voxels of the same style right before / after it along the axis
  std::uint16_t unused = 0;
  float value = 0;
  // The classification by the style the voxel is drawn in (VoxelLists::classify):
  //   dvr: transfer-function colour (r, g, b) and opacity x modulation;
  //   dvr with voxel colours (ObjectStyle::voxel_colours): the caller's colour and opacity;
  //   mip, lmip, surface: [0] = modulation;  contour: [0] = g, [1] = modulation, [2] = level-line weight x g x modulation.
  std::array<float, 4> sample{};
};
static_assert(sizeof(ListVoxel) == 32);

// The classification ListVoxel::sample of a sample drawn in a visible `style` without voxel
// colours, from its value, gradient magnitude (read by contours only), opacity modulation
// (thesis §2.3.4) and index position (contour level lines): the voxels' own quantities
// (VoxelLists::classify) or those resampled between them (bilinear_shear_warp.h). X-ray: zeros.
std::array<float, 4> classify_sample(const ObjectStyle& style, float value, double gradient_magnitude,
                                     double modulation, const Eigen::Vector3d& p_index);

// Voxels [begin, end) of an entry drawn in one style.
struct StyleRun {
  int style = -1;
  std::uint32_t begin = 0, end = 0;
};

struct RenderListEntry {
  int object = -1;
  int depth = 0;
  std::uint32_t begin = 0, end = 0;  // the entry's voxels in RenderList::voxels, by row then column
  std::uint32_t end_mark = 0;        // [end_mark, end): removed by clipping planes
  std::vector<StyleRun> runs;        // [begin, end_mark), one run per style drawn
};

struct RenderList {
  AxisFrame frame;
  int depth_count = 0;
  std::vector<ListVoxel> voxels;         // grouped by entry, in entry order
  // (row << 16) | column of every voxel, in the same order: what early ray termination
  // searches to pass over the voxels behind opaque pixels (8x less memory than the voxels).
  std::vector<std::uint32_t> keys;
  std::vector<RenderListEntry> entries;  // by depth, then object
};

class VoxelLists {
 public:
  // Built once per volume + segmentation + styles (untimed), with gradient directions
  // quantized to `gradient_bits` bits (gradient_code.h). `scene` must outlive the lists.
  VoxelLists(const BoundScene& scene, int threads, int gradient_bits = kDefaultGradientBits);

  // The same lists, built directly for a scene of pre-classified voxel objects (thesis §4.5;
  // reference/twolevel/voxel_objects.h): every style draws voxel colours and there are no
  // clipping planes, so a voxel is stored iff its object is visible and its opacity > 0, each
  // entry is one style run, and the classification is the voxel's colour. One pass per axis
  // over the slices (parallel, each slice's voxels written at offsets counted beforehand, so
  // the layout does not depend on the thread count) instead of the generic sort, partition
  // and classification. Equal, field by field, to VoxelLists(scene, threads, gradient_bits).
  // Only the principal axes in `axes` (bit a: axis a) are built; the others stay empty (a
  // renderer reads the list of its view's principal axis only). Throws std::invalid_argument
  // unless pre_classified_scene(scene).
  static VoxelLists pre_classified(const BoundScene& scene, int threads, unsigned axes = 7u,
                                   int gradient_bits = kDefaultGradientBits);
  static bool pre_classified_scene(const BoundScene& scene);

  // The quantization of the voxels' `normal` codes.
  const DirectionCode& code() const { return code_; }

  const RenderList& list(int axis) const { return lists_[std::size_t(axis)]; }
  // For a renderer that rewrites the samples of its own lists every frame (the bilinear
  // variant, bilinear_shear_warp.h): the voxels' fields may change, the entries, runs and keys not.
  RenderList& mutable_list(int axis) { return lists_[std::size_t(axis)]; }
  // Voxels stored per principal axis (each is stored three times; by the axes built).
  std::size_t stored() const {
    return std::max({lists_[0].voxels.size(), lists_[1].voxels.size(), lists_[2].voxels.size()});
  }
  std::size_t bytes() const;

  // After a change of the clipping planes: re-partitions every entry (behind the end mark:
  // removed; before it: grouped by style), re-classifies its voxels and updates their runs.
  void apply_clipping(int threads = 0);
  // After a change of a style's transfer function, modulation or contour window (that does
  // not change which voxels are stored): recomputes the voxels' classification.
  void classify(int threads = 0);

 private:
  struct Empty {};
  VoxelLists(const BoundScene& scene, int gradient_bits, Empty) : scene_(&scene), code_(gradient_bits) {}
  void build_axis(int axis, const std::vector<std::uint16_t>& normals);
  void build_pre_classified_axis(int axis, const std::vector<std::int16_t>& stored_object,
                                 const std::vector<std::int16_t>& object, int threads);
  void partition_entry(RenderList& list, RenderListEntry& entry);
  void classify_entry(RenderList& list, const RenderListEntry& entry);
  void update_runs(int threads);

  const BoundScene* scene_;
  DirectionCode code_;
  std::array<RenderList, 3> lists_;
};

}  // namespace fcv::shearwarp
