// The per-mode math of two-level volume rendering (thesis §2.3.2): how the samples of one
// object's segment become its representative (local level), and how the representatives
// along a ray become the pixel (global level). Shared by every variant of the twolevel and
// contour techniques; the traversal that produces the samples is each variant's own.
//
// Colours are premultiplied RGBA in double precision.
#pragma once
#include "core/shading.h"
#include "reference/twolevel/twolevel_scene.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace fcv {

using Rgba = Eigen::Vector4d;

// One object crossing's representative.
struct Representative {
  int style = -1;                  // index into TwoLevelScene::styles
  std::uint16_t label = 0;
  double t_enter = 0, t_exit = 0;  // the segment, world units along the ray
  Rgba rgba = Rgba::Zero();        // premultiplied, object opacity applied
  // The local mode's scalar: the maximum (mip), the first local maximum (lmip), the value
  // integral (xray, world units), the contour intensity (contour), the accumulated opacity
  // (dvr), the iso-value (surface).
  double value = 0;
  double intensity = 0;            // what global MIP compares, in [0, 1] (see global_mip_key)
  double t_hit = std::numeric_limits<double>::quiet_NaN();  // where the value was found (mip, lmip, surface, contour)
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();         // surface: the shading normal at the hit
};

// Front-to-back "over" compositing: DVR inside a segment, and the global DVR mode over the
// representatives in ray order (thesis §2.3.2).
struct FrontToBack {
  Rgba sum = Rgba::Zero();
  void add(const Rgba& premultiplied) { sum += (1.0 - sum[3]) * premultiplied; }
  // Further contributions change no channel by more than 1e-7.
  bool saturated() const { return sum[3] >= 1.0 - 1e-7; }
};

// Premultiplies colour by opacity.
inline Rgba premultiplied(const Eigen::Vector3d& colour, double alpha) {
  return {colour.x() * alpha, colour.y() * alpha, colour.z() * alpha, alpha};
}

// ---- local modes -----------------------------------------------------------------------

// DVR sample over an interval of `length_voxels` (voxels of the smallest spacing): transfer
// function colour and opacity (per voxel length), opacity times the per-voxel `modulation`,
// corrected for the interval, alpha' = 1 - (1 - alpha)^length; colour Phong-shaded with the
// headlight. The object opacity is applied to the whole representative, not here.
Rgba dvr_sample(const Eigen::Vector4f& tf_rgba, double modulation, double length_voxels,
                const Eigen::Vector3d& normal, const Eigen::Vector3d& view_dir, const PhongMaterial& material);

// A voxel-object sample (thesis §4.5, voxel_objects.h) over an interval of `length_voxels`:
// the interpolated premultiplied colour (opacity per voxel length) with its opacity corrected
// for the interval as in dvr_sample, the colour (already lit by the caller) kept.
Rgba voxel_colour_sample(const Rgba& premultiplied_per_voxel, double length_voxels);

// MIP and LMIP: the transfer function at the (local) maximum, times modulation and the
// object opacity.
Rgba mip_representative(const ObjectStyle& style, double value, double modulation);

// X-ray: intensity = clamp(xray_scale * integral of the value along the segment, 0, 1), in the
// object's colour, times the object opacity (thesis §2.4.1, "value integration").
Rgba xray_representative(const ObjectStyle& style, double integral);

// Surface: the object colour, Phong-shaded at the hit, opacity = object opacity * modulation.
Rgba surface_representative(const ObjectStyle& style, const Eigen::Vector3d& normal, const Eigen::Vector3d& view_dir,
                            const PhongMaterial& material, double modulation);

// Contour rendering (thesis §3.2). Surfaceness g(|grad|): a ramp over the gradient-magnitude
// window (made absolute by resolve_defaults).
double contour_surfaceness(const ContourStyle& c, double gradient_magnitude);
// Eq. (3.2): I(P, V) = g(|grad(P)|) * (1 - |grad^(P) . V|)^n.
double contour_intensity(const ContourStyle& c, const Eigen::Vector3d& gradient, const Eigen::Vector3d& view_dir);
// MIP with depth cueing: weight 1 - strength * depth, depth in [0, 1] from the front to the
// back of the bounding sphere.
inline double depth_cue_weight(double strength, double depth) { return 1.0 - strength * std::clamp(depth, 0.0, 1.0); }
// Level lines (Fig. 3.2e): 1 where p (index coordinates) lies on a level slab, else 0.
double level_line_weight(const LevelLines& l, const Eigen::Vector3d& p_index);
// Opacity-modulated blending sample over an interval: opacity per voxel length is
// blend_scale * I (or * g, with the colour lit by the view weight s), colour mixed with Phong by
// phong_weight; opacity-corrected like dvr_sample.
Rgba contour_blend_sample(const ContourStyle& c, const Eigen::Vector3d& colour, double g, double s,
                          double modulation, double length_voxels, const Eigen::Vector3d& normal,
                          const Eigen::Vector3d& view_dir, const PhongMaterial& material);
// The contour representative: the projected contour (intensity `projected` in the object
// colour, or an already blended `blended` colour) plus the level-line channel (MIP of g on
// the levels, in its own colour and scale), times the object opacity.
Rgba contour_representative(const ObjectStyle& style, double projected, double level_lines);
Rgba contour_blend_representative(const ObjectStyle& style, const Rgba& blended, double level_lines);

// ---- global modes ----------------------------------------------------------------------

// What "MIP of MIP" compares: for mip and lmip objects the value's place in the data range
// [lo, hi] (so that the brightest datum wins as in standard MIP, thesis §2.3.2), for every
// other mode the representative's opacity.
double global_mip_key(LocalMode mode, double value, const Rgba& rgba, const std::array<double, 2>& range);

// The pixel from the representatives in ray order: front-to-back compositing (dvr), or the
// representative with the largest intensity, the front-most among equals (mip).
Rgba composite_global(GlobalMode mode, const std::vector<Representative>& representatives);

}  // namespace fcv
