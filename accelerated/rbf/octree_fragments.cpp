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
  // Per fragment, in visiting order: its field index and its position relative to its leaf's
  // origin; per run of consecutive fragments in one leaf: the leaf's rank, where the run starts
  // and how long it is. A row of the tile is visited slice by slice, pixel by pixel within a slice:
  // neighbouring pixels of one slice are a pixel apart (the ray's next fragment a slice spacing,
  // several pixels, away), so the leaf of the previous fragment usually still holds the next one and
  // the octree is descended only where the walk enters another leaf.
  std::vector<std::size_t> index;
  std::vector<std::array<float, 3>> local;
  struct Run {
    int rank;
    std::uint32_t first, length;
  };
  std::vector<Run> runs;
  index.reserve(count);
  local.reserve(count);
  const std::size_t depth = std::size_t(std::max(frame.slices(), 1));  // fragments a pixel has at most
  std::vector<Eigen::Vector3d> row(std::size_t(kTile) * depth);          // the row's fragments, pixel by pixel
  int leaf = -1;
  for (int y = y0; y < y1; ++y) {
    int k_begin = std::numeric_limits<int>::max(), k_end = std::numeric_limits<int>::min();
    for (int x = x0; x < x1; ++x) {
      const RenderFrame::Span& s = frame.span(x, y);
      if (s.end <= s.begin) continue;
      frame.fragments(x, y, &row[std::size_t(x - x0) * depth]);
      k_begin = std::min(k_begin, s.begin);
      k_end = std::max(k_end, s.end);
    }
    for (int k = k_begin; k < k_end; ++k)
      for (int x = x0; x < x1; ++x) {
        const RenderFrame::Span& s = frame.span(x, y);
        if (k < s.begin || k >= s.end) continue;
        const Eigen::Vector3d& p = row[std::size_t(x - x0) * depth + std::size_t(k - s.begin)];
        if (leaf < 0 || !inside(leaf, p)) {  // the walk entered another leaf
          leaf = octree_->leaf_of(p);
          runs.push_back({rank_[std::size_t(leaf)], std::uint32_t(index.size()), 0});
        }
        ++runs.back().length;
        const Eigen::Vector3d d = p - cells[std::size_t(leaf)].origin;
        index.push_back(frame.field_offset(x, y) + std::size_t(k - s.begin));
        local.push_back({float(d.x()), float(d.y()), float(d.z())});
      }
  }
  // Counting sort of the runs by leaf rank: each leaf's fragments together, leaves front to back;
  // per leaf, its first batch.
  const std::size_t W = std::size_t(width);
  std::vector<std::uint32_t> in_leaf(order_.size(), 0);
  for (const Run& r : runs) in_leaf[std::size_t(r.rank)] += r.length;
  std::vector<std::uint32_t> first_batch(order_.size() + 1, 0);
  for (std::size_t r = 0; r < order_.size(); ++r) first_batch[r + 1] = first_batch[r] + std::uint32_t((in_leaf[r] + W - 1) / W);
  const std::size_t batches = first_batch.back();
  FragmentBatches out;
  out.width = width;
  out.leaf.resize(batches);
  out.lanes.resize(batches);
  out.field_index.resize(batches * W);
  out.xyz.resize(batches * 3 * W);
  // Fragment j of a leaf goes to lane j mod W of the leaf's batch j / W.
  auto put = [&](std::size_t b, std::size_t p, std::size_t i) {
    out.field_index[b * W + p] = index[i];
    float* xyz = &out.xyz[b * 3 * W];
    xyz[p] = local[i][0];
    xyz[W + p] = local[i][1];
    xyz[2 * W + p] = local[i][2];
  };
  std::vector<std::uint32_t> placed(order_.size(), 0);
  for (const Run& r : runs) {
    std::uint32_t& j = placed[std::size_t(r.rank)];
    std::size_t b = first_batch[std::size_t(r.rank)] + j / W, p = j % W;  // (no division per fragment)
    for (std::uint32_t i = r.first; i < r.first + r.length; ++i) {
      put(b, p, i);
      if (++p == W) {
        p = 0;
        ++b;
      }
    }
    j += r.length;
  }
  // Each leaf's batches; the unused lanes of its last batch repeat its last fragment.
  for (std::size_t r = 0; r < order_.size(); ++r) {
    if (in_leaf[r] == 0) continue;
    for (std::size_t b = first_batch[r]; b < first_batch[r + 1]; ++b) {
      out.leaf[b] = order_[r];
      out.lanes[b] = int(std::min<std::size_t>(W, in_leaf[r] - (b - first_batch[r]) * W));
    }
    const std::size_t last = first_batch[r + 1] - 1, used = std::size_t(out.lanes[last]);
    float* xyz = &out.xyz[last * 3 * W];
    for (std::size_t p = used; p < W; ++p) {
      out.field_index[last * W + p] = out.field_index[last * W + used - 1];
      for (std::size_t a = 0; a < 3; ++a) xyz[a * W + p] = xyz[a * W + used - 1];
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
