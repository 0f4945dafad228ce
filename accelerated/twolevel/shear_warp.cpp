#include "accelerated/twolevel/shear_warp.h"

#include "core/error.h"
#include "core/parallel.h"
#include "core/sampling.h"
#include "reference/twolevel/representative.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fcv::shearwarp {

namespace {

// The projection of one style's voxels, chosen per style (the local mode, and the contour
// compositing); `Hidden` keeps an invisible style's place in the segment order only.
// `VoxelColours` is DVR of the caller's pre-classified voxels (ObjectStyle::voxel_colours).
enum Kernel { kHidden, kDvr, kMip, kLmip, kSurface, kXray, kContourMip, kContourLmip, kContourBlend, kVoxelColours };

Kernel kernel_of(const ObjectStyle& s) {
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

constexpr int kCorrectionSteps = 4096;
constexpr float kMinusInfinity = -std::numeric_limits<float>::infinity();


}  // namespace

// ---- the factorization ------------------------------------------------------------------

Eigen::Vector2d Factorization::base_position(double px, double py) const {
  const int c = frame.axis, u = frame.column, v = frame.row;
  const Eigen::Vector3d w = warp_origin + px * warp_dx + py * warp_dy;
  if (perspective) {
    const double t = (base_depth - eye[c]) / w[c];
    return {eye[u] + t * w[u], eye[v] + t * w[v]};
  }
  const double t = (base_depth - w[c]) / view_index[c];
  return {w[u] + t * view_index[u], w[v] + t * view_index[v]};
}

bool Factorization::ray_in_volume(double px, double py) const {
  const Eigen::Vector3d w = warp_origin + px * warp_dx + py * warp_dy;
  double t0, t1;
  if (!intersect_box(perspective ? eye : w, perspective ? w : view_index, box_lo, box_hi, t0, t1)) return false;
  return t1 > std::max(t0, 0.0);
}

Factorization factorize(const Camera& camera, const Grid& grid) {
  Factorization f;
  f.perspective = camera.spec().projection == Projection::Perspective;
  const Eigen::Vector3d& spacing = grid.spacing;
  Eigen::Vector3d centre_world_dir = camera.view_dir();
  Eigen::Vector3d d;  // index-space direction of the central ray
  if (f.perspective) {
    f.eye = grid.centred_to_index(camera.eye());
    d = grid.centred_to_index(Eigen::Vector3d::Zero()) - f.eye;
    centre_world_dir = (-camera.eye()).normalized();
  } else {
    d = camera.view_dir().cwiseQuotient(spacing);
    f.view_index = d;
  }
  int c = 0;
  for (int a = 1; a < 3; ++a)
    if (std::abs(d[a]) > std::abs(d[c])) c = a;
  f.frame = AxisFrame::of(c);
  const int depths = grid.dims[std::size_t(c)];
  f.ascending = d[c] > 0;
  f.base_depth = f.ascending ? 0 : depths - 1;
  if (f.perspective && f.eye[c] > -0.5 && f.eye[c] < depths - 0.5)
    fail_input("camera", "the perspective eye lies inside the volume's extent along its principal axis; "
                         "shear-warp needs the eye in front of every slice (increase camera.distance)");

  // Per slice: the shear (parallel) or shear and scale about the eye (perspective) onto the base plane.
  const int u = f.frame.column, v = f.frame.row;
  const int columns = grid.dims[std::size_t(u)], rows = grid.dims[std::size_t(v)];
  f.slices.resize(std::size_t(depths));
  int column_min = std::numeric_limits<int>::max(), column_max = std::numeric_limits<int>::min();
  int row_min = column_min, row_max = column_max;
  for (int k = 0; k < depths; ++k) {
    Factorization::Slice& s = f.slices[std::size_t(k)];
    if (f.perspective) {
      s.scale = (f.base_depth - f.eye[c]) / (k - f.eye[c]);
      s.column_offset = f.eye[u] * (1 - s.scale);
      s.row_offset = f.eye[v] * (1 - s.scale);
    } else {
      s.column_offset = (f.base_depth - k) * d[u] / d[c];
      s.row_offset = (f.base_depth - k) * d[v] / d[c];
    }
    column_min = std::min(column_min, round_to_pixel(s.column_offset));
    column_max = std::max(column_max, round_to_pixel(s.scale * (columns - 1) + s.column_offset));
    row_min = std::min(row_min, round_to_pixel(s.row_offset));
    row_max = std::max(row_max, round_to_pixel(s.scale * (rows - 1) + s.row_offset));
  }
  // The outermost voxels whose nearest pixel's centre lies outside [first, last] centre (Slice::outside_columns).
  auto outside = [&](double first, double last, int count, int (&out)[2]) {
    constexpr double eps = 1e-9;
    if (round_to_pixel(first) < first - eps) out[0] = 0;
    if (round_to_pixel(last) > last + eps) out[1] = count - 1;
  };
  for (auto& s : f.slices) {
    s.column_offset -= column_min;
    s.row_offset -= row_min;
    s.column_shift = round_to_pixel(s.column_offset);
    s.row_shift = round_to_pixel(s.row_offset);
    outside(s.column_offset, s.scale * (columns - 1) + s.column_offset, columns, s.outside_columns);
    outside(s.row_offset, s.scale * (rows - 1) + s.row_offset, rows, s.outside_rows);
  }
  f.width = column_max - column_min + 1;
  f.height = row_max - row_min + 1;
  f.step_world = spacing[c] / std::max(std::abs(centre_world_dir[c]), 1e-12);

  // The warp: image position -> base plane, from three rays (affine in the image position).
  auto warp_vector = [&](double px, double py) -> Eigen::Vector3d {
    const Ray r = camera.ray(px, py);
    if (f.perspective) return (r.dir / r.dir.dot(camera.view_dir())).cwiseQuotient(spacing);
    return grid.centred_to_index(r.origin);
  };
  f.warp_origin = warp_vector(0, 0);
  f.warp_dx = warp_vector(1, 0) - f.warp_origin;
  f.warp_dy = warp_vector(0, 1) - f.warp_origin;
  if (f.perspective) {  // shift the base plane's origin into the warp
    f.eye[u] -= column_min;
    f.eye[v] -= row_min;
  } else {
    f.warp_origin[u] -= column_min;
    f.warp_origin[v] -= row_min;
  }
  f.box_hi = Eigen::Vector3d(grid.dims[0] - 1, grid.dims[1] - 1, grid.dims[2] - 1);
  f.box_lo[u] -= column_min;
  f.box_hi[u] -= column_min;
  f.box_lo[v] -= row_min;
  f.box_hi[v] -= row_min;
  return f;
}

VoxelDepth voxel_depth(const Factorization& f, const Grid& grid, const Eigen::Vector3d& view_dir, double r) {
  // The reference's depth along the ray, (t - t_centre + r) / 2r, is (p . view + r) / 2r for the
  // centred world position p of the voxel.
  VoxelDepth d;
  const Eigen::Vector3d step = grid.spacing.cwiseProduct(view_dir);
  const double offset = -(0.5 * grid.extent()).dot(view_dir);
  d.per_column = step[f.frame.column] / (2 * r);
  d.per_row = step[f.frame.row] / (2 * r);
  d.base.resize(f.slices.size());
  for (std::size_t k = 0; k < f.slices.size(); ++k) d.base[k] = (double(k) * step[f.frame.axis] + offset + r) / (2 * r);
  return d;
}

// ---- the renderer -------------------------------------------------------------------------

// What one frame's projection needs besides the buffers.
struct ShearWarpRenderer::Frame {
  const Factorization* f = nullptr;
  Eigen::Vector3d view{0, 0, 1};
  double length_voxels = 1;   // DVR opacity correction: voxels (smallest spacing) per slice step
  double step_world = 1;      // x-ray: world length per slice step
  VoxelDepth depth;           // MIP with depth cueing
  bool terminate = false;
  float termination = 2;
};

ShearWarpRenderer::ShearWarpRenderer(const BoundScene& scene, const VoxelLists& lists, ShearWarpOptions options)
    : scene_(&scene), lists_(&lists), options_(options) {
  view_weights_.resize(scene.scene.styles.size());
  for (const auto& s : scene.scene.styles) kernel_of_style_.push_back(kernel_of(s));
}

void ShearWarpRenderer::start(LocalPixel& local, int style, int kernel) const {
  local.style = style;
  for (float& x : local.state) x = 0;
  switch (kernel) {
    case kMip: local.state[0] = kMinusInfinity; break;
    case kLmip: local.state[0] = local.state[3] = kMinusInfinity; break;
    default: break;
  }
}

// The local representative into the global buffer (thesis §2.4: "flush"), by the reference's
// per-mode math and global modes.
void ShearWarpRenderer::flush(const Frame& frame, std::size_t pixel) {
  LocalPixel& local = local_[pixel];
  if (local.style < 0) return;
  const int kernel = kernel_of_style_[std::size_t(local.style)];
  if (kernel != kHidden) {
    const ObjectStyle& style = scene_->scene.styles[std::size_t(local.style)];
    const float* s = local.state;
    Representative r;
    r.style = local.style;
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
          r.normal = lists_->code().directions()[std::size_t(s[1])];
          r.rgba = surface_representative(style, r.normal, frame.view, scene_->scene.material, s[2]);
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
    r.intensity = global_mip_key(style.mode, r.value, r.rgba, scene_->summary.range);
    GlobalPixel& g = global_[pixel];
    if (scene_->scene.global == GlobalMode::Dvr) {
      FrontToBack over;
      over.sum = Rgba(g.rgba[0], g.rgba[1], g.rgba[2], g.rgba[3]);
      if (!over.saturated()) over.add(r.rgba);
      for (int i = 0; i < 4; ++i) g.rgba[i] = float(over.sum[i]);
      if (frame.terminate && g.rgba[3] >= frame.termination) mark_opaque(pixel);
    } else if (r.intensity > g.best) {
      g.best = float(r.intensity);
      for (int i = 0; i < 4; ++i) g.rgba[i] = float(r.rgba[i]);
    }
    if (options_.record_order) order_[pixel].push_back(local.style);
  }
  local.style = -1;
}

void ShearWarpRenderer::mark_opaque(std::size_t pixel) {
  if (opaque_[pixel]) return;
  opaque_[pixel] = 1;
  if (open_link_.empty()) return;
  const std::size_t width = std::size_t(factorization_.width);
  const std::size_t link = pixel + pixel / width;  // rows of width + 1 links
  open_link_[link] = std::uint32_t(link + 1);
}

int ShearWarpRenderer::next_open(int row, int column) {
  const std::size_t stride = std::size_t(factorization_.width) + 1;
  const std::uint32_t first = std::uint32_t(std::size_t(row) * stride);
  std::uint32_t at = first + std::uint32_t(column);
  while (open_link_[at] != at) {  // path halving: every link walked skips one more pixel
    const std::uint32_t next = open_link_[at];
    open_link_[at] = open_link_[next];
    at = next;
  }
  return int(at - first);
}

// The voxels of one style run of one entry whose base-plane row lies in [row_begin, row_end).
template <class KernelTag, bool Perspective>
std::size_t ShearWarpRenderer::project_run(const Frame& frame, const RenderListEntry& entry, const StyleRun& run,
                                           int row_begin, int row_end, std::size_t& visited) {
  constexpr int K = KernelTag::value;
  const Factorization& f = *frame.f;
  const Factorization::Slice& slice = f.slices[std::size_t(entry.depth)];
  const ListVoxel* voxels = lists_->list(f.frame.axis).voxels.data();
  const std::uint32_t* keys = lists_->list(f.frame.axis).keys.data();
  const int width = f.width;
  auto base_row = [&](int row) {
    if constexpr (Perspective) return round_to_pixel(slice.scale * row + slice.row_offset);
    else return row + slice.row_shift;
  };
  auto base_column = [&](int column) {
    if constexpr (Perspective) return round_to_pixel(slice.scale * column + slice.column_offset);
    else return column + slice.column_shift;
  };
  // Voxels are sorted by row inside a run: the band's voxels are one contiguous range.
  const ListVoxel* first = voxels + run.begin;
  const ListVoxel* last = voxels + run.end;
  first = std::partition_point(first, last, [&](const ListVoxel& v) { return base_row(v.row) < row_begin; });
  last = std::partition_point(first, last, [&](const ListVoxel& v) { return base_row(v.row) < row_end; });

  const ObjectStyle& style = scene_->scene.styles[std::size_t(run.style)];
  const int style_id = run.style;
  const int depth = entry.depth;
  const bool ascending = f.ascending;
  const float* shade_factor = shading_.factor.data();
  const float* shade_highlight = shading_.highlight.data();
  // The field exists between the outermost voxel centres (the reference integrates over
  // [0, dims - 1]): the front and back slices stand for half a slice step each, the others for
  // a whole one (the convention of warp_base_plane, across the slices).
  const bool end_slice = depth == 0 || depth == int(f.slices.size()) - 1;
  const float* correction = opacity_correction_.data() + (end_slice ? kCorrectionSteps + 2 : 0);
  const float* view_weight = view_weights_[std::size_t(style_id)].weight.data();
  const Eigen::Vector3d* directions = lists_->code().directions().data();
  const bool terminate = frame.terminate;
  const float termination = frame.termination;
  const float object_opacity = float(style.opacity);
  const float iso = style.iso ? float(*style.iso) : 0.0f;
  const float step_world = float(end_slice ? 0.5 * frame.step_world : frame.step_world);
  const double length_voxels = end_slice ? 0.5 * frame.length_voxels : frame.length_voxels;
  const float lmip_threshold = K == kLmip ? float(*style.lmip_threshold) : float(style.contour.lmip_threshold);
  const bool depth_cue = style.contour.compositing == ContourCompositing::MipDepthCue;
  const bool skip_runs = terminate && !open_link_.empty();
  std::size_t processed = 0;
  visited += std::size_t(last - first);

  for (const ListVoxel* v = first; v != last; ++v) {
    const std::size_t pixel = std::size_t(base_row(v->row)) * std::size_t(width) + std::size_t(base_column(v->column));
    if (terminate && opaque_[pixel]) {
      if (skip_runs) {
        // Every voxel of this row up to the next open pixel falls on an opaque one: jump past
        // them (the voxels of a row are sorted by column, base columns grow with the column).
        const int open = next_open(base_row(v->row), base_column(v->column));
        const std::uint32_t row = v->row;
        auto behind = [&](std::uint32_t key) { return (key >> 16) == row && base_column(int(key & 0xffff)) < open; };
        // Exponential search, in the keys, for the first voxel not behind: k[0, lo) are behind.
        const std::uint32_t* k = keys + (v - voxels);
        const std::size_t n = std::size_t(last - v);
        std::size_t lo = 1, hi = 1;
        while (hi < n && behind(k[hi])) lo = hi + 1, hi = std::min(n, 2 * hi);
        const std::size_t stop = std::size_t(std::partition_point(k + lo, k + std::min(hi, n), behind) - k);
        visited -= stop - 1;
        v += stop - 1;
      }
      continue;
    }
    if (slice.outside(int(v->column), int(v->row))) continue;
    LocalPixel& local = local_[pixel];
    if (local.style == style_id) {
      const int gap = ascending ? depth - local.last_depth : local.last_depth - depth;
      if (Perspective && gap == 0) continue;  // a slice shrunk onto this pixel: its first voxel stands for it
      if (gap > 1) {
        const int run_length = ascending ? v->run_before : v->run_after;
        if (run_length < gap - 1) {  // the ray left the object in between: a new crossing
          flush(frame, pixel);
          start(local, style_id, K);
        } else if constexpr (K == kContourLmip) {  // left-out voxels in between have I = 0
          if (local.state[2] == 1) local.state[2] = 2;
        }
      }
    } else {
      flush(frame, pixel);
      start(local, style_id, K);
    }
    local.last_depth = depth;
    ++processed;
    float* s = local.state;

    if constexpr (K == kDvr || K == kVoxelColours) {
      // dvr_sample with the tables: opacity corrected for the slice step, Phong colour =
      // colour * factor + highlight (voxel colours: the colour as it is, voxel_colour_sample);
      // composited front to back (FrontToBack::add).
      const float alpha_in = std::min(v->sample[3], 1.0f) * float(kCorrectionSteps);
      const int i = int(alpha_in);
      const float alpha = correction[i] + (alpha_in - float(i)) * (correction[i + 1] - correction[i]);
      if (alpha <= 0) continue;
      const float w = (1.0f - s[3]) * alpha;
      if constexpr (K == kDvr) {
        const float k = shade_factor[v->normal], h = shade_highlight[v->normal];
        s[0] += w * (v->sample[0] * k + h);
        s[1] += w * (v->sample[1] * k + h);
        s[2] += w * (v->sample[2] * k + h);
      } else {
        s[0] += w * v->sample[0];
        s[1] += w * v->sample[1];
        s[2] += w * v->sample[2];
      }
      s[3] += w;
      if (terminate && s[3] * object_opacity >= termination) mark_opaque(pixel);
    } else if constexpr (K == kMip) {
      if (v->value > s[0]) s[0] = v->value, s[1] = v->sample[0];
    } else if constexpr (K == kLmip) {
      // LMIP (thesis §3.2, Fig. 3.3): the first value at or above the threshold, then uphill to
      // the first local maximum; the maximum (s[3], s[4]) where none reaches the threshold.
      const float x = v->value;
      if (x > s[3]) s[3] = x, s[4] = v->sample[0];
      if (s[2] == 0 && x >= lmip_threshold) s[2] = 1, s[0] = x, s[1] = v->sample[0];
      else if (s[2] == 1) {
        if (x >= s[0]) s[0] = x, s[1] = v->sample[0];
        else s[2] = 2;
      }
    } else if constexpr (K == kSurface) {
      if (s[0] == 0 && v->value >= iso) s[0] = 1, s[1] = float(v->normal), s[2] = v->sample[0];
    } else if constexpr (K == kXray) {
      s[0] += v->value * step_world;
    } else if constexpr (K == kContourMip || K == kContourLmip) {
      // Eq. (3.2): I = g(|grad|) * s(P, V), times the modulation (and the depth cue).
      float intensity = v->sample[0] * view_weight[v->normal] * v->sample[1];
      if (K == kContourMip && depth_cue)
        intensity *= float(depth_cue_weight(style.contour.depth_cue, frame.depth.at(depth, v->column, v->row)));
      s[1] = std::max(s[1], v->sample[2]);
      if constexpr (K == kContourMip) {
        if (intensity > s[0]) s[0] = intensity;
      } else {
        if (intensity > s[3]) s[3] = intensity;
        if (s[2] == 0 && intensity >= lmip_threshold) s[2] = 1, s[0] = intensity;
        else if (s[2] == 1) {
          if (intensity >= s[0]) s[0] = intensity;
          else s[2] = 2;
        }
      }
    } else if constexpr (K == kContourBlend) {
      if (s[3] < 1.0f - 1e-7f) {
        const Rgba c = contour_blend_sample(style.contour, style.colour, v->sample[0], view_weight[v->normal],
                                            v->sample[1], length_voxels, directions[v->normal],
                                            frame.view, scene_->scene.material);
        const float w = 1.0f - s[3];
        for (int i = 0; i < 4; ++i) s[i] += w * float(c[i]);
      }
      s[4] = std::max(s[4], v->sample[2]);
    }
  }
  return processed;
}

namespace {
template <int K>
using KernelTag = std::integral_constant<int, K>;
}

void ShearWarpRenderer::project_band(const Frame& frame, int row_begin, int row_end, std::size_t& processed,
                                     std::size_t& visited) {
  const Factorization& f = *frame.f;
  const RenderList& list = lists_->list(f.frame.axis);
  const std::size_t n = list.entries.size();
  for (std::size_t e = 0; e < n; ++e) {
    const RenderListEntry& entry = list.entries[f.ascending ? e : n - 1 - e];
    for (const StyleRun& run : entry.runs) {
      auto go = [&](auto tag) {
        processed += f.perspective ? project_run<decltype(tag), true>(frame, entry, run, row_begin, row_end, visited)
                                   : project_run<decltype(tag), false>(frame, entry, run, row_begin, row_end, visited);
      };
      switch (kernel_of_style_[std::size_t(run.style)]) {
        case kHidden: go(KernelTag<kHidden>{}); break;
        case kDvr: go(KernelTag<kDvr>{}); break;
        case kMip: go(KernelTag<kMip>{}); break;
        case kLmip: go(KernelTag<kLmip>{}); break;
        case kSurface: go(KernelTag<kSurface>{}); break;
        case kXray: go(KernelTag<kXray>{}); break;
        case kContourMip: go(KernelTag<kContourMip>{}); break;
        case kContourLmip: go(KernelTag<kContourLmip>{}); break;
        case kContourBlend: go(KernelTag<kContourBlend>{}); break;
        case kVoxelColours: go(KernelTag<kVoxelColours>{}); break;
      }
    }
  }
  // The final pass: every pixel's last representative into the global buffer.
  for (std::size_t p = std::size_t(row_begin) * std::size_t(f.width); p < std::size_t(row_end) * std::size_t(f.width); ++p)
    flush(frame, p);
}

Image ShearWarpRenderer::render(const Camera& camera, int threads, std::map<std::string, double>* counters) {
  const BoundScene& b = *scene_;
  factorization_ = factorize(camera, b.grid());
  const Factorization& f = factorization_;

  Frame frame;
  frame.f = &f;
  frame.view = camera.view_dir();
  frame.step_world = f.step_world;
  frame.length_voxels = f.step_world / b.voxel_length;
  frame.terminate = options_.termination_opacity <= 1 && b.scene.global == GlobalMode::Dvr;
  frame.termination = float(options_.termination_opacity);

  // Tables recomputed when light, view or material change (thesis §2.4).
  shading_.update(frame.view, b.scene.material, lists_->code());
  for (std::size_t s = 0; s < b.scene.styles.size(); ++s)
    if (b.scene.styles[s].mode == LocalMode::Contour)
      view_weights_[s].update(frame.view, b.scene.styles[s].contour.exponent, lists_->code());
  if (opacity_correction_.empty() || correction_length_ != frame.length_voxels) {  // the step changes with the view
    correction_length_ = frame.length_voxels;
    // Two tables: for a whole slice step, and for the half step of the front and back slices.
    opacity_correction_.resize(2 * (kCorrectionSteps + 2));
    for (int half = 0; half < 2; ++half) {
      float* table = opacity_correction_.data() + half * (kCorrectionSteps + 2);
      const double length = half ? 0.5 * frame.length_voxels : frame.length_voxels;
      for (int i = 0; i <= kCorrectionSteps; ++i) {
        const Eigen::Vector4f white(1, 1, 1, float(i) / kCorrectionSteps);
        table[i] = float(dvr_sample(white, 1.0, length, Eigen::Vector3d::Zero(), frame.view, b.scene.material)[3]);
      }
      table[kCorrectionSteps + 1] = table[kCorrectionSteps];
    }
  }
  frame.depth = voxel_depth(f, b.grid(), frame.view, b.summary.bounding_radius);

  const std::size_t pixels = std::size_t(f.width) * std::size_t(f.height);
  local_.assign(pixels, LocalPixel{});
  global_.assign(pixels, GlobalPixel{});
  opaque_.assign(frame.terminate ? pixels : 0, 0);
  open_link_.clear();
  if (frame.terminate && options_.skip_opaque_runs) {  // every pixel open: linked to itself
    open_link_.resize(std::size_t(f.width + 1) * std::size_t(f.height));
    for (std::size_t i = 0; i < open_link_.size(); ++i) open_link_[i] = std::uint32_t(i);
  }
  order_.assign(options_.record_order ? pixels : 0, {});

  // Bands of scanlines, each owned by one task: the image does not depend on the thread count.
  const int bands = std::max(1, std::min(f.height, 4 * resolve_threads(threads)));
  std::vector<std::size_t> processed(std::size_t(bands), 0), visited(std::size_t(bands), 0);
  parallel_for(0, std::size_t(bands), threads, [&](std::size_t band) {
    const int row_begin = int(band * std::size_t(f.height) / std::size_t(bands));
    const int row_end = int((band + 1) * std::size_t(f.height) / std::size_t(bands));
    project_band(frame, row_begin, row_end, processed[band], visited[band]);
  });

  Image image = warp(camera, threads);
  if (counters) {
    std::size_t total = 0, looked_at = 0;
    for (std::size_t n : processed) total += n;
    for (std::size_t n : visited) looked_at += n;
    (*counters)["voxels_stored"] = double(lists_->stored());
    (*counters)["voxels_processed"] = double(total);
    (*counters)["voxels_visited"] = double(looked_at);
    (*counters)["base_plane_pixels"] = double(pixels);
  }
  return image;
}

Image ShearWarpRenderer::warp(const Camera& camera, int threads) const {
  static_assert(sizeof(GlobalPixel) == 5 * sizeof(float));
  return warp_base_plane(factorization_, camera, global_.empty() ? nullptr : global_[0].rgba, 5, threads);
}

// The warp (Lacroute & Levoy §3): every image pixel samples the base plane bilinearly at the
// point its ray crosses the base plane; the scale to the image is part of it.
Image warp_base_plane(const Factorization& f, const Camera& camera, const float* rgba, std::size_t stride, int threads) {
  Image image(camera.width(), camera.height());
  const int w = f.width, h = f.height;
  auto texel = [&](int x, int y, int c) -> float {
    if (x < 0 || y < 0 || x >= w || y >= h) return 0.0f;
    return rgba[(std::size_t(y) * std::size_t(w) + std::size_t(x)) * stride + std::size_t(c)];
  };
  const std::size_t row_stride = std::size_t(w) * stride;
  parallel_for(0, std::size_t(camera.height()), threads, [&](std::size_t y) {
    // Parallel views: the base-plane position is affine along the image row.
    const Eigen::Vector2d start = f.base_position(0.5, double(y) + 0.5);
    const Eigen::Vector2d step = f.base_position(1.5, double(y) + 0.5) - start;
    for (int x = 0; x < camera.width(); ++x) {
      const Eigen::Vector2d p = f.perspective ? f.base_position(x + 0.5, double(y) + 0.5) : Eigen::Vector2d(start + x * step);
      if (!(p.x() > -1 && p.y() > -1 && p.x() < w && p.y() < h)) continue;
      if (!f.ray_in_volume(x + 0.5, double(y) + 0.5)) continue;
      const int x0 = int(std::floor(p.x())), y0 = int(std::floor(p.y()));
      const float fx = float(p.x() - x0), fy = float(p.y() - y0);
      float* out = image.at(x, int(y));
      if (x0 >= 0 && y0 >= 0 && x0 + 1 < w && y0 + 1 < h) {  // inside: no border tests
        const float* t00 = rgba + std::size_t(y0) * row_stride + std::size_t(x0) * stride;
        const float* t10 = t00 + stride;
        const float* t01 = t00 + row_stride;
        const float* t11 = t01 + stride;
        for (int c = 0; c < 4; ++c) {
          const float top = t00[c] + fx * (t10[c] - t00[c]);
          const float bottom = t01[c] + fx * (t11[c] - t01[c]);
          out[c] = top + fy * (bottom - top);
        }
        continue;
      }
      for (int c = 0; c < 4; ++c) {
        const float top = texel(x0, y0, c) + fx * (texel(x0 + 1, y0, c) - texel(x0, y0, c));
        const float bottom = texel(x0, y0 + 1, c) + fx * (texel(x0 + 1, y0 + 1, c) - texel(x0, y0 + 1, c));
        out[c] = top + fy * (bottom - top);
      }
    }
  });
  return image;
}

}  // namespace fcv::shearwarp
