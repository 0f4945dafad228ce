#include "accelerated/rbf/octree_fragments.h"

#include "core/parallel.h"

#include <algorithm>

namespace fcv::rbf {

CellTraversal::CellTraversal(const Octree& octree, const RenderFrame& frame) : octree_(&octree), frame_(&frame) {
  const bool perspective = frame.camera().spec().projection == Projection::Perspective;
  const Eigen::Vector3d eye = frame.camera().eye() + 0.5 * (frame.box_lo() + frame.box_hi());  // world
  order_ = octree.leaves_front_to_back(frame.camera().view_dir(), perspective ? &eye : nullptr);
  rank_.assign(octree.cells().size(), -1);
  for (std::size_t r = 0; r < order_.size(); ++r) rank_[std::size_t(order_[r])] = int(r);
}

FragmentBatches CellTraversal::tile(std::size_t t) const {
  const RenderFrame& frame = *frame_;
  std::vector<std::size_t> index;
  std::vector<Eigen::Vector3d> position;
  std::vector<int> leaf_rank;
  const int y0 = int(t) * kTileRows, y1 = std::min(frame.height(), y0 + kTileRows);
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < frame.width(); ++x) {
      const RenderFrame::Span& s = frame.span(x, y);
      for (int k = s.begin; k < s.end; ++k) {
        const Eigen::Vector3d p = frame.fragment(x, y, k);
        index.push_back(frame.field_offset(x, y) + std::size_t(k - s.begin));
        position.push_back(p);
        leaf_rank.push_back(rank_[std::size_t(octree_->leaf_of(p))]);
      }
    }
  // Counting sort by leaf rank: each leaf's fragments together, leaves front to back.
  std::vector<std::size_t> start(order_.size() + 1, 0);
  for (int r : leaf_rank) ++start[std::size_t(r) + 1];
  for (std::size_t r = 0; r < order_.size(); ++r) start[r + 1] += start[r];
  std::vector<std::size_t> sorted(index.size());
  std::vector<std::size_t> next(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < index.size(); ++i) sorted[next[std::size_t(leaf_rank[i])]++] = i;

  FragmentBatches out;
  for (std::size_t r = 0; r < order_.size(); ++r)
    for (std::size_t b = start[r]; b < start[r + 1]; b += kBatch) {
      const std::size_t n = std::min<std::size_t>(kBatch, start[r + 1] - b);
      out.leaf.push_back(order_[r]);
      out.lanes.push_back(int(n));
      for (std::size_t p = 0; p < std::size_t(kBatch); ++p) {
        const std::size_t i = sorted[b + std::min(p, n - 1)];
        out.field_index.push_back(index[i]);
        out.position.push_back(position[i]);
      }
    }
  return out;
}

OctreeWork CellTraversal::work(const FragmentBatches& batches) const {
  OctreeWork w;
  for (std::size_t b = 0; b < batches.size(); ++b) {
    const OctreeCell& cell = octree_->cells()[std::size_t(batches.leaf[b])];
    w.gaussians += double(batches.lanes[b]) * cell.padded;
    w.padding += double(batches.lanes[b]) * (cell.padded - cell.count);
    w.passes += double(batches.lanes[b]) * cell.passes;
  }
  return w;
}

std::vector<double> evaluate_fragments(const Octree& octree, const RenderFrame& frame, int threads, OctreeWork* work) {
  std::vector<double> field(frame.fragment_count());
  const CellTraversal traversal(octree, frame);
  const RbfArrays& rbf = octree.rbfs();
  const float bias = float(octree.model().bias);
  std::vector<OctreeWork> tile_work(traversal.tiles());
  parallel_for(0, traversal.tiles(), threads, [&](std::size_t t) {
    const FragmentBatches batches = traversal.tile(t);
    alignas(64) float px[kBatch], py[kBatch], pz[kBatch], acc[kBatch];
    for (std::size_t b = 0; b < batches.size(); ++b) {
      const int leaf = batches.leaf[b];
      const OctreeCell& cell = octree.cells()[std::size_t(leaf)];
      const Eigen::Vector3d* pos = &batches.position[b * kBatch];
      for (int p = 0; p < kBatch; ++p) {
        px[p] = float(pos[p].x());
        py[p] = float(pos[p].y());
        pz[p] = float(pos[p].z());
        acc[p] = 0;
      }
      // Fig. 3: passes of at most pass_size() RBFs; acc is the intermediate buffer between passes.
      for (std::uint32_t first = 0; first < cell.padded; first += octree.pass_size()) {
        const std::uint32_t len = std::min(octree.pass_size(), cell.padded - first);
        const std::uint32_t o = cell.offset + first;
        accumulate_gaussians(&rbf.cx[o], &rbf.cy[o], &rbf.cz[o], &rbf.a[o], &rbf.w[o], len, px, py, pz, acc);
      }
      for (int p = 0; p < batches.lanes[b]; ++p)  // Fig. 5: "add bias and interpolated error"
        field[batches.field_index[b * kBatch + std::size_t(p)]] = double(acc[p] + bias + float(octree.corner_error(leaf, pos[p])));
    }
    tile_work[t] = traversal.work(batches);
  });
  if (work) {
    *work = {};
    for (const OctreeWork& t : tile_work) work->add(t);
  }
  return field;
}

}  // namespace fcv::rbf
