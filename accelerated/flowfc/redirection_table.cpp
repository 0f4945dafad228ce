// The redirection table (redirection_table.h; thesis §4.3, TECHNIQUES.md §3): tetrahedra bucketed
// by z slabs, each slab rasterized by one thread, per voxel (tet_contains on every centre of the
// padded bounding box) or per span (each voxel row's barycentric interval; tet_contains only on
// the interval's ends); the smallest cell ID per voxel.
#include "accelerated/flowfc/redirection_table.h"

#include "core/parallel.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace fcv::flowfc {

namespace rt_detail {

// Voxel index ranges (inclusive) of a tetrahedron's padded bounding box; empty when lo > hi.
struct VoxelBox {
  std::array<int, 3> lo{0, 0, 0}, hi{-1, -1, -1};
  bool empty() const { return lo[0] > hi[0] || lo[1] > hi[1] || lo[2] > hi[2]; }
};

// The indices of the voxel centres origin + i spacing within [a, b], clamped to [0, n).
inline void centres_within(double a, double b, double origin, double spacing, int n, int& lo, int& hi) {
  const double first = std::ceil((a - origin) / spacing), last = std::floor((b - origin) / spacing);
  lo = int(std::clamp(first, 0.0, double(n)));          // clamped in double: no overflow on far boxes
  hi = int(std::clamp(last, -1.0, double(n - 1)));
}

// A tetrahedron's bounding box and its padding (kBoxPadding times its largest extent).
struct TetBounds {
  Eigen::Vector3d lo, hi;
  double pad = 0;
};
TetBounds tet_bounds(const CellTet& t) {
  TetBounds b{t.corners[0], t.corners[0], 0};
  for (std::size_t c = 1; c < 4; ++c) b.lo = b.lo.cwiseMin(t.corners[c]), b.hi = b.hi.cwiseMax(t.corners[c]);
  b.pad = kBoxPadding * (b.hi - b.lo).maxCoeff();
  return b;
}

VoxelBox voxel_box(const CellTet& t, const RedirectionTable& g) {
  const TetBounds tb = tet_bounds(t);
  VoxelBox b;
  if (!tb.lo.allFinite() || !tb.hi.allFinite()) return b;
  for (std::size_t a = 0; a < 3; ++a)
    centres_within(tb.lo[Eigen::Index(a)] - tb.pad, tb.hi[Eigen::Index(a)] + tb.pad, g.origin[a], g.spacing[a], g.dims[a], b.lo[a], b.hi[a]);
  return b;
}

// Keeps the smallest cell ID: kOutsideCell (-1) is the largest value as unsigned, so the empty
// table starts at it and any cell replaces it (branch-free: the span interiors vectorize).
inline void keep_smallest(std::int32_t& slot, std::int32_t cell) {
  slot = std::int32_t(std::min(std::uint32_t(slot), std::uint32_t(cell)));
}

inline Eigen::Vector3d voxel_centre(const RedirectionTable& g, int i, int j, int k) {
  return {g.origin[0] + i * g.spacing[0], g.origin[1] + j * g.spacing[1], g.origin[2] + k * g.spacing[2]};
}

inline std::size_t voxel_index(const RedirectionTable& g, int i, int j, int k) {
  return (std::size_t(k) * std::size_t(g.dims[1]) + std::size_t(j)) * std::size_t(g.dims[0]) + std::size_t(i);
}

inline bool centre_in_tet(const CellTet& t, const RedirectionTable& g, int i, int j, int k) {
  return tet_contains(t.corners, voxel_centre(g, i, j, k));
}

// Every centre of the box's rows j in [b.lo[1], b.hi[1]], layers k in [k0, k1] tested.
void raster_per_voxel(const CellTet& t, const VoxelBox& b, int k0, int k1, RedirectionTable& g, RasterCounters& n) {
  for (int k = k0; k <= k1; ++k)
    for (int j = b.lo[1]; j <= b.hi[1]; ++j) {
      std::int32_t* row = g.cells.data() + voxel_index(g, 0, j, k);
      for (int i = b.lo[0]; i <= b.hi[0]; ++i)
        if (centre_in_tet(t, g, i, j, k)) keep_smallest(row[i], t.cell);
      n.voxel_tests += std::size_t(b.hi[0] - b.lo[0] + 1);
    }
}

// The barycentric coordinates of a tetrahedron as affine maps of the voxel index:
//   lambda_m(i, j, k) = alpha[m] i + beta_j[m] j + beta_k[m] k + beta_0[m],
// lambda_1..3 = the rows of the inverse edge matrix [c1 - c0, c2 - c0, c3 - c0] applied to
// centre(i, j, k) - c0, lambda_0 = 1 - lambda_1 - lambda_2 - lambda_3 (tet_barycentric's maths,
// rearranged; the two differ by rounding only, far below kSpanMargin).
struct AffineBarycentric {
  std::array<double, 4> alpha{}, beta_j{}, beta_k{}, beta_0{};
  std::array<double, 4> inverse_alpha{};  // 1 / alpha (0 where alpha is 0)
  bool usable = false;                    // quality >= kSpanMinQuality
};

AffineBarycentric affine_barycentric(const CellTet& t, const RedirectionTable& g) {
  AffineBarycentric a;
  Eigen::Matrix3d edges;
  for (int c = 0; c < 3; ++c) edges.col(c) = t.corners[std::size_t(c + 1)] - t.corners[0];
  double longest = 0;
  for (std::size_t p = 0; p < 4; ++p)
    for (std::size_t q = p + 1; q < 4; ++q) longest = std::max(longest, (t.corners[p] - t.corners[q]).norm());
  const double det = edges.determinant();
  const double quality = longest > 0 ? std::abs(det) / (longest * longest * longest) : 0.0;
  if (!(quality >= kSpanMinQuality)) return a;  // NaN too
  const Eigen::Matrix3d inverse = edges.inverse();
  if (!inverse.allFinite()) return a;
  const Eigen::Vector3d start = inverse * (voxel_centre(g, 0, 0, 0) - t.corners[0]);
  const Eigen::Vector3d d_i = inverse.col(0) * g.spacing[0], d_j = inverse.col(1) * g.spacing[1], d_k = inverse.col(2) * g.spacing[2];
  for (std::size_t m = 1; m < 4; ++m) {
    const Eigen::Index r = Eigen::Index(m - 1);
    a.alpha[m] = d_i[r], a.beta_j[m] = d_j[r], a.beta_k[m] = d_k[r], a.beta_0[m] = start[r];
  }
  a.alpha[0] = -d_i.sum(), a.beta_j[0] = -d_j.sum(), a.beta_k[0] = -d_k.sum(), a.beta_0[0] = 1.0 - start.sum();
  for (std::size_t m = 0; m < 4; ++m) a.inverse_alpha[m] = a.alpha[m] != 0 ? 1.0 / a.alpha[m] : 0.0;
  a.usable = true;
  return a;
}

// The rows j of layer z (a world coordinate) that may cross the tetrahedron: the y-range of its
// cross-section (the points where its 6 edges meet the plane), padded as the bounding box is.
void rows_of_layer(const CellTet& t, double z, double pad, const RedirectionTable& g, const VoxelBox& b, int& j_lo, int& j_hi) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t p = 0; p < 4; ++p) {
    const Eigen::Vector3d& cp = t.corners[p];
    if (std::abs(cp.z() - z) <= pad) lo = std::min(lo, cp.y()), hi = std::max(hi, cp.y());
    for (std::size_t q = p + 1; q < 4; ++q) {
      const Eigen::Vector3d& cq = t.corners[q];
      if ((cp.z() - z) * (cq.z() - z) < 0) {
        const double y = cp.y() + (z - cp.z()) / (cq.z() - cp.z()) * (cq.y() - cp.y());
        lo = std::min(lo, y), hi = std::max(hi, y);
      }
    }
  }
  centres_within(lo - pad, hi + pad, g.origin[1], g.spacing[1], g.dims[1], j_lo, j_hi);
  j_lo = std::max(j_lo, b.lo[1]), j_hi = std::min(j_hi, b.hi[1]);
}

