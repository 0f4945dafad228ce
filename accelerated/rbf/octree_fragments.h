// Cell-wise reconstruction of a frame's fragments with the octree (seed paper §6.1–6.3).
//
// The frame is cut into tiles of rows. In a tile every fragment is located in its leaf, and the
// leaves are visited in the front-to-back order of the recursive child sort
// (Octree::leaves_front_to_back); each leaf's fragments form batches of kBatch that are evaluated
// against the leaf's contiguous RBF list (gaussian_batch.h on the CPU, the OpenCL kernels on a
// device). With fixed fragment-program sizes a leaf's list is evaluated in passes of at most
// Octree::pass_size() RBFs, the running sum kept between passes (the ping-pong buffers of Fig. 3),
// the last pass padded to its program's size: the padding is evaluated and counted, so the
// emulation costs what the paper's programs would.
// Values are written in RenderOutput::field order (render_frame.h); compose_image then
// composites them exactly as it does the reference's.
#pragma once
#include "accelerated/rbf/gaussian_batch.h"
#include "accelerated/rbf/octree.h"
#include "reference/rbf/render_frame.h"

#include <cstddef>
#include <vector>

namespace fcv::rbf {

struct OctreeWork {
  double gaussians = 0;   // Gaussians evaluated, padding included
  double padding = 0;     // of which zero-weight padding
  double passes = 0;      // fragment passes (a fragment of a k-pass cell counts k)
  void add(const OctreeWork& o) { gaussians += o.gaussians; padding += o.padding; passes += o.passes; }
};

// A tile's fragments grouped by leaf, leaves front to back, kBatch per batch (a leaf's last batch
// repeats its last fragment in the unused lanes).
struct FragmentBatches {
  std::vector<int> leaf;                  // per batch
  std::vector<int> lanes;                 // per batch: fragments in use
  std::vector<std::size_t> field_index;   // kBatch per batch
  std::vector<Eigen::Vector3d> position;  // kBatch per batch, world
  std::size_t size() const { return leaf.size(); }
};

class CellTraversal {
 public:
  static constexpr int kTileRows = 4;
  CellTraversal(const Octree& octree, const RenderFrame& frame);
  std::size_t tiles() const { return std::size_t((frame_->height() + kTileRows - 1) / kTileRows); }
  FragmentBatches tile(std::size_t t) const;
  // The work of evaluating `batches` (real lanes only).
  OctreeWork work(const FragmentBatches& batches) const;

 private:
  const Octree* octree_;
  const RenderFrame* frame_;
  std::vector<int> order_, rank_;
};

// The CPU evaluation: every tile on its own thread, batches through accumulate_gaussians.
std::vector<double> evaluate_fragments(const Octree& octree, const RenderFrame& frame, int threads, OctreeWork* work);

}  // namespace fcv::rbf
