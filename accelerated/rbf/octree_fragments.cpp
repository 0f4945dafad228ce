#include "accelerated/rbf/octree_fragments.h"

#include "core/parallel.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <limits>

namespace fcv::rbf {

CellTraversal::CellTraversal(const Octree& octree, const RenderFrame& frame) : octree_(&octree), frame_(&frame) {
  tiles_x_ = (frame.width() + kTile - 1) / kTile;
  tiles_y_ = (frame.height() + kTile - 1) / kTile;
  const bool perspective = frame.camera().spec().projection == Projection::Perspective;
  const Eigen::Vector3d eye = frame.camera().eye() + 0.5 * (frame.box_lo() + frame.box_hi());  // world
  order_ = octree.leaves_front_to_back(frame.camera().view_dir(), perspective ? &eye : nullptr);
  const auto& cells = octree.cells();
  rank_.assign(cells.size(), -1);
  for (std::size_t r = 0; r < order_.size(); ++r) rank_[std::size_t(order_[r])] = int(r);
  // Children's boxes from the parents' split points, exactly the comparisons of Octree::leaf_of.
  const double inf = std::numeric_limits<double>::infinity();
  lo_.assign(cells.size(), Eigen::Vector3d::Constant(-inf));
  hi_.assign(cells.size(), Eigen::Vector3d::Constant(inf));
  for (std::size_t c = 0; c < cells.size(); ++c) {  // children come after their parent
    if (cells[c].leaf()) continue;
    for (int k = 0; k < 8; ++k) {
      const std::size_t child = std::size_t(cells[c].first_child + k);
      for (int a = 0; a < 3; ++a) {
        const bool high = (k >> a) & 1;
        lo_[child][a] = high ? cells[c].split[a] : lo_[c][a];
        hi_[child][a] = high ? hi_[c][a] : cells[c].split[a];
      }
    }
  }
}

FragmentBatches CellTraversal::tile(std::size_t t, int width) const {
  const RenderFrame& frame = *frame_;
  const auto& cells = octree_->cells();
  const int x0 = int(t % std::size_t(tiles_x_)) * kTile, y0 = int(t / std::size_t(tiles_x_)) * kTile;
  const int x1 = std::min(frame.width(), x0 + kTile), y1 = std::min(frame.height(), y0 + kTile);
  std::size_t count = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) count += std::size_t(frame.span(x, y).end - frame.span(x, y).begin);
  // Per fragment: its field index, its leaf's rank and its position relative to the leaf's origin.
  std::vector<std::size_t> index;
  std::vector<int> leaf_rank;
  std::vector<std::array<float, 3>> local;
  index.reserve(count);
  leaf_rank.reserve(count);
  local.reserve(count);
  std::vector<Eigen::Vector3d> line(std::size_t(std::max(frame.slices(), 1)));
  int leaf = -1;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const RenderFrame::Span& s = frame.span(x, y);
      if (s.end <= s.begin) continue;
      frame.fragments(x, y, line.data());
      const std::size_t first = frame.field_offset(x, y);
      for (int k = 0; k < s.end - s.begin; ++k) {
        const Eigen::Vector3d& p = line[std::size_t(k)];
        if (leaf < 0 || !inside(leaf, p)) leaf = octree_->leaf_of(p);  // the ray entered another leaf
        const Eigen::Vector3d d = p - cells[std::size_t(leaf)].origin;
        index.push_back(first + std::size_t(k));
        leaf_rank.push_back(rank_[std::size_t(leaf)]);
        local.push_back({float(d.x()), float(d.y()), float(d.z())});
      }
    }
  // Counting sort by leaf rank: each leaf's fragments together, leaves front to back.
  std::vector<std::uint32_t> start(order_.size() + 1, 0);
  for (int r : leaf_rank) ++start[std::size_t(r) + 1];
  std::size_t batches = 0;
  const std::size_t W = std::size_t(width);
  for (std::size_t r = 0; r < order_.size(); ++r) {
    batches += (start[r + 1] + W - 1) / W;
    start[r + 1] += start[r];
  }
  std::vector<std::uint32_t> sorted(index.size());
  {
    std::vector<std::uint32_t> next(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < index.size(); ++i) sorted[next[std::size_t(leaf_rank[i])]++] = std::uint32_t(i);
  }
  FragmentBatches out;
  out.width = width;
  out.leaf.reserve(batches);
  out.lanes.reserve(batches);
  out.field_index.resize(batches * W);
  out.xyz.resize(batches * 3 * W);
  std::size_t b = 0;
  for (std::size_t r = 0; r < order_.size(); ++r)
    for (std::size_t f = start[r]; f < start[r + 1]; f += W, ++b) {
      const std::size_t n = std::min<std::size_t>(W, start[r + 1] - f);
      out.leaf.push_back(order_[r]);
      out.lanes.push_back(int(n));
      float* xyz = &out.xyz[b * 3 * W];
      for (std::size_t p = 0; p < W; ++p) {
        const std::size_t i = sorted[f + std::min(p, n - 1)];
        out.field_index[b * W + p] = index[i];
        xyz[p] = local[i][0];
        xyz[W + p] = local[i][1];
        xyz[2 * W + p] = local[i][2];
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
    w.lane_slots += double(batches.width) * cell.padded;
  }
  return w;
}

