// The MIP ordering of contour rendering (thesis §3.3, "fast implementation"): for MIP of the
// contour intensity I(P, V) = g(|grad|) * s(P, V) (eq. 3.2) the order of projection does not
// matter, so voxels are grouped by their quantized gradient direction and, inside a group,
// sorted by gradient magnitude, descending. All voxels of a group share s(P, V), so a group
// whose first voxel has g * s < epsilon is skipped whole, and inside a group the projection
// stops at the first voxel with g * s < epsilon. Only voxels with g > 0 are stored.
//
// Shear-warp as in accelerated/twolevel/shear_warp.h: every voxel onto its nearest base-plane
// pixel, then the same warp. The image equals the depth-ordered projection of the same voxels
// (variant `shearwarp`) up to epsilon, where the ray crosses its object once (or with global
// MIP, where any number of crossings reduce to one maximum).
//
// How much can be skipped (issue 5's target: >= 75% of the stored voxels; the thesis' Table 3.1
// renders 102k of the head's 366k stored voxels by MIP, 72%). The ordering skips exactly the
// stored voxels with g * s < epsilon, and nothing else can be skipped without changing the
// image: a voxel with I >= epsilon may be a pixel's maximum. With s = (1 - |cos theta|)^n and
// gradient directions spread evenly over the sphere, |cos theta| is uniform on [0, 1], so a
// voxel of surfaceness g >= epsilon is skipped with probability (epsilon / g)^(1/n). At the
// defaults (n = 4, epsilon = 1/255): 25% for g = 1, 36% for g = 0.25, 45% for g = 0.1; 75%
// needs g <= epsilon / 0.75^4 = 0.012 for every stored voxel, or, at g = 1, n >= ln(epsilon) /
// ln(0.75) = 19.3. headsq (n = 4) skips 38-41% by measurement (`fcv run stability`, sweep
// contour-exponent-*: 5% at n = 1, 17% at 2, 38% at 4, 60% at 8, 77% at 16, 88% at 32, the
// same for every gradient code size), as the formula predicts for its mix of g: the 75% target
// is out of reach at n = 4 on this data, and reached from n = 16 on.
#pragma once
#include "accelerated/twolevel/shear_warp.h"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace fcv::shearwarp {

// Contour intensities below this are not projected (one 8-bit grey level).
constexpr double kContourEpsilon = 1.0 / 255.0;

struct OrderedVoxel {
  std::uint16_t index[3] = {0, 0, 0};  // voxel (i, j, k)
  std::uint16_t style = 0;
  float g = 0;           // surfaceness g(|grad|)
  float modulation = 1;
};

// The voxels of one style with one quantized gradient direction, by |grad| descending.
struct DirectionGroup {
  std::uint16_t style = 0;
  std::uint16_t normal = 0;
  std::uint32_t begin = 0, end = 0;
};

class MipOrderedLists {
 public:
  // Throws InputError naming `file` unless every drawn style is a contour in MIP (or MIP with
  // depth cueing) compositing without level lines, and, with several drawn styles, the
  // global mode is MIP. `scene` must outlive the lists.
  // Gradient directions are quantized to `gradient_bits` bits (gradient_code.h).
  MipOrderedLists(const BoundScene& scene, const std::string& file, int threads,
                  int gradient_bits = kDefaultGradientBits);

  const DirectionCode& code() const { return code_; }

  const std::vector<OrderedVoxel>& voxels() const { return voxels_; }
  const std::vector<DirectionGroup>& groups() const { return groups_; }
  std::size_t bytes() const { return voxels_.size() * sizeof(OrderedVoxel) + groups_.size() * sizeof(DirectionGroup); }

 private:
  DirectionCode code_;
  std::vector<OrderedVoxel> voxels_;
  std::vector<DirectionGroup> groups_;
};

class MipOrderedRenderer {
 public:
  MipOrderedRenderer(const BoundScene& scene, const MipOrderedLists& lists, double epsilon = kContourEpsilon)
      : scene_(&scene), lists_(&lists), epsilon_(epsilon) {}
  // Counters: voxels_stored, voxels_processed, groups_skipped, voxels_skipped_fraction.
  Image render(const Camera& camera, int threads, std::map<std::string, double>* counters = nullptr);

 private:
  const BoundScene* scene_;
  const MipOrderedLists* lists_;
  double epsilon_;
  std::vector<ViewWeightTable> view_weights_;
};

}  // namespace fcv::shearwarp
