// Shear-warp projection of the voxel lists (thesis §2.4 "Implementation"; Lacroute & Levoy,
// "Fast volume rendering using a shear-warp factorization of the viewing transformation",
// SIGGRAPH 1994): the view is factored into a shear of the volume slices onto the base plane
// (perpendicular to the principal axis) and a 2D warp of the base plane into the image.
//
// No interpolation inside the volume: every voxel is projected onto its nearest base-plane
// pixel. Two base-plane buffers implement two-level rendering (thesis §2.4): the local object
// buffer holds the running representative of the front object crossing per pixel (its state
// and the ID of the style it belongs to), the global buffer the combination of the
// representatives in front of it. Per projected voxel: if its style equals the style in the
// local buffer, the local representative is updated; else the local representative is
// flushed into the global buffer (global mode) and the local buffer restarts with this voxel.
// The run lengths stored with each voxel (voxel_lists.h) also restart it where a ray leaves
// the object and re-enters it, as the reference's segments do. A final pass flushes every
// pixel; the warp (bilinear, including the scale) gives the image.
//
// Styles with per-voxel colours (ObjectStyle::voxel_colours, voxel_objects_shear_warp.h) are
// DVR of those colours without shading.
// The representatives are made by the reference's per-mode math (representative.h); the
// shading of voxels uses the tables of the lists' quantized directions (gradient_code.h, 12 bits
// by default). Threads own bands of
// base-plane scanlines, so every pixel sees the same voxels in the same order for any thread
// count: images do not depend on it.
#pragma once
#include "accelerated/twolevel/gradient_code.h"
#include "accelerated/twolevel/voxel_lists.h"
#include "core/camera.h"
#include "core/image.h"

#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace fcv::shearwarp {

// The shear-warp factorization of one view (Lacroute & Levoy §3: eqs. for the shear and the
// warp of parallel projections; §4.3 / Lacroute's thesis §4 for perspective, where every slice
// is also scaled about the eye's position).
struct Factorization {
  AxisFrame frame;                  // principal axis: largest |component| of the (central) viewing direction in index space
  bool ascending = true;            // slices are visited front to back in ascending depth
  int base_depth = 0;               // the slice the base plane lies in (the front slice)
  bool perspective = false;
  Eigen::Vector3d eye{0, 0, 0};     // perspective: the eye, index coordinates
  Eigen::Vector3d view_index{0, 0, 0};  // parallel: the viewing direction in index coordinates
  // Base-plane pixel of voxel (column, row) in slice k: round(scale_k * column + column_offset_k), same for rows.
  struct Slice {
    double scale = 1, column_offset = 0, row_offset = 0;
    int column_shift = 0, row_shift = 0;  // parallel: the rounded offsets (scale 1)
    // The outermost column and row of the slice whose nearest base-plane pixel lies outside
    // the slice's extent between its outermost voxel centres (-1: none). The reference's field
    // exists between the outermost centres only (reference/twolevel/ray_caster.cpp), so a ray
    // through that pixel's centre misses the slice there; projecting the voxel anyway would
    // widen every sheared slice by up to half a voxel on each side (Lacroute & Levoy §3: a voxel
    // is a sample at its centre), which grows into a chord error of up to 0.5 / tan(angle)
    // voxels on a face seen nearly edge-on.
    int outside_columns[2] = {-1, -1}, outside_rows[2] = {-1, -1};
    bool outside(int column, int row) const {
      return column == outside_columns[0] || column == outside_columns[1] || row == outside_rows[0] ||
             row == outside_rows[1];
    }
  };
  std::vector<Slice> slices;
  int width = 0, height = 0;        // base-plane size
  double step_world = 1;            // world length of the central ray from one slice to the next
  // Warp: base-plane position of image position (px, py). Parallel: the ray origin in index
  // coordinates is affine in (px, py); perspective: the ray direction (scaled to unit length
  // along the view) is.
  Eigen::Vector3d warp_origin{0, 0, 0}, warp_dx{0, 0, 0}, warp_dy{0, 0, 0};
  // The volume's box between the outermost voxel centres, [0, dims - 1] per axis, in the
  // frame of the warp (index coordinates, shifted like the base plane along column and row).
  Eigen::Vector3d box_lo{0, 0, 0}, box_hi{0, 0, 0};
  Eigen::Vector2d base_position(double px, double py) const;
  // Whether the ray of image position (px, py) crosses the box with a chord of positive
  // length, as the reference's rays must to sample anything (reference/twolevel/ray_caster.cpp).
  bool ray_in_volume(double px, double py) const;
};