void raster_spans(const CellTet& t, const AffineBarycentric& a, const VoxelBox& b, int k0, int k1, RedirectionTable& g, RasterCounters& n) {
  const double pad = tet_bounds(t).pad;
  for (int k = k0; k <= k1; ++k) {
    int j_lo = 0, j_hi = -1;
    rows_of_layer(t, g.origin[2] + k * g.spacing[2], pad, g, b, j_lo, j_hi);
    std::array<double, 4> layer{};  // lambda_m at (0, 0, k)
    for (std::size_t m = 0; m < 4; ++m) layer[m] = a.beta_0[m] + k * a.beta_k[m];
    for (int j = j_lo; j <= j_hi; ++j) {
      ++n.rows;
      // Along the row lambda_m = alpha_m (i - root_m): the bound lambda_m >= threshold is
      // i >= root_m + threshold / alpha_m for alpha_m > 0, i <= ... for alpha_m < 0.
      // Outer interval: where the centre may be inside (threshold -margin); inner: surely inside.
      double out_lo = b.lo[0], out_hi = b.hi[0], in_lo = b.lo[0], in_hi = b.hi[0];
      for (std::size_t m = 0; m < 4; ++m) {
        const double beta = layer[m] + j * a.beta_j[m];
        const double root = -beta * a.inverse_alpha[m], widen = kSpanMargin * a.inverse_alpha[m];
        if (a.alpha[m] > 0) {
          out_lo = std::max(out_lo, root - widen);
          in_lo = std::max(in_lo, root + widen);
        } else if (a.alpha[m] < 0) {
          out_hi = std::min(out_hi, root - widen);
          in_hi = std::min(in_hi, root + widen);
        } else if (beta < kSpanMargin) {
          in_hi = -std::numeric_limits<double>::infinity();
          if (beta < -kSpanMargin) out_hi = in_hi;
        }
      }
      if (!(out_lo <= out_hi)) continue;
      const int first = int(std::ceil(out_lo)), last = int(std::floor(out_hi));
      // (clamped in double to [first - 1, last + 1] first: the bounds may be far off or infinite)
      int inner_first = int(std::ceil(std::clamp(in_lo, double(first), double(last) + 1)));
      int inner_last = int(std::floor(std::clamp(in_hi, double(first) - 1, double(last))));
      if (!(in_lo <= in_hi) || inner_first > inner_last) inner_first = last + 1, inner_last = last;  // no interior: test all
      std::int32_t* row = g.cells.data() + voxel_index(g, 0, j, k);
      for (int i = first; i < inner_first; ++i)
        if (centre_in_tet(t, g, i, j, k)) keep_smallest(row[i], t.cell);
      for (int i = inner_first; i <= inner_last; ++i) keep_smallest(row[i], t.cell);
      for (int i = inner_last + 1; i <= last; ++i)
        if (centre_in_tet(t, g, i, j, k)) keep_smallest(row[i], t.cell);
      n.voxel_tests += std::size_t(std::max(0, inner_first - first) + std::max(0, last - inner_last));
      n.voxels_untested += std::size_t(inner_last - inner_first + 1);
    }
  }
}

}  // namespace rt_detail

