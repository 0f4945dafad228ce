// Shear-warp with bilinear slice resampling (Lacroute & Levoy, SIGGRAPH 1994, §3 and §4.2:
// "the voxel scanlines are resampled into the intermediate image scanlines with a bilinear
// filter"; under a parallel projection every voxel of a slice has the same resampling weights).
//
// shear_warp.h composites, at base-plane pixel (x, y) of slice k, the voxel whose nearest
// base-plane pixel it is. The ray of that pixel actually crosses slice k at the continuous
// slice position p = ((x - column_offset_k) / scale_k, (y - row_offset_k) / scale_k) (parallel
// views: scale 1, p = voxel - the slice's sub-pixel shift, the same for every voxel of the slice;
// perspective views: per voxel). This variant composites the sample at p instead: every frame,
// each stored voxel of the view's principal axis is replaced by the bilinear resampling of its
// slice at the point of the pixel it projects onto, and the shear-warp projection of
// shear_warp.h (its factorization, lists, buffers, per-mode kernels and warp) runs unchanged.
//
// What "interpolate" means under the two-level semantics is what the reference does
// (reference/twolevel/ray_caster.cpp):
//  - which object a sample belongs to is the label of its nearest voxel: the reference's
//    segments follow the cells of nearest-label lookup, and p lies in the cell of the voxel
//    that projects onto the pixel (|p - voxel| <= 1/2 per axis under parallel projection).
//    So the pixels sampled and the segment order are those of the nearest variant: one sample
//    per slice per pixel whose nearest voxel is stored;
//  - the value, the gradient and the distance fields are interpolated over all four neighbours
//    whatever their labels (Sampler::value: sample_trilinear over the whole volume; gradient():
//    sample_gradient), and then classified by the sample's own style: transfer function,
//    modulation, surfaceness, level lines at p (interpolate, then classify, as the reference
//    does; not Lacroute & Levoy's interpolation of classified voxels);
//  - pre-classified voxel colours (ObjectStyle::voxel_colours) are interpolated premultiplied,
//    the neighbours of other labels counting as transparent, without renormalization
//    (TwoLevelRayCaster::voxel_colour).
// What remains different from the reference: one sample per slice instead of the fine step
// (along the ray), the voxels left out of the lists (a left-out neighbour still contributes its
// value to a stored voxel's sample, but a pixel whose nearest voxel was left out, e.g. a
// transparent DVR voxel next to opaque ones, gets no sample), and the 12-bit quantization of the
// interpolated gradient directions.
//
// Every local mode (dvr, mip, lmip, surface, xray, contour with every compositing) and both
// global modes are covered, for parallel and perspective views (perspective: the weights vary
// per voxel, as the slice is also scaled). Resampling runs over every stored voxel before the
// projection, so early ray termination saves projection work only. Resampling writes each stored
// voxel from the volume only, in parallel over entries: images do not depend on the thread count.
#pragma once
#include "accelerated/twolevel/shear_warp.h"
#include "accelerated/twolevel/voxel_lists.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace fcv::shearwarp {

// The bilinear interpolation of one slice at a continuous position: the four neighbouring
// voxels and their weights. Outside [0, dims - 1] the position is clamped to the border, like
// sample_trilinear (core/sampling.h).
struct SliceSample {
  int column[2] = {0, 0}, row[2] = {0, 0}, depth = 0;
  double weight[4] = {1, 0, 0, 0};  // (c0, r0), (c1, r0), (c0, r1), (c1, r1)
  std::size_t index[4] = {0, 0, 0, 0};  // the same corners in slice-major order (SliceMajorFields)
  // Slice `depth` of `frame` in `grid`, at (column, row) in slice coordinates.
  static SliceSample at(const Grid& grid, const AxisFrame& frame, int depth, double column, double row);
  // A corner's index in the volume's own order (x fastest).
  std::size_t grid_index(const Grid& grid, const AxisFrame& frame, int corner) const {
    const auto p = frame.index(column[corner & 1], row[corner >> 1], depth);
    return grid.index(p[0], p[1], p[2]);
  }
  // The interpolated value of a per-voxel field in slice-major order.
  double of(const float* field) const {
    return weight[0] * field[index[0]] + weight[1] * field[index[1]] + weight[2] * field[index[2]] +
           weight[3] * field[index[3]];
  }
  Eigen::Vector3f of(const Eigen::Vector3f* field) const {
    return float(weight[0]) * field[index[0]] + float(weight[1]) * field[index[1]] +
           float(weight[2]) * field[index[2]] + float(weight[3]) * field[index[3]];
  }
  // The same, of a field in the volume's own order (x fastest).
  double of_grid(const Grid& grid, const AxisFrame& frame, const float* field) const {
    double sum = 0;
    for (int corner = 0; corner < 4; ++corner) sum += weight[corner] * field[grid_index(grid, frame, corner)];
    return sum;
  }
};

