#include "accelerated/twolevel/shear_warp.h"

#include "accelerated/twolevel/projection_kernels.h"
#include "core/error.h"
#include "core/parallel.h"
#include "core/sampling.h"
#include "reference/twolevel/representative.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fcv::shearwarp {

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
namespace kernels {
void ViewTables::update(const BoundScene& scene, const DirectionCode& code, const Eigen::Vector3d& view, double length_voxels) {
  const TwoLevelScene& s = scene.scene;
  shading.update(view, s.material, code);
  view_weights.resize(s.styles.size());
  for (std::size_t i = 0; i < s.styles.size(); ++i)
    if (s.styles[i].mode == LocalMode::Contour) view_weights[i].update(view, s.styles[i].contour.exponent, code);
  if (opacity_correction.empty() || correction_length != length_voxels) {  // the step changes with the view
    correction_length = length_voxels;
    opacity_correction = opacity_correction_tables(length_voxels, view, s.material);
  }
}

Frame begin_frame(const Factorization& f, const Camera& camera, const BoundScene& scene, const DirectionCode& code,
                  double termination_opacity, ViewTables& tables) {
  Frame frame;
  frame.f = &f;
  frame.view = camera.view_dir();
  frame.step_world = f.step_world;
  frame.length_voxels = f.step_world / scene.voxel_length;
  frame.terminate = termination_opacity <= 1 && scene.scene.global == GlobalMode::Dvr;
  frame.termination = float(termination_opacity);
  tables.update(scene, code, frame.view, frame.length_voxels);
  frame.depth = voxel_depth(f, scene.grid(), frame.view, scene.summary.bounding_radius);
  return frame;
}
}  // namespace kernels

ShearWarpRenderer::ShearWarpRenderer(const BoundScene& scene, const VoxelLists& lists, ShearWarpOptions options)
    : scene_(&scene), lists_(&lists), options_(options) {
  for (const auto& s : scene.scene.styles) kernel_of_style_.push_back(kernels::kernel_of(s));
}

void ShearWarpRenderer::start(LocalPixel& local, int style, int kernel) const {
  local.style = style;
  kernels::start_state(local.state, kernel);
}