std::vector<CellTet> decompose_for_table(const Mesh& mesh, const std::string& where, int threads) {
  const std::size_t cells = mesh.cell_count();
  const bool only_tetrahedra = !mesh.is_structured() && std::all_of(mesh.cell_types.begin(), mesh.cell_types.end(), [](CellType t) {
    return t == CellType::Tetra;
  });
  if (!only_tetrahedra) return decompose_into_tets(mesh, where);
  // A tetrahedron is itself (decompose_into_tets's rule), skipped when it repeats a point.
  constexpr std::size_t kCellBlock = 1 << 14;
  const std::size_t blocks = (cells + kCellBlock - 1) / kCellBlock;
  std::vector<CellTet> tets(cells);
  std::vector<std::uint8_t> keep(cells), block_bad(blocks, 0);
  const auto points = std::int64_t(mesh.points.size());
  parallel_for(0, blocks, threads, [&](std::size_t b) {
    for (std::size_t c = b * kCellBlock; c < std::min(cells, (b + 1) * kCellBlock); ++c) {
      if (mesh.cell_offsets[c + 1] - mesh.cell_offsets[c] != 4) {
        block_bad[b] = 1;
        return;
      }
      const std::int64_t* ids = mesh.connectivity.data() + mesh.cell_offsets[c];
      bool repeated = false;
      for (std::size_t v = 0; v < 4; ++v) {
        if (ids[v] < 0 || ids[v] >= points) {
          block_bad[b] = 1;
          return;
        }
        tets[c].corners[v] = mesh.points[std::size_t(ids[v])];
        for (std::size_t w = 0; w < v; ++w) repeated = repeated || ids[w] == ids[v];
      }
      tets[c].cell = std::int32_t(c);
      keep[c] = !repeated;
    }
  });
  // A bad index: decompose_into_tets names the cell and the index in its InputError.
  if (std::find(block_bad.begin(), block_bad.end(), 1) != block_bad.end()) return decompose_into_tets(mesh, where);
  if (std::find(keep.begin(), keep.end(), 0) != keep.end()) {
    std::size_t kept = 0;
    for (std::size_t c = 0; c < cells; ++c)
      if (keep[c]) tets[kept++] = tets[c];
    tets.resize(kept);
  }
  return tets;
}

