// A two-level or contour scene bound to its data: the parsed scene with its defaults resolved
// against the data (twolevel_scene.h), the gradients and distance fields the modes need, and
// per-voxel queries. The reference ray caster and the shear-warp variants both bind a scene
// with bind_scene(), so they read a scene alike.
#pragma once
#include "core/gradient.h"
#include "core/volume.h"
#include "reference/twolevel/twolevel_scene.h"

#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace fcv {

// Per voxel (x fastest, like the volume): straight colour (r, g, b, already lit) and opacity
// per voxel length, the colours of the styles drawn with ObjectStyle::voxel_colours.
using VoxelColours = std::vector<Eigen::Vector4f>;

// The opacity modulation factor of a style (thesis §2.3.4) at a point, from the gradient
// magnitude there (`gradient_magnitude()`) or the distance there to the object `to_label`
// (`distance(to_label)`), whichever the modulation's source is; each is asked for only when
// needed. One definition for every caller, at voxels or between them (the reference ray
// caster's continuous positions, the bilinear shear-warp's resampled slices).
template <class GradientMagnitude, class Distance>
double modulation_factor(const OpacityModulation& modulation, const GradientMagnitude& gradient_magnitude,
                         const Distance& distance) {
  switch (modulation.source) {
    case OpacityModulation::Source::None: return 1.0;
    case OpacityModulation::Source::GradientMagnitude: return modulation.factor(gradient_magnitude());
    case OpacityModulation::Source::Distance: return modulation.factor(distance(modulation.to_label));
  }
  return 1.0;
}

struct BoundScene {
  TwoLevelScene scene;
  std::shared_ptr<const Volume> volume;
  LabelVolume labels;
  GradientField gradients;                      // empty when no mode needs gradients
  std::map<std::uint16_t, Volume> distances;    // distance field per modulation target label
  DataSummary summary;
  std::vector<int> object_of_label;             // 65536 entries: object index or -1
  double voxel_length = 1;                      // world length of one voxel (smallest spacing)
  std::shared_ptr<const VoxelColours> voxel_colours;  // null unless a style draws voxel colours

  const Grid& grid() const { return volume->grid; }
  // Style index drawn at voxel (i, j, k) of object `object` (-1: dropped by a clipping plane);
  // the first plane that cuts the object and has the voxel on its clipped side decides.
  int style_at(int object, int i, int j, int k) const;
  // Per-voxel opacity modulation of a style (thesis §2.3.4) at voxel (i, j, k).
  double modulation(const ObjectStyle& style, int i, int j, int k) const;
  double gradient_magnitude(int i, int j, int k) const;
};

// `file` names the scene in warnings. `voxel_colours` is needed (one per voxel) when a style
// draws voxel colours (ObjectStyle::voxel_colours), and ignored otherwise.
BoundScene bind_scene(TwoLevelScene scene, std::shared_ptr<const Volume> volume, LabelVolume labels,
                      const std::string& file, int threads,
                      std::shared_ptr<const VoxelColours> voxel_colours = nullptr);

}  // namespace fcv
