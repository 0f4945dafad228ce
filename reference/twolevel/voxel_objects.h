// Pre-classified voxel objects (RTVR's objects, thesis §4.5: "we build up RTVR-objects for every
// representation of a user's particular interest"), drawn by the two-level renderers.
//
// The model: every voxel belongs to at most one object (its label, 0 = none) and carries its
// own colour, already lit by the caller, and its own opacity per voxel length (the length of
// one voxel of the smallest spacing), both straight (not premultiplied). No transfer function,
// no modulation and no further shading apply; each object is one DVR object of two-level
// volume rendering (thesis §2.3.2) with the per-voxel colours as its classification
// (ObjectStyle::voxel_colours), its representatives combined by the global mode (dvr: "over"
// front to back; mip: the most opaque representative). `visible` and the object-wide
// `opacity` of each ObjectStyle apply as for any object; its mode must be dvr and its colour,
// transfer function and contour fields are ignored.
//
// The reference (render_voxel_objects_reference, fcv's two-level ray caster,
// ray_caster.h) samples an object's segment of a ray at the midpoints of the fine-step
// intervals (0.25 voxel) by trilinear interpolation of that object's own premultiplied colours,
// the voxels of every other object counting as transparent, and corrects the opacity for the
// interval's length, alpha' = 1 - (1 - alpha)^length (voxel_colour_sample, representative.h).
// Like every volume of the ray caster, the field exists between the outermost voxel centres.
// The fast variant (accelerated/twolevel/voxel_objects_shear_warp.h) projects every voxel's
// colour to its nearest base-plane pixel (shear-warp, as for DVR).
#pragma once
#include "core/camera.h"
#include "core/grid.h"
#include "core/image.h"
#include "reference/twolevel/bound_scene.h"
#include "reference/twolevel/twolevel_scene.h"

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace fcv {

struct VoxelObjects {
  Grid grid;                            // dims, spacing (world units), origin, as a Volume's grid
  std::vector<std::uint16_t> labels;    // per voxel, x fastest: the object drawing it, 0 = none
  std::vector<Eigen::Vector4f> rgba;    // per voxel: straight colour (r, g, b in [0, 1], already lit)
                                        // and opacity per voxel length (in [0, 1])
  std::vector<ObjectStyle> objects;     // one per label drawn: name, label, visible, opacity
  GlobalMode global = GlobalMode::Dvr;
};

// Throws InputError naming `where` for sizes that do not match, labels without an object,
// NaN or out-of-range colours/opacities.
void validate(const VoxelObjects& objects, const std::string& where);

// The reference ray caster on voxel objects (validated first; `samples`: the colour samples
// taken).
Image render_voxel_objects_reference(const VoxelObjects& objects, const Camera& camera, int threads,
                                     std::size_t* samples = nullptr);

// What both renderers bind: the objects as a two-level scene of voxel-colour DVR objects (objects
// without voxels left out), a label volume, the colours, and a scalar volume of the voxels'
// opacities (the renderers need one; nothing draws its values).
struct VoxelObjectScene {
  TwoLevelScene scene;
  std::shared_ptr<const Volume> volume;
  LabelVolume labels;
  std::shared_ptr<const VoxelColours> colours;
};
VoxelObjectScene voxel_object_scene(const VoxelObjects& objects);

}  // namespace fcv