RedirectionTable::RedirectionTable(const Mesh& mesh, const VoxelGrid& geometry, int threads, const std::string& where, TetRaster method)
    : RedirectionTable(decompose_for_table(mesh, where, threads), geometry, threads, method) {}

RedirectionTable::RedirectionTable(const std::vector<CellTet>& tets, const VoxelGrid& geometry, int threads, TetRaster method)
    : dims(geometry.dims), origin(geometry.origin), spacing(geometry.spacing) {
  using namespace rt_detail;
  cells.assign(geometry.voxels(), kOutsideCell);
  if (cells.empty()) return;
  // Boxes (in parallel, one per tetrahedron), then the tetrahedra of each slab in input order.
  std::vector<VoxelBox> boxes(tets.size());
  constexpr std::size_t kBoxChunk = 1 << 14;
  parallel_for(0, (tets.size() + kBoxChunk - 1) / kBoxChunk, threads, [&](std::size_t c) {
    for (std::size_t t = c * kBoxChunk; t < std::min(tets.size(), (c + 1) * kBoxChunk); ++t) boxes[t] = voxel_box(tets[t], *this);
  });
  const std::size_t slabs = (std::size_t(dims[2]) + kSlabLayers - 1) / kSlabLayers;
  std::vector<std::size_t> start(slabs + 1, 0);
  for (const VoxelBox& b : boxes)
    if (!b.empty())
      for (int s = b.lo[2] / kSlabLayers; s <= b.hi[2] / kSlabLayers; ++s) ++start[std::size_t(s) + 1];
  for (std::size_t s = 0; s < slabs; ++s) start[s + 1] += start[s];
  std::vector<std::uint32_t> members(start[slabs]);
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t t = 0; t < tets.size(); ++t)
      if (!boxes[t].empty())
        for (int s = boxes[t].lo[2] / kSlabLayers; s <= boxes[t].hi[2] / kSlabLayers; ++s) members[fill[std::size_t(s)]++] = std::uint32_t(t);
  }
  // Span coefficients per tetrahedron are computed where the tetrahedron is first met in a slab
  // (a tetrahedron spans few slabs: recomputing them there costs less than storing them).
  std::vector<RasterCounters> per_slab(slabs);
  parallel_for(0, slabs, threads, [&](std::size_t s) {
    const int slab_k0 = int(s) * kSlabLayers, slab_k1 = std::min(dims[2], int(s + 1) * kSlabLayers) - 1;
    RasterCounters& n = per_slab[s];
    for (std::size_t m = start[s]; m < start[s + 1]; ++m) {
      const CellTet& t = tets[members[m]];
      const VoxelBox& b = boxes[members[m]];
      const int k0 = std::max(b.lo[2], slab_k0), k1 = std::min(b.hi[2], slab_k1);
      if (method == TetRaster::Span) {
        const AffineBarycentric a = affine_barycentric(t, *this);
        if (a.usable) {
          raster_spans(t, a, b, k0, k1, *this, n);
          continue;
        }
        if (k0 == b.lo[2]) ++n.fallback_tets;  // counted in the first slab it overlaps
      }
      raster_per_voxel(t, b, k0, k1, *this, n);
    }
  });
  for (const RasterCounters& n : per_slab) {
    counters.voxel_tests += n.voxel_tests;
    counters.voxels_untested += n.voxels_untested;
    counters.rows += n.rows;
    counters.fallback_tets += n.fallback_tets;
  }
  counters.tets = tets.size();
}

std::int32_t RedirectionTable::cell_at(const Eigen::Vector3d& p) const {
  std::array<int, 3> ijk{};
  for (std::size_t a = 0; a < 3; ++a) {
    const double x = std::round((p[Eigen::Index(a)] - origin[a]) / spacing[a]);
    if (!(x >= 0 && x < double(dims[a]))) return kOutsideCell;  // NaN too
    ijk[a] = int(x);
  }
  return cells[rt_detail::voxel_index(*this, ijk[0], ijk[1], ijk[2])];
}

}  // namespace fcv::flowfc