// The local representative into the global buffer (thesis §2.4: "flush"), by the reference's
// per-mode math and global modes (projection_kernels.h).
void ShearWarpRenderer::flush(const Frame& frame, std::size_t pixel) {
  LocalPixel& local = local_[pixel];
  if (local.style < 0) return;
  const int kernel = kernel_of_style_[std::size_t(local.style)];
  if (kernel != kernels::kHidden) {
    const Representative r =
        kernels::representative_of(*scene_, lists_->code(), frame.view, local.style, kernel, local.state);
    GlobalPixel& g = global_[pixel];
    const float opacity = kernels::combine_global(scene_->scene.global, r, g.rgba, g.best);
    if (frame.terminate && opacity >= frame.termination) opaque_.mark(pixel);
    if (options_.record_order) order_[pixel].push_back(local.style);
  }
  local.style = -1;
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
  auto base_row_of = [&](int row) { return base_row(slice, Perspective, row); };
  auto base_column_of = [&](int column) { return base_column(slice, Perspective, column); };
  // Voxels are sorted by row inside a run: the band's voxels are one contiguous range.
  const ListVoxel* first = voxels + run.begin;
  const ListVoxel* last = voxels + run.end;
  first = std::partition_point(first, last, [&](const ListVoxel& v) { return base_row_of(v.row) < row_begin; });
  last = std::partition_point(first, last, [&](const ListVoxel& v) { return base_row_of(v.row) < row_end; });

  const int style_id = run.style;
  const int depth = entry.depth;
  const bool ascending = f.ascending;
  const kernels::RunConstants c =
      kernels::run_constants<K>(tables_, *scene_, lists_->code(), frame, style_id, depth, int(f.slices.size()));
  const bool terminate = frame.terminate;
  const bool skip_runs = terminate && opaque_.linked();
  std::size_t processed = 0;
  visited += std::size_t(last - first);

  for (const ListVoxel* v = first; v != last; ++v) {
    const std::size_t pixel = std::size_t(base_row_of(v->row)) * std::size_t(width) + std::size_t(base_column_of(v->column));
    if (terminate && opaque_.opaque(pixel)) {
      if (skip_runs) {
        // Every voxel of this row up to the next open pixel falls on an opaque one: jump past
        // them (the voxels of a row are sorted by column, base columns grow with the column).
        const int open = opaque_.next_open(base_row_of(v->row), base_column_of(v->column));
        const std::uint32_t row = v->row;
        auto behind = [&](std::uint32_t key) { return (key >> 16) == row && base_column_of(int(key & 0xffff)) < open; };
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
      if (gap > 1 && kernels::new_crossing<K>(local.state, gap, ascending ? v->run_before : v->run_after)) {
        flush(frame, pixel);  // the ray left the object in between: a new crossing
        start(local, style_id, K);
      }
    } else {
      flush(frame, pixel);
      start(local, style_id, K);
    }
    local.last_depth = depth;
    ++processed;
    if (kernels::accumulate<K>(local.state, c, v->value, v->normal, v->sample.data(), v->column, v->row))
      opaque_.mark(pixel);
  }
  return processed;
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
      kernels::dispatch(kernel_of_style_[std::size_t(run.style)], go);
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

  const Frame frame = kernels::begin_frame(f, camera, b, lists_->code(), options_.termination_opacity, tables_);

  const std::size_t pixels = std::size_t(f.width) * std::size_t(f.height);
  local_.assign(pixels, LocalPixel{});
  global_.assign(pixels, GlobalPixel{});
  opaque_.reset(frame.terminate ? f.width : 0, frame.terminate ? f.height : 0, frame.terminate && options_.skip_opaque_runs);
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
  return warp_base_plane_by_rows(factorization_, camera, global_.empty() ? nullptr : global_[0].rgba, 5, threads);
}

// ---- the warp -------------------------------------------------------------------------------

namespace {

// A base-plane image (RGBA at every `stride` floats, row by row) and its bilinear sample at a
// base-plane position (texels outside it are transparent black).
struct BasePlaneImage {
  const float* rgba;
  std::size_t stride;
  int w, h;
  std::size_t row_stride;
  BasePlaneImage(const float* rgba_, std::size_t stride_, int width, int height)
      : rgba(rgba_), stride(stride_), w(width), h(height), row_stride(std::size_t(width) * stride_) {}

  float texel(int x, int y, int c) const {
    if (x < 0 || y < 0 || x >= w || y >= h) return 0.0f;
    return rgba[std::size_t(y) * row_stride + std::size_t(x) * stride + std::size_t(c)];
  }
  void sample(const Eigen::Vector2d& p, float* out) const {
    const int x0 = int(std::floor(p.x())), y0 = int(std::floor(p.y()));
    const float fx = float(p.x() - x0), fy = float(p.y() - y0);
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
      return;
    }
    for (int c = 0; c < 4; ++c) {
      const float top = texel(x0, y0, c) + fx * (texel(x0 + 1, y0, c) - texel(x0, y0, c));
      const float bottom = texel(x0, y0 + 1, c) + fx * (texel(x0 + 1, y0 + 1, c) - texel(x0, y0 + 1, c));
      out[c] = top + fy * (bottom - top);
    }
  }
};

// The half-line of x where a + b x > 0 (strict) or >= 0, intersected into [lo, hi] (reals).
void keep_where_positive(double a, double b, double& lo, double& hi) {
  if (b == 0) {
    if (!(a > 0)) lo = 1, hi = 0;  // nowhere (strictness at a == 0 is the fix-up's)
    return;
  }
  const double root = -a / b;
  if (b > 0) lo = std::max(lo, root);
  else hi = std::min(hi, root);
}

}  // namespace

// The warp (Lacroute & Levoy §3): every image pixel samples the base plane bilinearly at the
// point its ray crosses the base plane; the scale to the image is part of it.
Image warp_base_plane(const Factorization& f, const Camera& camera, const float* rgba, std::size_t stride, int threads) {
  Image image(camera.width(), camera.height());
  const int w = f.width, h = f.height;
  const BasePlaneImage base(rgba, stride, w, h);
  parallel_for(0, std::size_t(camera.height()), threads, [&](std::size_t y) {
    // Parallel views: the base-plane position is affine along the image row.
    const Eigen::Vector2d start = f.base_position(0.5, double(y) + 0.5);
    const Eigen::Vector2d step = f.base_position(1.5, double(y) + 0.5) - start;
    for (int x = 0; x < camera.width(); ++x) {
      const Eigen::Vector2d p = f.perspective ? f.base_position(x + 0.5, double(y) + 0.5) : Eigen::Vector2d(start + x * step);
      if (!(p.x() > -1 && p.y() > -1 && p.x() < w && p.y() < h)) continue;
      if (!f.ray_in_volume(x + 0.5, double(y) + 0.5)) continue;
      base.sample(p, image.at(x, int(y)));
    }
  });
  return image;
}

