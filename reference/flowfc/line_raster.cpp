// Thick lines into voxels, both coverage rules, and illuminated lines (line_raster.h; thesis
// §4.4.3). The pipeline, shared by the two rules:
//   1. the segments of all lines, numbered line by line (that number breaks ties);
//   2. for each segment, the voxels of its bounding box (grown by the reach: radius plus the
//      voxel's half diagonal) whose centre lies within reach of it, as (voxel, segment) keys;
//      parallel over blocks of segments, gathered by z slab, each slab sorted and made unique;
//   3. for each voxel, its run of candidate segments: the nearest one (tangent, DOI, line) and
//      the covered fraction by the rule; parallel over blocks of voxels, each writing its own
//      slots, so the result does not depend on the thread count.
#include "reference/flowfc/line_raster.h"

#include "core/error.h"
#include "core/parallel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace fcv::flowfc {
namespace {
namespace line_raster_internal {

struct Segment {
  Eigen::Vector3d a;        // start point
  Eigen::Vector3d d;        // end - start (non-zero)
  double length2 = 0;       // |d|^2
  double inv_length2 = 0;   // 1 / |d|^2
  float doi_a = 1, doi_b = 1;
  std::uint32_t line = 0;
};

// For the point a + (x, y, z): the parameter t in [0, 1] of the segment's nearest point, and the
// squared distance to the point a + t d.
inline double nearest_parameter(double x, double y, double z, const Segment& s) {
  const double t = (x * s.d[0] + y * s.d[1] + z * s.d[2]) * s.inv_length2;
  return 0.5 * (std::abs(t) - std::abs(t - 1) + 1);  // t clamped to [0, 1] without a branch: the sample loop vectorizes
}
inline double distance2_at(double x, double y, double z, double t, const Segment& s) {
  const double ex = x - t * s.d[0], ey = y - t * s.d[1], ez = z - t * s.d[2];
  return ex * ex + ey * ey + ez * ez;
}
// The squared distance from p to the segment, and the parameter t of its nearest point.
inline double distance2(const Eigen::Vector3d& p, const Segment& s, double& t) {
  const double x = p[0] - s.a[0], y = p[1] - s.a[1], z = p[2] - s.a[2];
  t = nearest_parameter(x, y, z, s);
  return distance2_at(x, y, z, t, s);
}

std::vector<Segment> segments_of(const std::vector<Polyline>& lines) {
  std::vector<Segment> segments;
  for (std::size_t l = 0; l < lines.size(); ++l) {
    const auto& points = lines[l].points;
    const std::string where = "rasterize_lines: lines[" + std::to_string(l) + "]";
    const std::vector<double>* doi = nullptr;
    if (auto it = lines[l].attributes.find("doi"); it != lines[l].attributes.end()) {
      doi = &it->second;
      if (doi->size() != points.size())
        fail_input(where + ".doi", "expected one value per point (" + std::to_string(points.size()) + "), got " +
                                       std::to_string(doi->size()));
    }
    for (std::size_t i = 0; i < points.size(); ++i)
      if (!std::isfinite(points[i][0]) || !std::isfinite(points[i][1]) || !std::isfinite(points[i][2]))
        fail_input(where + ".points[" + std::to_string(i) + "]", "expected finite coordinates");
    for (std::size_t i = 0; i + 1 < points.size(); ++i) {
      Segment s;
      s.a = Eigen::Vector3d(points[i][0], points[i][1], points[i][2]);
      s.d = Eigen::Vector3d(points[i + 1][0], points[i + 1][1], points[i + 1][2]) - s.a;
      s.length2 = s.d.squaredNorm();
      if (!(s.length2 > 0)) continue;  // a zero-length segment: its ball is its neighbours' cap
      s.inv_length2 = 1 / s.length2;
      if (doi) s.doi_a = float((*doi)[i]), s.doi_b = float((*doi)[i + 1]);
      s.line = std::uint32_t(l);
      segments.push_back(s);
    }
  }
  if (segments.size() > std::numeric_limits<std::uint32_t>::max()) fail_input("rasterize_lines: lines", "more than 2^32 segments");
  return segments;
}

// The part [t0, t1] of the segment within the box [lo, hi] (Liang-Barsky slab clipping); false
// when it misses the box.
bool clip_to_box(const Segment& s, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double& t0, double& t1) {
  t0 = 0, t1 = 1;
  for (int a = 0; a < 3; ++a) {
    if (s.d[a] == 0) {
      if (s.a[a] < lo[a] || s.a[a] > hi[a]) return false;
      continue;
    }
    double u0 = (lo[a] - s.a[a]) / s.d[a], u1 = (hi[a] - s.a[a]) / s.d[a];
    if (u0 > u1) std::swap(u0, u1);
    t0 = std::max(t0, u0), t1 = std::min(t1, u1);
  }
  return t0 <= t1;
}

// Step 2: the sorted unique keys voxel << 32 | segment of the voxels whose centre is within
// `reach` of the segment. Each segment is first clipped to the box of the voxel centres grown by
// the reach (so lines outside the grid cost nothing), then walked in pieces of at most two
// voxels, so that a long diagonal segment visits a band of voxels rather than its bounding box.
std::vector<std::uint64_t> candidate_pairs(const std::vector<Segment>& segments, const VoxelGrid& g, double reach,
                                           int threads) {
  constexpr std::size_t kBlock = 512;
  const std::size_t blocks = (segments.size() + kBlock - 1) / kBlock;
  std::vector<std::vector<std::uint64_t>> per_block(blocks);
  const double piece = 2 * std::min({g.spacing[0], g.spacing[1], g.spacing[2]});
  const double reach2 = reach * reach;
  Eigen::Vector3d box_lo, box_hi;
  for (int a = 0; a < 3; ++a)
    box_lo[a] = g.origin[a] - reach, box_hi[a] = g.origin[a] + (g.dims[a] - 1) * g.spacing[a] + reach;
  parallel_for(0, blocks, threads, [&](std::size_t b) {
    auto& out = per_block[b];
    for (std::size_t id = b * kBlock; id < std::min(segments.size(), (b + 1) * kBlock); ++id) {
      const Segment& s = segments[id];
      double t0, t1;
      if (!clip_to_box(s, box_lo, box_hi, t0, t1)) continue;
      const int pieces = std::max(1, int(std::ceil((t1 - t0) * std::sqrt(s.length2) / piece)));
      for (int p = 0; p < pieces; ++p) {
        const Eigen::Vector3d p0 = s.a + (t0 + (t1 - t0) * p / pieces) * s.d, p1 = s.a + (t0 + (t1 - t0) * (p + 1) / pieces) * s.d;
        std::array<int, 3> lo{}, hi{};
        for (int a = 0; a < 3; ++a) {  // clamped before the conversion: the clip leaves rounding slack
          const double l = (std::min(p0[a], p1[a]) - reach - g.origin[a]) / g.spacing[a];
          const double h = (std::max(p0[a], p1[a]) + reach - g.origin[a]) / g.spacing[a];
          lo[a] = int(std::ceil(std::clamp(l, 0.0, double(g.dims[a]))));
          hi[a] = int(std::floor(std::clamp(h, -1.0, double(g.dims[a] - 1))));
        }
        for (int k = lo[2]; k <= hi[2]; ++k)
          for (int j = lo[1]; j <= hi[1]; ++j)
            for (int i = lo[0]; i <= hi[0]; ++i) {
              const auto c = g.centre(i, j, k);
              double t;
              if (distance2(Eigen::Vector3d(c[0], c[1], c[2]), s, t) <= reach2)
                out.push_back(std::uint64_t(g.index(i, j, k)) << 32 | std::uint64_t(id));
            }
      }
    }
  });
  // Gathered by z slab (the key's leading digit: voxel indices run slab by slab), then each
  // slab sorted and made unique on its own. The keys are a set, so the result is the one sorted
  // sequence whatever the thread count.
  const std::size_t slabs = std::size_t(g.dims[2]), slab_voxels = std::size_t(g.dims[0]) * std::size_t(g.dims[1]);
  std::vector<std::size_t> slab_begin(slabs + 1, 0);
  for (const auto& v : per_block)
    for (std::uint64_t key : v) ++slab_begin[std::size_t(key >> 32) / slab_voxels + 1];
  for (std::size_t z = 0; z < slabs; ++z) slab_begin[z + 1] += slab_begin[z];
  std::vector<std::uint64_t> keys(slab_begin[slabs]);
  {
    std::vector<std::size_t> next(slab_begin.begin(), slab_begin.end() - 1);
    for (auto& v : per_block) {
      for (std::uint64_t key : v) keys[next[std::size_t(key >> 32) / slab_voxels]++] = key;
      std::vector<std::uint64_t>().swap(v);
    }
  }
  std::vector<std::size_t> slab_end(slabs);
  parallel_for(0, slabs, threads, [&](std::size_t z) {
    const auto first = keys.begin() + std::ptrdiff_t(slab_begin[z]), last = keys.begin() + std::ptrdiff_t(slab_begin[z + 1]);
    std::sort(first, last);
    slab_end[z] = slab_begin[z] + std::size_t(std::unique(first, last) - first);
  });
  std::size_t kept = 0;
  for (std::size_t z = 0; z < slabs; ++z)
    for (std::size_t n = slab_begin[z]; n < slab_end[z]; ++n) keys[kept++] = keys[n];
  keys.resize(kept);
  return keys;
}

// Subvoxels4: the fraction of the 4x4x4 sub-voxel centres within `radius` of a candidate.
// `offsets` are the 64 samples' offsets from the voxel centre ((m + 1/2)/4 - 1/2 voxels per axis,
// x fastest). `nearest` is the distance of the voxel centre to the nearest candidate; a voxel all
// of whose samples that decides (they lie within `sample_reach` of the centre) skips them.
// Otherwise the candidates that reach a sample, nearest first, each mark the samples they cover,
// until all are covered.
struct SampleOffsets {
  alignas(64) double x[64], y[64], z[64];
};
double subvoxel_fraction(const Eigen::Vector3d& centre, const SampleOffsets& offsets, const std::vector<const Segment*>& candidates,
                         double nearest, double radius, double sample_reach, std::vector<std::pair<double, const Segment*>>& order) {
  if (nearest + sample_reach <= radius) return 1.0;
  if (nearest - sample_reach > radius) return 0.0;
  order.clear();
  for (const Segment* s : candidates) {
    double t;
    const double d = std::sqrt(distance2(centre, *s, t));
    if (d - sample_reach <= radius) order.emplace_back(d, s);
  }
  std::sort(order.begin(), order.end());  // only the order of the work: the mask is a union
  const double r2 = radius * radius;
  alignas(64) std::uint8_t covered[64] = {};
  int count = 0;
  for (const auto& candidate : order) {
    const Segment s = *candidate.second;  // a local copy: the byte stores below cannot alias it
    const double bx = centre[0] - s.a[0], by = centre[1] - s.a[1], bz = centre[2] - s.a[2];
    for (int m = 0; m < 64; ++m) {
      const double x = bx + offsets.x[m], y = by + offsets.y[m], z = bz + offsets.z[m];
      covered[m] |= std::uint8_t(distance2_at(x, y, z, nearest_parameter(x, y, z, s), s) <= r2);
    }
    count = 0;
    for (int m = 0; m < 64; ++m) count += covered[m];
    if (count == 64) break;
  }
  return count / 64.0;
}

// Exact: the covered fraction of the box centre +- half. The distance to the lines is
// 1-Lipschitz, so a box whose centre is within radius - |half| of a line is inside, one farther
// than radius + |half| from all is outside; other boxes split into 8, down to kExactDepth
// levels (cells of 1/16 voxel), where the covered part is that of the tangent plane of the
// nearest capsule: the box below the plane n.x = radius - d, taken linearly in the offset,
// 1/2 - (d - radius) / (2 sum_a |n_a| half_a) clamped to [0, 1] (exact for a plane normal to an
// axis). scratch[depth] holds the candidates of this box's parent.
constexpr int kExactDepth = 4;
double exact_fraction(const Eigen::Vector3d& centre, const Eigen::Vector3d& half, int depth, double radius,
                      std::vector<std::vector<const Segment*>>& scratch) {
  const double rho = half.norm();
  const auto& candidates = scratch[std::size_t(depth)];
  auto& kept = scratch[std::size_t(depth) + 1];
  kept.clear();
  double nearest2 = std::numeric_limits<double>::infinity();
  Eigen::Vector3d nearest_point = centre;
  for (const Segment* s : candidates) {
    double t;
    const double d2 = distance2(centre, *s, t);
    if (d2 < nearest2) nearest2 = d2, nearest_point = s->a + t * s->d;
    if (d2 <= (radius + rho) * (radius + rho)) kept.push_back(s);
  }
  const double nearest = std::sqrt(nearest2);
  if (nearest + rho <= radius) return 1.0;
  if (nearest - rho > radius) return 0.0;
  if (depth == kExactDepth) {
    const Eigen::Vector3d n = nearest > 0 ? Eigen::Vector3d((centre - nearest_point) / nearest) : Eigen::Vector3d::UnitX();
    const double extent = std::abs(n[0]) * half[0] + std::abs(n[1]) * half[1] + std::abs(n[2]) * half[2];
    return std::clamp(0.5 - (nearest - radius) / (2 * extent), 0.0, 1.0);
  }
  const Eigen::Vector3d q = 0.5 * half;
  double sum = 0;
  for (int c = 0; c < 8; ++c)
    sum += exact_fraction(centre + Eigen::Vector3d(c & 1 ? q[0] : -q[0], c & 2 ? q[1] : -q[1], c & 4 ? q[2] : -q[2]), q,
                          depth + 1, radius, scratch);
  return sum / 8;
}

}  // namespace line_raster_internal
}  // namespace