// Throws InputError when a perspective eye lies within the volume's extent along the
// principal axis (no shear-warp factorization exists there).
Factorization factorize(const Camera& camera, const Grid& grid);

// The nearest base-plane pixel of a continuous base-plane position.
inline int round_to_pixel(double x) { return int(std::floor(x + 0.5)); }

// The base-plane pixel column and row of voxel (column, row) of slice `slice` (parallel views
// shift each slice by a whole pixel; perspective ones also scale it about the eye).
inline int base_column(const Factorization::Slice& slice, bool perspective, int column) {
  return perspective ? round_to_pixel(slice.scale * column + slice.column_offset) : column + slice.column_shift;
}
inline int base_row(const Factorization::Slice& slice, bool perspective, int row) {
  return perspective ? round_to_pixel(slice.scale * row + slice.row_offset) : row + slice.row_shift;
}

// Depth in [0, 1] over the bounding sphere, front to back (MIP with depth cueing), of a voxel:
// base[depth] + column * per_column + row * per_row, in the principal axis' frame.
struct VoxelDepth {
  std::vector<double> base;
  double per_column = 0, per_row = 0;
  double at(int depth, int column, int row) const { return base[std::size_t(depth)] + column * per_column + row * per_row; }
};
VoxelDepth voxel_depth(const Factorization& f, const Grid& grid, const Eigen::Vector3d& view_dir, double bounding_radius);

// The warp of a base-plane image (RGBA at every `stride` floats, row by row) into the image.
// A voxel is a sample at its centre and the reconstructed field exists between the outermost
// centres only (Lacroute & Levoy §3: the volume is a sampled continuous function; the reference
// samples within [0, dims - 1]): image pixels whose ray misses that box stay empty, instead of
// taking the bilinear ramp of the border base-plane pixels towards the empty ones outside, which
// would widen the volume's silhouette by up to one voxel (measured: neghip at azimuth 89°).
Image warp_base_plane(const Factorization& f, const Camera& camera, const float* rgba, std::size_t stride, int threads);
// warp_base_plane, the same image bit for bit (tested on random views), with the pixels drawn
// found per image row of a parallel view (one interval, from the slab equations, settled by
// warp_base_plane's exact tests at its ends) instead of testing each pixel's ray; perspective
// views are warped by warp_base_plane. The renderers' warp.
Image warp_base_plane_by_rows(const Factorization& f, const Camera& camera, const float* rgba, std::size_t stride,
                              int threads);

namespace kernels {

// The tables a frame's projection reads, recomputed only when light, view or material change
// (thesis §2.4): the shading per normal code, the contour view weights per style, and the DVR
// opacity correction for the view's slice step (projection_kernels.h opacity_correction_tables).
struct ViewTables {
  ShadingTable shading;
  std::vector<ViewWeightTable> view_weights;  // per style (contour styles only)
  std::vector<float> opacity_correction;      // for a slice step of
  double correction_length = 0;               // this many voxels
  void update(const BoundScene& scene, const DirectionCode& code, const Eigen::Vector3d& view, double length_voxels);
};

// One frame's view, what every run of the projection reads besides the tables.
struct Frame {
  const Factorization* f = nullptr;
  Eigen::Vector3d view{0, 0, 1};
  double length_voxels = 1;  // DVR opacity correction: voxels (smallest spacing) per slice step
  double step_world = 1;     // x-ray: world length per slice step
  VoxelDepth depth;          // MIP with depth cueing
  bool terminate = false;
  float termination = 2;
};
// The frame of view `f` (factored from `camera`), with `tables` brought up to date for it: early
// ray termination at `termination_opacity` (above 1: never) in global DVR only.
Frame begin_frame(const Factorization& f, const Camera& camera, const BoundScene& scene, const DirectionCode& code,
                  double termination_opacity, ViewTables& tables);

// Early ray termination's opaque base-plane pixels with links from every opaque pixel to the
// next pixel of its row that may be open (Lacroute & Levoy §4.1, "opaque pixel links"), walked
// with path halving. Rows of width + 1 links (the last: past the row's end, always open).
// One of the per-mode projection steps of projection_kernels.h, declared here because the
// renderers' classes hold it (projection_kernels.h includes this header).
class OpaqueLinks {
 public:
  void reset(int width, int height, bool with_links) {
    width_ = std::size_t(width);
    opaque_.assign(std::size_t(width) * std::size_t(height), 0);
    link_.clear();
    if (!with_links) return;
    link_.resize((width_ + 1) * std::size_t(height));
    for (std::size_t i = 0; i < link_.size(); ++i) link_[i] = std::uint32_t(i);
  }
  bool linked() const { return !link_.empty(); }
  bool opaque(std::size_t pixel) const { return opaque_[pixel] != 0; }
  void mark(std::size_t pixel) {
    if (opaque_[pixel]) return;
    opaque_[pixel] = 1;
    if (link_.empty()) return;
    const std::size_t link = pixel + pixel / width_;
    link_[link] = std::uint32_t(link + 1);
  }
  // The first column >= `column` of row `row` whose pixel is not opaque (the width when none).
  int next_open(int row, int column) {
    const std::uint32_t first = std::uint32_t(std::size_t(row) * (width_ + 1));
    std::uint32_t at = first + std::uint32_t(column);
    while (link_[at] != at) {  // path halving: every link walked skips one more pixel
      const std::uint32_t next = link_[at];
      link_[at] = link_[next];
      at = next;
    }
    return int(at - first);
  }

