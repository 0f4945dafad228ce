// The per-voxel and per-pixel steps of the shear-warp projection (thesis §2.4
// "Implementation"), written once for every voxel layout: which kernel a style is projected
// with, how a local representative starts, how one voxel updates it (by the reference's per-mode
// math, representative.h, with the shading tables of gradient_code.h), how the local
// representative becomes a Representative and enters the global buffer ("flush"), the DVR
// opacity-correction tables, and the opaque-pixel links of early ray termination (Lacroute &
// Levoy §4.1).
//
// Both voxel layouts project with these, the 32-byte lists (shear_warp.cpp) and the compact
// ones (compact_shear_warp.h), so that both give the same image bit for bit from the same
// float classification.
#pragma once
#include "accelerated/twolevel/gradient_code.h"
#include "accelerated/twolevel/shear_warp.h"
#include "reference/twolevel/bound_scene.h"
#include "reference/twolevel/representative.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

namespace fcv::shearwarp::kernels {

// The projection of one style's voxels, chosen per style (the local mode, and the contour
// compositing); `Hidden` keeps an invisible style's place in the segment order only.
// `VoxelColours` is DVR of the caller's pre-classified voxels (ObjectStyle::voxel_colours).
enum Kernel { kHidden, kDvr, kMip, kLmip, kSurface, kXray, kContourMip, kContourLmip, kContourBlend, kVoxelColours };

inline Kernel kernel_of(const ObjectStyle& s) {
  if (!s.visible) return kHidden;
  if (s.voxel_colours) return kVoxelColours;
  switch (s.mode) {
    case LocalMode::Dvr: return kDvr;
    case LocalMode::Mip: return kMip;
    case LocalMode::Lmip: return kLmip;
    case LocalMode::Surface: return kSurface;
    case LocalMode::Xray: return kXray;
    case LocalMode::Contour:
      switch (s.contour.compositing) {
        case ContourCompositing::Mip:
        case ContourCompositing::MipDepthCue: return kContourMip;
        case ContourCompositing::Lmip: return kContourLmip;
        case ContourCompositing::Blend: return kContourBlend;
      }
  }
  return kHidden;
}

// What a kernel reads of a voxel besides its position: the value (MIP, LMIP, surface, x-ray),
// the normal code (shaded DVR, surface, contours), the classification (all but x-ray).
constexpr bool reads_value(int k) { return k == kMip || k == kLmip || k == kSurface || k == kXray; }
constexpr bool reads_normal(int k) { return k == kDvr || k == kSurface || k == kContourMip || k == kContourLmip || k == kContourBlend; }

// A local representative's state; its meaning per kernel is that of accumulate() below.
constexpr int kStateSize = 6;
constexpr float kMinusInfinity = -std::numeric_limits<float>::infinity();

inline void start_state(float* state, int kernel) {
  for (int i = 0; i < kStateSize; ++i) state[i] = 0;
  if (kernel == kMip) state[0] = kMinusInfinity;
  if (kernel == kLmip) state[0] = state[3] = kMinusInfinity;
}

// DVR opacity correction for the slice step (dvr_sample: alpha' = 1 - (1 - alpha)^length), as
// two tables of kCorrectionSteps + 2 entries over alpha in [0, 1]: for a whole slice step of
// `length_voxels`, then for the half step of the front and back slices (the field exists
// between the outermost voxel centres, as the reference integrates it).
constexpr int kCorrectionSteps = 4096;
inline std::vector<float> opacity_correction_tables(double length_voxels, const Eigen::Vector3d& view,
                                                    const PhongMaterial& material) {
  std::vector<float> tables(2 * (kCorrectionSteps + 2));
  for (int half = 0; half < 2; ++half) {
    float* table = tables.data() + half * (kCorrectionSteps + 2);
    const double length = half ? 0.5 * length_voxels : length_voxels;
    for (int i = 0; i <= kCorrectionSteps; ++i) {
      const Eigen::Vector4f white(1, 1, 1, float(i) / kCorrectionSteps);
      table[i] = float(dvr_sample(white, 1.0, length, Eigen::Vector3d::Zero(), view, material)[3]);
    }
    table[kCorrectionSteps + 1] = table[kCorrectionSteps];
  }
  return tables;
}

// What one style run of one slice needs to update a local representative.
struct RunConstants {
  const ObjectStyle* style = nullptr;
  const float* shade_factor = nullptr;     // ShadingTable::factor
  const float* shade_highlight = nullptr;  // ShadingTable::highlight
  const float* correction = nullptr;       // the opacity-correction table of this slice's step
  const float* view_weight = nullptr;      // ViewWeightTable::weight of the style (contours)
  const Eigen::Vector3d* directions = nullptr;  // DirectionCode::directions
  const VoxelDepth* depth = nullptr;       // MIP with depth cueing
  const PhongMaterial* material = nullptr;
  Eigen::Vector3d view{0, 0, 1};
  int depth_index = 0;                     // the slice
  bool terminate = false;
  float termination = 2;
  float object_opacity = 1;
  float iso = 0;
  float step_world = 1;                    // x-ray: world length of this slice's step
  double length_voxels = 1;                // contour blending: voxels per this slice's step
  float lmip_threshold = 0;
  bool depth_cue = false;
};

// Calls go(std::integral_constant<int, K>{}) for the kernel K = `kernel`: the one place a style's
// kernel, chosen at run time, becomes the template argument of a projection loop.
template <class Go>
void dispatch(int kernel, Go&& go) {
  switch (kernel) {
    case kHidden: go(std::integral_constant<int, kHidden>{}); break;
    case kDvr: go(std::integral_constant<int, kDvr>{}); break;
    case kMip: go(std::integral_constant<int, kMip>{}); break;
    case kLmip: go(std::integral_constant<int, kLmip>{}); break;
    case kSurface: go(std::integral_constant<int, kSurface>{}); break;
    case kXray: go(std::integral_constant<int, kXray>{}); break;
    case kContourMip: go(std::integral_constant<int, kContourMip>{}); break;
    case kContourLmip: go(std::integral_constant<int, kContourLmip>{}); break;
    case kContourBlend: go(std::integral_constant<int, kContourBlend>{}); break;
    case kVoxelColours: go(std::integral_constant<int, kVoxelColours>{}); break;
  }
}

// The constants of a run of style `style_id` in slice `depth` projected with kernel K, from the
// view's tables and the frame (any renderer's frame: view, depth, terminate, termination,
// step_world, length_voxels). The field exists between the outermost voxel centres (the
// reference integrates over [0, dims - 1]): the front and back slices stand for half a slice
// step each, the others for a whole one (the convention of warp_base_plane, across the slices).
template <int K, class Frame>
RunConstants run_constants(const ViewTables& tables, const BoundScene& scene, const DirectionCode& code, const Frame& frame,
                           int style_id, int depth, int slices) {
  const ObjectStyle& style = scene.scene.styles[std::size_t(style_id)];
  const bool end_slice = depth == 0 || depth == slices - 1;
  RunConstants c;
  c.style = &style;
  c.shade_factor = tables.shading.factor.data();
  c.shade_highlight = tables.shading.highlight.data();
  c.correction = tables.opacity_correction.data() + (end_slice ? kCorrectionSteps + 2 : 0);
  c.view_weight = tables.view_weights[std::size_t(style_id)].weight.data();
  c.directions = code.directions().data();
  c.depth = &frame.depth;
  c.material = &scene.scene.material;
  c.view = frame.view;
  c.depth_index = depth;
  c.terminate = frame.terminate;
  c.termination = frame.termination;
  c.object_opacity = float(style.opacity);
  c.iso = style.iso ? float(*style.iso) : 0.0f;
  c.step_world = float(end_slice ? 0.5 * frame.step_world : frame.step_world);
  c.length_voxels = end_slice ? 0.5 * frame.length_voxels : frame.length_voxels;
  c.lmip_threshold = K == kLmip ? float(*style.lmip_threshold) : float(style.contour.lmip_threshold);
  c.depth_cue = style.contour.compositing == ContourCompositing::MipDepthCue;
  return c;
}

// The state and per-mode math of one voxel (value, normal code, classification `sample` as
// VoxelLists::classify writes it) at (column, row) of the run's slice, added to the local
// representative `s`. Returns whether the pixel became opaque (DVR with early termination).
template <int K>
inline bool accumulate(float* s, const RunConstants& c, float value, std::uint16_t normal, const float* sample,
                       int column, int row) {
  if constexpr (K == kDvr || K == kVoxelColours) {
    // dvr_sample with the tables: opacity corrected for the slice step, Phong colour =
    // colour * factor + highlight (voxel colours: the colour as it is, voxel_colour_sample);
    // composited front to back (FrontToBack::add).
    const float alpha_in = std::min(sample[3], 1.0f) * float(kCorrectionSteps);
    const int i = int(alpha_in);
    const float alpha = c.correction[i] + (alpha_in - float(i)) * (c.correction[i + 1] - c.correction[i]);
    if (alpha <= 0) return false;
    const float w = (1.0f - s[3]) * alpha;
    if constexpr (K == kDvr) {
      const float k = c.shade_factor[normal], h = c.shade_highlight[normal];
      s[0] += w * (sample[0] * k + h);
      s[1] += w * (sample[1] * k + h);
      s[2] += w * (sample[2] * k + h);
    } else {
      s[0] += w * sample[0];
      s[1] += w * sample[1];
      s[2] += w * sample[2];
    }
    s[3] += w;
    return c.terminate && s[3] * c.object_opacity >= c.termination;
  } else if constexpr (K == kMip) {
    if (value > s[0]) s[0] = value, s[1] = sample[0];
  } else if constexpr (K == kLmip) {
    // LMIP (thesis §3.2, Fig. 3.3): the first value at or above the threshold, then uphill to
    // the first local maximum; the maximum (s[3], s[4]) where none reaches the threshold.
    const float x = value;
    if (x > s[3]) s[3] = x, s[4] = sample[0];
    if (s[2] == 0 && x >= c.lmip_threshold) s[2] = 1, s[0] = x, s[1] = sample[0];
    else if (s[2] == 1) {
      if (x >= s[0]) s[0] = x, s[1] = sample[0];
      else s[2] = 2;
    }
  } else if constexpr (K == kSurface) {
    if (s[0] == 0 && value >= c.iso) s[0] = 1, s[1] = float(normal), s[2] = sample[0];
  } else if constexpr (K == kXray) {
    s[0] += value * c.step_world;
  } else if constexpr (K == kContourMip || K == kContourLmip) {
    // Eq. (3.2): I = g(|grad|) * s(P, V), times the modulation (and the depth cue).
    float intensity = sample[0] * c.view_weight[normal] * sample[1];
    if (K == kContourMip && c.depth_cue)
      intensity *= float(depth_cue_weight(c.style->contour.depth_cue, c.depth->at(c.depth_index, column, row)));
    s[1] = std::max(s[1], sample[2]);
    if constexpr (K == kContourMip) {
      if (intensity > s[0]) s[0] = intensity;
    } else {
      if (intensity > s[3]) s[3] = intensity;
      if (s[2] == 0 && intensity >= c.lmip_threshold) s[2] = 1, s[0] = intensity;
      else if (s[2] == 1) {
        if (intensity >= s[0]) s[0] = intensity;
        else s[2] = 2;
      }
    }
  } else if constexpr (K == kContourBlend) {
    if (s[3] < 1.0f - 1e-7f) {
      const ObjectStyle& style = *c.style;
      const Rgba colour = contour_blend_sample(style.contour, style.colour, sample[0], c.view_weight[normal], sample[1],
                                               c.length_voxels, c.directions[normal], c.view, *c.material);
      const float w = 1.0f - s[3];
      for (int i = 0; i < 4; ++i) s[i] += w * float(colour[i]);
    }
    s[4] = std::max(s[4], sample[2]);
  }
  (void)column, (void)row, (void)normal, (void)value, (void)sample;
  return false;
}

// Where the ray left the object between the local representative's last voxel and this one,
// `gap` > 1 slices on (`run_length`: voxels of the style right before this one along the ray),
// the representative ends and a new crossing starts (returns true: flush and restart); else
// LMIP of contours sees the left-out voxels in between as I = 0.
template <int K>
inline bool new_crossing(float* s, int gap, int run_length) {
  if (run_length < gap - 1) return true;
  if constexpr (K == kContourLmip) {
    if (s[2] == 1) s[2] = 2;
  }
  (void)s;
  return false;
}

// The local representative of style `style_index` (kernel != kHidden) from its state, by the
// reference's per-mode math, with the global-MIP key set.
inline Representative representative_of(const BoundScene& scene, const DirectionCode& code, const Eigen::Vector3d& view,
                                         int style_index, int kernel, const float* s) {
  const ObjectStyle& style = scene.scene.styles[std::size_t(style_index)];
  Representative r;
  r.style = style_index;
  r.label = style.label;
  switch (kernel) {
    case kDvr:
    case kVoxelColours: {
      const Rgba sum(s[0], s[1], s[2], s[3]);
      r.value = sum[3];
      r.rgba = sum * style.opacity;
      break;
    }
    case kMip: r.value = s[0]; r.rgba = mip_representative(style, s[0], s[1]); break;
    case kLmip: {
      const bool found = s[2] > 0;
      r.value = found ? s[0] : s[3];
      r.rgba = mip_representative(style, r.value, found ? s[1] : s[4]);
      break;
    }
    case kSurface:
      r.value = *style.iso;
      if (s[0] > 0) {
        r.normal = code.directions()[std::size_t(s[1])];
        r.rgba = surface_representative(style, r.normal, view, scene.scene.material, s[2]);
      }
      break;
    case kXray: r.value = s[0]; r.rgba = xray_representative(style, s[0]); break;
    case kContourMip: r.value = s[0]; r.rgba = contour_representative(style, s[0], s[1]); break;
    case kContourLmip: {
      r.value = s[2] > 0 ? s[0] : s[3];
      r.rgba = contour_representative(style, r.value, s[1]);
      break;
    }
    case kContourBlend:
      r.value = s[3];
      r.rgba = contour_blend_representative(style, Rgba(s[0], s[1], s[2], s[3]), s[4]);
      break;
  }
  r.intensity = global_mip_key(style.mode, r.value, r.rgba, scene.summary.range);
  return r;
}

// A representative into a global base-plane pixel (premultiplied RGBA, and the intensity of
// the one kept under global MIP) by the scene's global mode. Returns the pixel's opacity
// (global DVR) for early termination.
inline float combine_global(GlobalMode mode, const Representative& r, float* rgba, float& best) {
  if (mode == GlobalMode::Dvr) {
    FrontToBack over;
    over.sum = Rgba(rgba[0], rgba[1], rgba[2], rgba[3]);
    if (!over.saturated()) over.add(r.rgba);
    for (int i = 0; i < 4; ++i) rgba[i] = float(over.sum[i]);
  } else if (r.intensity > best) {
    best = float(r.intensity);
    for (int i = 0; i < 4; ++i) rgba[i] = float(r.rgba[i]);
  }
  return rgba[3];
}

// The opaque-pixel links of early ray termination: kernels::OpaqueLinks (shear_warp.h).

}  // namespace fcv::shearwarp::kernels