// warp_base_plane of a parallel view (shear_warp.h), the same image bit for bit, with the
// per-pixel tests taken per row: the pixels of an image row whose base-plane position lies in
// (-1, width) x (-1, height) and whose ray crosses the volume's box with a positive chord
// (Factorization::ray_in_volume) form one interval of the row (each test is convex in the
// pixel's position: the origin moves along a line, the direction is fixed), found from the
// slab equations and settled at both ends by the exact tests; inside it every pixel is
// resampled by warp_base_plane's expressions, without the tests.
Image warp_base_plane_by_rows(const Factorization& f, const Camera& camera, const float* rgba, std::size_t stride,
                              int threads) {
  if (f.perspective) return warp_base_plane(f, camera, rgba, stride, threads);
  Image image(camera.width(), camera.height());
  const int w = f.width, h = f.height, image_width = camera.width();
  const Eigen::Vector3d& d = f.view_index;
  const BasePlaneImage base(rgba, stride, w, h);
  parallel_for(0, std::size_t(camera.height()), threads, [&](std::size_t y) {
    const double py = double(y) + 0.5;
    const Eigen::Vector2d start = f.base_position(0.5, py);
    const Eigen::Vector2d step = f.base_position(1.5, py) - start;
    auto position = [&](int x) { return Eigen::Vector2d(start + x * step); };
    auto drawn = [&](int x) {  // warp_base_plane's tests
      const Eigen::Vector2d p = position(x);
      return p.x() > -1 && p.y() > -1 && p.x() < w && p.y() < h && f.ray_in_volume(x + 0.5, py);
    };
    // The interval from the equations: base-plane bounds, and per pair of slabs a, b the exit
    // of b after the entry of a and after the origin (t = (plane - origin) / d, affine in x).
    double lo = 0, hi = image_width - 1;
    keep_where_positive(start.x() + 1, step.x(), lo, hi);
    keep_where_positive(w - start.x(), -step.x(), lo, hi);
    keep_where_positive(start.y() + 1, step.y(), lo, hi);
    keep_where_positive(h - start.y(), -step.y(), lo, hi);
    const Eigen::Vector3d origin = f.warp_origin + 0.5 * f.warp_dx + py * f.warp_dy;  // of pixel x: origin + x * warp_dx
    double enter_a[3], enter_b[3], exit_a[3], exit_b[3];  // entry/exit t = a + b x per axis
    int slabs = 0;
    for (int a = 0; a < 3; ++a) {
      if (std::abs(d[a]) < 1e-300) {  // parallel to the slab: the origin inside it
        keep_where_positive(origin[a] - f.box_lo[a], f.warp_dx[a], lo, hi);
        keep_where_positive(f.box_hi[a] - origin[a], -f.warp_dx[a], lo, hi);
        continue;
      }
      const double near = d[a] > 0 ? f.box_lo[a] : f.box_hi[a], far = d[a] > 0 ? f.box_hi[a] : f.box_lo[a];
      enter_a[slabs] = (near - origin[a]) / d[a];
      exit_a[slabs] = (far - origin[a]) / d[a];
      enter_b[slabs] = exit_b[slabs] = -f.warp_dx[a] / d[a];
      ++slabs;
    }
    for (int b = 0; b < slabs; ++b) {
      keep_where_positive(exit_a[b], exit_b[b], lo, hi);
      for (int a = 0; a < slabs; ++a) keep_where_positive(exit_a[b] - enter_a[a], exit_b[b] - enter_b[a], lo, hi);
    }
    // The integer interval, settled by the exact tests (a one-pixel interval the equations miss
    // by rounding is found next to their estimate).
    int first = int(std::ceil(std::max(lo, 0.0))), last = int(std::floor(std::min(hi, double(image_width - 1))));
    if (first > last) {
      const double centre = std::clamp(0.5 * (lo + hi), 0.0, double(image_width - 1));
      first = last = -1;
      for (int x : {int(std::floor(centre)), int(std::ceil(centre))})
        if (first < 0 && drawn(x)) first = last = x;
      if (first < 0) return;
    }
    while (first <= last && !drawn(first)) ++first;
    while (last >= first && !drawn(last)) --last;
    if (first > last) return;
    while (first > 0 && drawn(first - 1)) --first;
    while (last + 1 < image_width && drawn(last + 1)) ++last;

    for (int x = first; x <= last; ++x) base.sample(position(x), image.at(x, int(y)));
  });
  return image;
}

}  // namespace fcv::shearwarp
