// Cell-wise reconstruction of a frame's fragments with the octree (seed paper §6.1–6.3).
//
// The frame is cut into tiles of kTile × kTile pixels. In a tile every fragment is located in its
// leaf — walking each row of the tile slice by slice and, in a slice, pixel by pixel, the leaf of
// the previous fragment is kept while the fragment stays inside it, so the octree is descended
// only where the walk enters another leaf — and the leaves are visited in the front-to-back order
// of the recursive child sort (Octree::leaves_front_to_back). Every lane of a batch is its own
// sum, so which fragments share a batch changes no fragment's value. Each leaf's fragments form batches of kBatch, positions relative
// to the leaf's origin in float, that are evaluated against the leaf's contiguous RBF list
// (gaussian_batch.h on the CPU, the OpenCL kernels on a device). With fixed fragment-program
// sizes a leaf's list is evaluated in passes of at most Octree::pass_size() RBFs, the running sum
// kept between passes (the ping-pong buffers of Fig. 3), the last pass padded to its program's
// size: the padding is evaluated and counted, so the emulation costs what the paper's programs would.
// Values are written in RenderOutput::field order (render_frame.h); compose_image then
// composites them exactly as it does the reference's.
#pragma once
#include "accelerated/rbf/gaussian_batch.h"
#include "accelerated/rbf/octree.h"
#include "core/uninitialized_allocator.h"
#include "reference/rbf/render_frame.h"

#include <cstddef>
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace fcv::rbf {

struct OctreeWork {
  double gaussians = 0;   // Gaussians evaluated for real fragments, padding included
  double padding = 0;     // of which zero-weight padding
  double passes = 0;      // fragment passes (a fragment of a k-pass cell counts k)
  double lane_slots = 0;  // Gaussians the batches compute, idle lanes of partial batches included
  void add(const OctreeWork& o) {
    gaussians += o.gaussians;
    padding += o.padding;
    passes += o.passes;
    lane_slots += o.lane_slots;
  }
};

// A tile's fragments grouped by leaf, leaves front to back, `width` per batch (a leaf's last batch
// repeats its last fragment in the unused lanes). The width is kBatch for the OpenCL kernels, the
// CPU path's GaussianPath::lanes on the CPU.
struct FragmentBatches {
  int width = kBatch;                     // lanes per batch
  std::vector<int> leaf;                  // per batch
  std::vector<int> lanes;                 // per batch: fragments in use
  std::vector<std::size_t, UninitializedAllocator<std::size_t>> field_index;  // width per batch
  std::vector<float, UninitializedAllocator<float>> xyz;  // 3 width per batch: x[width], y[width], z[width], relative to the leaf's origin
  std::size_t size() const { return leaf.size(); }
};

class CellTraversal {
 public:
  static constexpr int kTile = 32;
  CellTraversal(const Octree& octree, const RenderFrame& frame);
  std::size_t tiles() const { return std::size_t(tiles_x_) * std::size_t(tiles_y_); }
  FragmentBatches tile(std::size_t t, int width = kBatch) const;
  // The work of evaluating `batches`.
  OctreeWork work(const FragmentBatches& batches) const;
  // Bias plus the interpolated corner error (Fig. 5: "add bias and interpolated error") at lane p of batch b.
  float offset(const FragmentBatches& batches, std::size_t b, int p) const;

 private:
  const Octree* octree_;
  const RenderFrame* frame_;
  int tiles_x_ = 0, tiles_y_ = 0;
  std::vector<int> order_, rank_;
  // Per cell, the box of the points leaf_of() sends there: [lo, hi) per axis, infinite at the root's faces.
  std::vector<Eigen::Vector3d> lo_, hi_;
  bool inside(int cell, const Eigen::Vector3d& p) const {
    const Eigen::Vector3d &lo = lo_[std::size_t(cell)], &hi = hi_[std::size_t(cell)];
    return p.x() >= lo.x() && p.y() >= lo.y() && p.z() >= lo.z() && p.x() < hi.x() && p.y() < hi.y() && p.z() < hi.z();
  }
};

// The CPU evaluation: every tile on its own thread, batches of path.lanes through path.fn
// (gaussian_batch.h; default: selected_gaussian_path()). `kernel_cpu_ms` (optional): the time
// spent in the batches, summed over threads.
std::vector<double> evaluate_fragments(const Octree& octree, const RenderFrame& frame, int threads, OctreeWork* work,
                                       const GaussianPath& path, double* kernel_cpu_ms = nullptr);
std::vector<double> evaluate_fragments(const Octree& octree, const RenderFrame& frame, int threads, OctreeWork* work);

}  // namespace fcv::rbf