LineVoxels rasterize_lines(const std::vector<Polyline>& lines, const VoxelGrid& geometry, double width_voxels,
                           CoverageRule rule, int threads) {
  using namespace line_raster_internal;
  if (!(width_voxels > 0) || !std::isfinite(width_voxels))
    fail_input("rasterize_lines: width", "expected a number > 0, got " + std::to_string(width_voxels));
  const VoxelGrid& g = geometry;
  if (g.voxels() > std::numeric_limits<std::uint32_t>::max()) fail_input("rasterize_lines: geometry", "more than 2^32 voxels");
  LineVoxels out;
  if (g.voxels() == 0) return out;

  const std::vector<Segment> segments = segments_of(lines);
  const double radius = 0.5 * width_voxels * g.spacing[0];
  const Eigen::Vector3d half(0.5 * g.spacing[0], 0.5 * g.spacing[1], 0.5 * g.spacing[2]);
  const double reach = radius + half.norm();
  const double sample_reach = 0.75 * half.norm();  // the corner sub-voxel centre: 3/8 of the diagonal
  const std::vector<std::uint64_t> keys = candidate_pairs(segments, g, reach, threads);
  SampleOffsets offsets;
  for (int m = 0; m < 64; ++m) {
    offsets.x[m] = ((m & 3) + 0.5 - 2) / 4 * g.spacing[0];
    offsets.y[m] = ((m >> 2 & 3) + 0.5 - 2) / 4 * g.spacing[1];
    offsets.z[m] = ((m >> 4) + 0.5 - 2) / 4 * g.spacing[2];
  }

  std::vector<std::size_t> run_begin;
  for (std::size_t i = 0; i < keys.size(); ++i)
    if (i == 0 || (keys[i] >> 32) != (keys[i - 1] >> 32)) run_begin.push_back(i);
  const std::size_t runs = run_begin.size();
  run_begin.push_back(keys.size());
  out.voxel.resize(runs);
  out.coverage.resize(runs);
  out.tangent.resize(runs);
  out.doi.resize(runs);
  out.line.resize(runs);

  constexpr std::size_t kBlock = 256;
  parallel_for(0, (runs + kBlock - 1) / kBlock, threads, [&](std::size_t b) {
    std::vector<std::vector<const Segment*>> scratch(kExactDepth + 2);
    std::vector<std::pair<double, const Segment*>> order;
    for (std::size_t r = b * kBlock; r < std::min(runs, (b + 1) * kBlock); ++r) {
      const auto voxel = std::uint32_t(keys[run_begin[r]] >> 32);
      const int i = int(voxel % std::uint32_t(g.dims[0]));
      const int j = int(voxel / std::uint32_t(g.dims[0]) % std::uint32_t(g.dims[1]));
      const int k = int(voxel / std::uint32_t(g.dims[0]) / std::uint32_t(g.dims[1]));
      const auto c = g.centre(i, j, k);
      const Eigen::Vector3d centre(c[0], c[1], c[2]);
      auto& candidates = scratch[0];
      candidates.clear();
      double nearest2 = std::numeric_limits<double>::infinity(), nearest_t = 0;
      const Segment* nearest = nullptr;
      for (std::size_t p = run_begin[r]; p < run_begin[r + 1]; ++p) {
        const Segment& s = segments[std::size_t(keys[p] & 0xffffffffu)];
        candidates.push_back(&s);
        double t;
        const double d2 = distance2(centre, s, t);
        if (d2 < nearest2) nearest2 = d2, nearest_t = t, nearest = &s;  // ascending ids: ties keep the lower
      }
      out.voxel[r] = voxel;
      out.coverage[r] = float(rule == CoverageRule::Exact
                                  ? exact_fraction(centre, half, 0, radius, scratch)
                                  : subvoxel_fraction(centre, offsets, candidates, std::sqrt(nearest2), radius, sample_reach, order));
      out.tangent[r] = (nearest->d / std::sqrt(nearest->length2)).cast<float>();
      out.doi[r] = float(nearest->doi_a + nearest_t * (double(nearest->doi_b) - nearest->doi_a));
      out.line[r] = nearest->line;
    }
  });

  std::size_t kept = 0;
  for (std::size_t r = 0; r < runs; ++r)
    if (out.coverage[r] > 0) {
      out.voxel[kept] = out.voxel[r];
      out.coverage[kept] = out.coverage[r];
      out.tangent[kept] = out.tangent[r];
      out.doi[kept] = out.doi[r];
      out.line[kept] = out.line[r];
      ++kept;
    }
  out.voxel.resize(kept);
  out.coverage.resize(kept);
  out.tangent.resize(kept);
  out.doi.resize(kept);
  out.line.resize(kept);
  return out;
}

Eigen::Vector3d illuminated_line_colour(const Eigen::Vector3d& colour, const Eigen::Vector3d& tangent,
                                        const Eigen::Vector3d& light_dir, const Eigen::Vector3d& view_dir,
                                        const PhongMaterial& material) {
  const double lt = std::clamp(light_dir.dot(tangent), -1.0, 1.0);
  const double vt = std::clamp(view_dir.dot(tangent), -1.0, 1.0);
  const double ln = std::sqrt(1 - lt * lt);                    // max L.N over the normal plane
  const double vr = ln * std::sqrt(1 - vt * vt) - lt * vt;     // max V.R over it
  const double highlight = material.specular * std::pow(std::max(0.0, vr), material.shininess);
  return colour * (material.ambient + material.diffuse * ln) + Eigen::Vector3d::Constant(highlight);
}

}  // namespace fcv::flowfc
