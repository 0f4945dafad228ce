// A compact layout of the shear-warp voxel lists (issue 13; Lacroute & Levoy 1994 §4.1, the
// run-length encoded voxel scanlines): the same voxels, entries and style runs as VoxelLists
// (voxel_lists.h), in the same order, but
//   - as one 8-byte record per voxel of what every kernel reads (normal code, classification
//     code, the runs along the axis: eight voxels per cache line, one memory stream, which is
//     what the sparse reads of early ray termination need), and beside it, as arrays of their
//     own, the value only where a style of the list reads it (projection_kernels.h: MIP, LMIP,
//     surface and x-ray) and the classification's floats only where they are not palette-coded;
//   - with the positions as spans: per style run, the runs of voxels of one row at consecutive
//     columns (row, first column, first voxel; the length is where the next span starts),
//     instead of a column and a row per voxel, so that the projection walks a span with one
//     base-plane pointer and passes over opaque base-plane pixels span-wise;
//   - with the classification (VoxelLists::classify, four floats) as a 16-bit code into one
//     palette of the distinct classifications of the scene where there are at most 65536 of
//     them (a transfer function of 8- or 16-bit data without per-voxel modulation: one entry per
//     value), else as the four floats. The palette holds the very floats, so the projection reads
//     the same classification either way;
//   - without the voxels behind the end marks (clipped away) and without the search keys.
// Accuracy contract: the compact lists hold exactly the data of the VoxelLists they are made
// from; a renderer over them (compact_shear_warp.h) gives the same image bit for bit.
// Optionally (classification_bits = b > 0), where the classifications as they are do not fit
// the palette, every float of a classification in [0, 1] is rounded to the nearest multiple of
// 1 / (2^b - 1) first, so that the classifications of float data
// (one per value) become few enough for the palette (a transfer function without per-voxel
// modulation: at most 4 (2^b - 1) + 1 distinct per style, one per step of one of its channels).
// Then each channel of a voxel's classification is off by at most 1 / (2 (2^b - 1)); the image
// bound that follows is quantized_image_bound (compact_shear_warp.h).
//
// Bytes per stored voxel (per principal axis; each voxel is stored for the three axes):
// DVR of a palette-coded transfer function 8 (normal 2, classification code 2, the two runs
// along the axis 2 + 2), 24 where the classification is not palette-coded, + 4 where a style
// reads the value; against 36 for VoxelLists (32 + the 4-byte key); plus 8 per span.
#pragma once
#include "accelerated/twolevel/voxel_lists.h"

#include <array>
#include <cstdint>
#include <vector>

namespace fcv::shearwarp {

// Voxels [first, next span's first) of one row at consecutive columns from `column`.
struct CompactSpan {
  std::uint16_t row = 0, column = 0;
  std::uint32_t first = 0;
};
static_assert(sizeof(CompactSpan) == 8);

// The spans [span_begin, span_end) of one style run of an entry (VoxelLists' StyleRun).
struct CompactRun {
  int style = -1;
  std::uint32_t span_begin = 0, span_end = 0;
};

// The style runs [run_begin, run_end) of one object in one slice (VoxelLists' RenderListEntry).
struct CompactEntry {
  int object = -1;
  int depth = 0;
  std::uint32_t run_begin = 0, run_end = 0;
};

// What the kernels read of one stored voxel besides its position, its value and, where the
// list is not palette-coded, its classification.
struct CompactVoxel {
  std::uint16_t normal = 0;                     // ListVoxel::normal
  std::uint16_t code = 0;                       // into CompactLists::palette(), when palette-coded
  std::uint16_t run_before = 0, run_after = 0;  // ListVoxel::run_before / run_after
};
static_assert(sizeof(CompactVoxel) == 8);

struct CompactList {
  AxisFrame frame;
  int depth_count = 0;
  std::vector<CompactEntry> entries;  // by depth, then object (VoxelLists' order)
  std::vector<CompactRun> runs;
  std::vector<CompactSpan> spans;     // by run, each run's by row, then column; then one end mark (first = voxel count)
  // Per voxel, in span order:
  std::vector<CompactVoxel> voxels;
  std::vector<float> value;                   // empty unless a style reads it
  std::vector<std::array<float, 4>> samples;  // the classification, when not palette-coded (else empty)

  std::size_t voxel_count() const { return spans.empty() ? 0 : spans.back().first; }
  std::uint32_t span_length(std::size_t span) const { return spans[span + 1].first - spans[span].first; }
  std::size_t bytes() const;
};

class CompactLists {
 public:
  // The palette's size limit: codes are 16 bits.
  static constexpr std::size_t kPaletteLimit = 65536;

  // From voxel lists of `scene` (every principal axis they hold; `scene` is the scene they
  // were built for, whose styles say which fields to keep). Parallel over the axes.
  CompactLists(const BoundScene& scene, const VoxelLists& lists, int threads = 0, int classification_bits = 0);

  const CompactList& list(int axis) const { return lists_[std::size_t(axis)]; }
  const DirectionCode& code() const { return code_; }
  // The distinct classifications, when they are palette-coded (else empty).
  const std::vector<std::array<float, 4>>& palette() const { return palette_; }
  bool palette_coded() const { return !palette_.empty(); }
  // The bits the classification was rounded to (0: as it is, also where rounding was allowed
  // but the classifications fit the palette as they are).
  int classification_bits() const { return classification_bits_; }
  // Voxels stored per principal axis (the largest of the axes built), as VoxelLists::stored().
  std::size_t stored() const;
  std::size_t bytes() const;

 private:
  DirectionCode code_;
  int classification_bits_ = 0;
  std::array<CompactList, 3> lists_;
  std::vector<std::array<float, 4>> palette_;
};

}  // namespace fcv::shearwarp