 private:
  std::size_t width_ = 0;
  std::vector<unsigned char> opaque_;
  std::vector<std::uint32_t> link_;
};

}  // namespace kernels

struct ShearWarpOptions {
  // Early ray termination (beyond the paper): a base-plane pixel whose opacity reaches this is
  // not updated any more. Above 1: off (every stored voxel is projected, as in the thesis).
  double termination_opacity = 2;
  // With early ray termination: skip the voxels of a row that fall on a run of opaque
  // base-plane pixels in one step, by links from every opaque pixel to the next pixel of its
  // row that is not (Lacroute & Levoy §4.1, "opaque pixel links", with path compression),
  // instead of testing every voxel's pixel. The same voxels are projected either way: the
  // image is identical; only the voxels looked at (counter voxels_visited) differ.
  bool skip_opaque_runs = true;
  // Records, per base-plane pixel, the styles of the representatives in flush order (tests).
  bool record_order = false;
};

class ShearWarpRenderer {
 public:
  // `scene` and `lists` must outlive the renderer.
  ShearWarpRenderer(const BoundScene& scene, const VoxelLists& lists, ShearWarpOptions options = {});

  // One frame: premultiplied RGBA over transparent black. Counters: voxels_stored,
  // voxels_processed (voxels projected), voxels_visited (list entries read: processed, plus
  // those found behind an opaque pixel), base_plane_pixels.
  Image render(const Camera& camera, int threads, std::map<std::string, double>* counters = nullptr);

  // After render(): the factorization used and, with record_order, each base-plane pixel's
  // representatives' styles in front-to-back order.
  const Factorization& factorization() const { return factorization_; }
  const std::vector<std::vector<int>>& order() const { return order_; }

 private:
  struct LocalPixel {
    int style = -1;       // the style whose representative is being accumulated; -1 none
    int last_depth = 0;   // the slice of the last voxel added
    float state[6] = {0, 0, 0, 0, 0, 0};
  };
  struct GlobalPixel {
    float rgba[4] = {0, 0, 0, 0};
    float best = -1;      // global MIP: intensity of the representative kept
  };
  struct Band;
  using Frame = kernels::Frame;

  void project_band(const Frame& frame, int row_begin, int row_end, std::size_t& processed, std::size_t& visited);
  template <class Kernel, bool Perspective>
  std::size_t project_run(const Frame& frame, const RenderListEntry& entry, const StyleRun& run, int row_begin,
                          int row_end, std::size_t& visited);
  void flush(const Frame& frame, std::size_t pixel);
  void start(LocalPixel& local, int style, int kernel) const;
  Image warp(const Camera& camera, int threads) const;

  const BoundScene* scene_;
  const VoxelLists* lists_;
  ShearWarpOptions options_;
  kernels::ViewTables tables_;
  std::vector<int> kernel_of_style_;
  Factorization factorization_;
  std::vector<LocalPixel> local_;
  std::vector<GlobalPixel> global_;
  kernels::OpaqueLinks opaque_;  // early ray termination
  std::vector<std::vector<int>> order_;
};

}  // namespace fcv::shearwarp