// The values and gradients of the volume reordered slice by slice for one principal axis:
// index (depth * rows + row) * columns + column. The lists are in that order inside every
// entry, so resampling streams through these arrays; read in the volume's own order, every
// neighbour along a principal axis other than z is a cache miss (Lacroute & Levoy keep one
// copy of the classified volume per principal axis for the same reason, §4.1).
struct SliceMajorFields {
  AxisFrame frame;
  std::vector<float> value;
  std::vector<Eigen::Vector3f> gradient;  // empty when no mode needs gradients
  SliceMajorFields() = default;
  SliceMajorFields(const BoundScene& scene, int axis, int threads);
  std::size_t bytes() const { return value.size() * sizeof(float) + gradient.size() * sizeof(Eigen::Vector3f); }
};

// DirectionCode::encode by table lookup: the code of the centre of the cell of an octahedral
// map of the upper hemisphere (two-sided shading: a direction and its negation share a code),
// `cells` x `cells` cells. encode() costs an acos and an atan2, which would be most of a
// frame's resampling (measured: half of it on the tooth); the lookup costs a division. It
// differs from encode() only where a cell straddles a code's border: 256 x 256 cells are about
// 0.5 degrees across, against 2.8-degree codes at 12 bits, so a code off by one step at most.
class DirectionLookup {
 public:
  static constexpr int kCells = 256;
  explicit DirectionLookup(const DirectionCode& code);
  std::uint16_t encode(const Eigen::Vector3f& gradient) const {
    const float l1 = std::abs(gradient.x()) + std::abs(gradient.y()) + std::abs(gradient.z());
    if (!(gradient.squaredNorm() > 1e-24f)) return zero_;  // normal_from_gradient's zero gradient
    const float flip = gradient.z() < 0 ? -1.0f : 1.0f;   // the upper hemisphere
    const float u = flip * gradient.x() / l1, v = flip * gradient.y() / l1;
    const int i = std::min(kCells - 1, int(0.5f * (u + v + 1) * kCells));
    const int j = std::min(kCells - 1, int(0.5f * (u - v + 1) * kCells));
    return table_[std::size_t(std::max(i, 0)) * kCells + std::size_t(std::max(j, 0))];
  }

 private:
  std::vector<std::uint16_t> table_;
  std::uint16_t zero_;
};

// The continuous slice position (column, row) where the ray of the base-plane pixel that voxel
// (column, row) of `slice` projects onto crosses that slice (the header's p).
Eigen::Vector2d resampling_position(const Factorization::Slice& slice, bool perspective, int column, int row);

class BilinearShearWarpRenderer {
 public:
  // Builds its own voxel lists (VoxelLists(scene, threads, gradient_bits)), which every frame
  // overwrites for its principal axis, and the slice-major fields of the three axes. `scene` must outlive the renderer.
  BilinearShearWarpRenderer(const BoundScene& scene, int threads, int gradient_bits = kDefaultGradientBits,
                            ShearWarpOptions options = {});
  BilinearShearWarpRenderer(const BilinearShearWarpRenderer&) = delete;  // the projection points at lists_
  BilinearShearWarpRenderer& operator=(const BilinearShearWarpRenderer&) = delete;

  // One frame: resampling, then ShearWarpRenderer::render. Counters: those of
  // ShearWarpRenderer::render, plus voxels_resampled.
  Image render(const Camera& camera, int threads, std::map<std::string, double>* counters = nullptr);

  const VoxelLists& lists() const { return lists_; }
  // The lists and the slice-major fields.
  std::size_t bytes() const;
  const ShearWarpRenderer& projection() const { return renderer_; }

 private:
  // Rewrites value, normal and classification of every stored, drawn voxel of f's principal
  // axis with the resampling of its slice; returns the number of voxels resampled.
  std::size_t resample(const Factorization& f, int threads);

  const BoundScene* scene_;
  VoxelLists lists_;
  std::array<SliceMajorFields, 3> fields_;
  DirectionLookup directions_;
  ShearWarpRenderer renderer_;
};

}  // namespace fcv::shearwarp