float CellTraversal::offset(const FragmentBatches& batches, std::size_t b, int p) const {
  const int leaf = batches.leaf[b];
  const OctreeCell& cell = octree_->cells()[std::size_t(leaf)];
  const float bias = float(octree_->model().bias);
  if (!cell.has_corner_error) return bias;
  const std::size_t W = std::size_t(batches.width);
  const float* xyz = &batches.xyz[b * 3 * W];
  const Eigen::Vector3d x = cell.origin + Eigen::Vector3d(xyz[p], xyz[W + p], xyz[2 * W + p]);
  return bias + float(octree_->corner_error(leaf, x));
}

std::vector<double> evaluate_fragments(const Octree& octree, const RenderFrame& frame, int threads, OctreeWork* work,
                                       const GaussianPath& path, double* kernel_cpu_ms) {
  std::vector<double> field(frame.fragment_count());
  const CellTraversal traversal(octree, frame);
  const RbfArrays& rbf = octree.rbfs();
  std::vector<OctreeWork> tile_work(traversal.tiles());
  std::vector<double> tile_ms(kernel_cpu_ms ? traversal.tiles() : 0);
  const std::size_t W = std::size_t(path.lanes);
  parallel_for(0, traversal.tiles(), threads, [&](std::size_t t) {
    const FragmentBatches batches = traversal.tile(t, path.lanes);
    alignas(64) float acc[kMaxLanes];
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t b = 0; b < batches.size(); ++b) {
      const OctreeCell& cell = octree.cells()[std::size_t(batches.leaf[b])];
      std::fill(acc, acc + W, 0.0f);
      // Fig. 3: passes of at most pass_size() RBFs; acc is the intermediate buffer between passes.
      for (std::uint32_t first = 0; first < cell.padded; first += octree.pass_size()) {
        const std::uint32_t len = std::min(octree.pass_size(), cell.padded - first);
        const std::uint32_t o = cell.offset + first;
        path.fn(&rbf.cx[o], &rbf.cy[o], &rbf.cz[o], &rbf.a[o], &rbf.w[o], len, &batches.xyz[b * 3 * W], acc);
      }
      for (int p = 0; p < batches.lanes[b]; ++p)  // Fig. 5: "add bias and interpolated error"
        field[batches.field_index[b * W + std::size_t(p)]] = double(acc[p] + traversal.offset(batches, b, p));
    }
    if (kernel_cpu_ms) tile_ms[t] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    tile_work[t] = traversal.work(batches);
  });
  if (work) {
    *work = {};
    for (const OctreeWork& t : tile_work) work->add(t);
  }
  if (kernel_cpu_ms) {
    *kernel_cpu_ms = 0;
    for (double ms : tile_ms) *kernel_cpu_ms += ms;
  }
  return field;
}

std::vector<double> evaluate_fragments(const Octree& octree, const RenderFrame& frame, int threads, OctreeWork* work) {
  return evaluate_fragments(octree, frame, threads, work, selected_gaussian_path());
}

}  // namespace fcv::rbf
