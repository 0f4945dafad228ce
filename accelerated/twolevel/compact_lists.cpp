// The compact voxel lists (compact_lists.h): VoxelLists re-laid out as spans and a structure of
// arrays, the classification palette-coded where it fits.
#include "accelerated/twolevel/compact_lists.h"

#include "accelerated/twolevel/projection_kernels.h"
#include "core/parallel.h"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <unordered_map>

namespace fcv::shearwarp {

namespace {

// A classification's four floats as bits (a palette entry is the very floats).
using SampleBits = std::array<std::uint32_t, 4>;
SampleBits sample_bits(const std::array<float, 4>& s) {
  SampleBits b;
  std::memcpy(b.data(), s.data(), sizeof(b));
  return b;
}
struct SampleBitsHash {
  std::size_t operator()(const SampleBits& b) const {
    std::uint64_t h = 0x9e3779b97f4a7c15ull;
    for (std::uint32_t x : b) h = (h ^ x) * 0xff51afd7ed558ccdull;
    return std::size_t(h ^ (h >> 29));
  }
};
using PaletteIndex = std::unordered_map<SampleBits, std::uint16_t, SampleBitsHash>;

// A classification with every float in [0, 1] rounded to the nearest of `steps` + 1 levels
// (steps = 2^bits - 1; bits = 0: as it is).
std::array<float, 4> rounded_classification(const std::array<float, 4>& s, int bits) {
  if (bits == 0) return s;
  const double steps = double((1u << bits) - 1u);
  std::array<float, 4> q = s;
  for (float& x : q)
    if (x >= 0 && x <= 1) x = float(std::round(double(x) * steps) / steps);
  return q;
}

// The distinct classifications of the voxels drawn in every list, in first-met order; empty
// when there are more than CompactLists::kPaletteLimit.
PaletteIndex palette_of(const VoxelLists& lists, int bits, std::vector<std::array<float, 4>>& palette) {
  PaletteIndex index;
  for (int axis = 0; axis < 3; ++axis)
    for (const RenderListEntry& e : lists.list(axis).entries)
      for (const StyleRun& run : e.runs)
        for (std::uint32_t n = run.begin; n < run.end; ++n) {
          const std::array<float, 4> s = rounded_classification(lists.list(axis).voxels[n].sample, bits);
          if (index.emplace(sample_bits(s), std::uint16_t(palette.size())).second) {
            if (palette.size() == CompactLists::kPaletteLimit) {
              palette.clear();
              return {};
            }
            palette.push_back(s);
          }
        }
  return index;
}

}  // namespace

std::size_t CompactList::bytes() const {
  return entries.size() * sizeof(CompactEntry) + runs.size() * sizeof(CompactRun) + spans.size() * sizeof(CompactSpan) +
         voxels.size() * sizeof(CompactVoxel) +
         value.size() * sizeof(float) + samples.size() * sizeof(std::array<float, 4>);
}

CompactLists::CompactLists(const BoundScene& scene, const VoxelLists& lists, int threads, int classification_bits)
    : code_(lists.code()), classification_bits_(classification_bits) {
  if (classification_bits < 0 || classification_bits > 16)
    throw std::invalid_argument("CompactLists: classification_bits must be in [0, 16]");
  bool need_value = false;
  for (const ObjectStyle& style : scene.scene.styles) need_value = need_value || kernels::reads_value(kernels::kernel_of(style));
  // Rounded only where the classifications as they are do not fit the palette.
  PaletteIndex index = palette_of(lists, 0, palette_);
  classification_bits_ = 0;
  if (palette_.empty() && classification_bits > 0) {
    index = palette_of(lists, classification_bits, palette_);
    classification_bits_ = classification_bits;
  }
  const int bits = classification_bits_;
  const bool coded = !palette_.empty();

  parallel_for(0, 3, threads, [&](std::size_t axis) {
    const RenderList& in = lists.list(int(axis));
    CompactList& out = lists_[axis];
    out.frame = in.frame;
    out.depth_count = in.depth_count;
    std::size_t kept = 0;
    for (const RenderListEntry& e : in.entries)
      for (const StyleRun& run : e.runs) kept += run.end - run.begin;
    out.voxels.reserve(kept);
    if (need_value) out.value.reserve(kept);
    if (!coded) out.samples.reserve(kept);

    std::uint32_t at = 0;  // voxels written
    for (const RenderListEntry& e : in.entries) {
      if (e.runs.empty()) continue;
      CompactEntry ce;
      ce.object = e.object;
      ce.depth = e.depth;
      ce.run_begin = std::uint32_t(out.runs.size());
      for (const StyleRun& run : e.runs) {
        CompactRun cr;
        cr.style = run.style;
        cr.span_begin = std::uint32_t(out.spans.size());
        for (std::uint32_t n = run.begin; n < run.end; ++n, ++at) {
          const ListVoxel& v = in.voxels[n];
          const bool continues = n > run.begin && v.row == in.voxels[n - 1].row && v.column == in.voxels[n - 1].column + 1;
          if (!continues) out.spans.push_back({v.row, v.column, at});
          const std::array<float, 4> sample = rounded_classification(v.sample, bits);
          out.voxels.push_back({v.normal, coded ? index.at(sample_bits(sample)) : std::uint16_t(0), v.run_before, v.run_after});
          if (need_value) out.value.push_back(v.value);
          if (!coded) out.samples.push_back(sample);
        }
        cr.span_end = std::uint32_t(out.spans.size());
        out.runs.push_back(cr);
      }
      ce.run_end = std::uint32_t(out.runs.size());
      out.entries.push_back(ce);
    }
    out.spans.push_back({0, 0, at});  // the end mark: the last span's length
  });
}

std::size_t CompactLists::stored() const {
  return std::max({lists_[0].voxel_count(), lists_[1].voxel_count(), lists_[2].voxel_count()});
}

std::size_t CompactLists::bytes() const {
  return lists_[0].bytes() + lists_[1].bytes() + lists_[2].bytes() + palette_.size() * sizeof(std::array<float, 4>);
}

}  // namespace fcv::shearwarp
