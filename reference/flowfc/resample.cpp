// Resampling a mesh to voxels (resample.h; thesis §4.3, TECHNIQUES.md §3): the grid over a
// mesh, the exact reference locator (binned cell boxes, cell_contains on every candidate), and
// the lookup of attributes and DOI through each voxel's cell, shared by every variant.
#include "reference/flowfc/resample.h"

#include "core/error.h"
#include "core/parallel.h"
#include "reference/flowfc/flow_cells.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace fcv::flowfc {

namespace resample_detail {

// The cell IDs and tie flags of the grid may take at most this share of the machine's memory.
constexpr double kMaxMemoryShare = 0.5;
// Bins per axis of the reference locator, at most.
constexpr int kMaxBinsPerAxis = 512;
constexpr std::size_t kVoxelBlock = 1 << 15;

double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? double(pages) * double(page) : 8.0 * (1ull << 30);
}

std::string gib(double bytes) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f GiB", bytes / double(1ull << 30));
  return buf;
}

}  // namespace resample_detail

using namespace resample_detail;

VoxelGrid grid_over(const Mesh& mesh, int longest_side, const std::string& where) {
  if (longest_side < 1 || longest_side > kMaxLongestSide)
    fail_input(where, "grid: expected voxels along the longest side in [1, " + std::to_string(kMaxLongestSide) + "], got " +
                          std::to_string(longest_side));
  if (mesh.points.empty()) fail_input(where, "grid: the mesh has no points");
  const auto b = mesh.bounds();
  const Eigen::Vector3d extent = b[1] - b[0];
  const double longest = extent.maxCoeff();
  if (!(longest > 0)) fail_input(where, "grid: the mesh has zero extent");
  const double s = longest / longest_side;
  VoxelGrid g;
  for (int a = 0; a < 3; ++a) {
    g.dims[std::size_t(a)] = std::max(1, int(std::lround(extent[a] / s)));
    g.spacing[std::size_t(a)] = s;
    g.origin[std::size_t(a)] = b[0][a] + 0.5 * s - (g.dims[std::size_t(a)] * s - extent[a]) / 2;
  }
  // The cell IDs and the reference's tie flags (the least any variant holds).
  const double needed = double(g.voxels()) * double(sizeof(std::int32_t) + sizeof(std::uint8_t));
  const double allowed = kMaxMemoryShare * physical_memory_bytes();
  if (needed > allowed)
    fail_input(where, "grid: " + std::to_string(g.dims[0]) + "x" + std::to_string(g.dims[1]) + "x" + std::to_string(g.dims[2]) +
                          " voxels need " + gib(needed) + " for cell IDs and tie flags, more than half this machine's memory (" +
                          gib(allowed) + ")");
  return g;
}

ReferenceLocator::ReferenceLocator(const Mesh& mesh, const std::string& where) : mesh_(&mesh) {
  const std::size_t cells = mesh.cell_count();
  const std::size_t points = mesh.points.size();
  box_lo_.assign(cells, Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()));
  box_hi_.assign(cells, Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity()));
  std::vector<std::uint8_t> usable(cells, 0);
  parallel_for(0, cells, 0, [&](std::size_t c) {
    if (!is_volume_cell(cell_type(mesh, c)) || has_repeated_points(mesh, c)) return;
    for (const auto& p : cell_points(mesh, c)) {
      box_lo_[c] = box_lo_[c].cwiseMin(p);
      box_hi_[c] = box_hi_[c].cwiseMax(p);
    }
    // Padded by the containment tolerance (relative to the cell's size), so that points on the
    // boundary are candidates.
    const Eigen::Vector3d pad = Eigen::Vector3d::Constant(kContainmentTolerance * (box_hi_[c] - box_lo_[c]).maxCoeff() * 4);
    box_lo_[c] -= pad;
    box_hi_[c] += pad;
    usable[c] = 1;
  });
  // Index range checked once (cell_points reads the points).
  if (!mesh.is_structured())
    for (std::int64_t id : mesh.connectivity)
      if (id < 0 || std::size_t(id) >= points)
        fail_input(where, "point index " + std::to_string(id) + " is outside [0, " + std::to_string(points) + ")");
  const auto b = mesh.bounds();
  lo_ = b[0];
  const Eigen::Vector3d extent = (b[1] - b[0]).cwiseMax(Eigen::Vector3d::Constant(1e-300));
  // About one cell per bin: cubic bins of side (volume / cells)^(1/3).
  const double side = std::cbrt(extent.prod() / double(std::max<std::size_t>(cells, 1)));
  for (int a = 0; a < 3; ++a) {
    bins_[std::size_t(a)] = std::clamp(side > 0 ? int(std::ceil(extent[a] / side)) : 1, 1, kMaxBinsPerAxis);
    bin_size_[a] = extent[a] / bins_[std::size_t(a)];
  }
  const std::size_t nbins = std::size_t(bins_[0]) * std::size_t(bins_[1]) * std::size_t(bins_[2]);
  auto bin_range = [&](std::size_t c, int a, int& first, int& last) {
    first = std::clamp(int(std::floor((box_lo_[c][a] - lo_[a]) / bin_size_[a])), 0, bins_[std::size_t(a)] - 1);
    last = std::clamp(int(std::floor((box_hi_[c][a] - lo_[a]) / bin_size_[a])), 0, bins_[std::size_t(a)] - 1);
  };
  // CSR over bins, cells in increasing ID within each bin (two serial passes: deterministic).
  bin_start_.assign(nbins + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::uint32_t> fill;
    if (pass == 1) {
      for (std::size_t i = 0; i < nbins; ++i) bin_start_[i + 1] += bin_start_[i];
      bin_cells_.resize(bin_start_[nbins]);
      fill.assign(bin_start_.begin(), bin_start_.end() - 1);
    }
    for (std::size_t c = 0; c < cells; ++c) {
      if (!usable[c]) continue;
      int f[3], l[3];
      for (int a = 0; a < 3; ++a) bin_range(c, a, f[a], l[a]);
      for (int k = f[2]; k <= l[2]; ++k)
        for (int j = f[1]; j <= l[1]; ++j)
          for (int i = f[0]; i <= l[0]; ++i) {
            const std::size_t bin = (std::size_t(k) * std::size_t(bins_[1]) + std::size_t(j)) * std::size_t(bins_[0]) + std::size_t(i);
            if (pass == 0) ++bin_start_[bin + 1];
            else bin_cells_[fill[bin]++] = std::int32_t(c);
          }
    }
  }
}

std::int32_t ReferenceLocator::locate(const Eigen::Vector3d& p, bool* tie) const { return locate(p, tie, nullptr); }

std::int32_t ReferenceLocator::locate(const Eigen::Vector3d& p, bool* tie, std::size_t* candidate_tests) const {
  if (tie) *tie = false;
  std::size_t bin = 0, stride = 1;
  for (int a = 0; a < 3; ++a) {
    const double u = (p[a] - lo_[a]) / bin_size_[a];
    if (!(u >= -1 && u <= bins_[std::size_t(a)] + 1)) return kOutsideCell;  // far outside (the boxes are padded)
    bin += std::size_t(std::clamp(int(std::floor(u)), 0, bins_[std::size_t(a)] - 1)) * stride;
    stride *= std::size_t(bins_[std::size_t(a)]);
  }
  std::int32_t found = kOutsideCell;
  int containing = 0;
  bool boundary = false;
  std::size_t tests = 0;
  for (std::uint32_t i = bin_start_[bin]; i < bin_start_[bin + 1]; ++i) {
    const std::int32_t c = bin_cells_[i];
    const std::size_t cu = std::size_t(c);
    if ((p.array() < box_lo_[cu].array()).any() || (p.array() > box_hi_[cu].array()).any()) continue;
    ++tests;
    const Containment r = cell_contains(*mesh_, cu, p);
    if (!r.inside) continue;
    if (found == kOutsideCell) found = c;  // candidates are in increasing ID: the first is the smallest
    boundary = boundary || r.on_boundary;
    ++containing;
  }
  if (tie) *tie = containing >= 2 || (containing == 1 && boundary);
  if (candidate_tests) *candidate_tests += tests;
  return found;
}

std::size_t ReferenceLocator::bytes() const {
  return bin_start_.size() * sizeof(std::uint32_t) + bin_cells_.size() * sizeof(std::int32_t) +
         (box_lo_.size() + box_hi_.size()) * sizeof(Eigen::Vector3d);
}

LocateStats locate_voxels_reference(const Mesh& mesh, VoxelGrid& grid, int threads, const std::string& where) {
  return locate_voxels_reference(ReferenceLocator(mesh, where), grid, threads);
}

LocateStats locate_voxels_reference(const ReferenceLocator& locator, VoxelGrid& grid, int threads) {
  grid.cell.assign(grid.voxels(), kOutsideCell);
  grid.tie.assign(grid.voxels(), 0);
  const std::size_t slabs = std::size_t(grid.dims[2]);
  std::vector<LocateStats> per_slab(slabs);
  parallel_for(0, slabs, threads, [&](std::size_t k) {
    LocateStats& st = per_slab[k];
    for (int j = 0; j < grid.dims[1]; ++j)
      for (int i = 0; i < grid.dims[0]; ++i) {
        const auto c = grid.centre(i, j, int(k));
        bool tie = false;
        const std::size_t v = grid.index(i, j, int(k));
        grid.cell[v] = locator.locate(Eigen::Vector3d(c[0], c[1], c[2]), &tie, &st.candidate_tests);
        grid.tie[v] = tie ? 1 : 0;
        st.voxels_inside += grid.cell[v] != kOutsideCell;
        st.tie_voxels += tie;
      }
  });
  LocateStats total;
  for (const auto& s : per_slab) {
    total.voxels_inside += s.voxels_inside;
    total.tie_voxels += s.tie_voxels;
    total.candidate_tests += s.candidate_tests;
  }
  total.locator_bytes = locator.bytes();
  return total;
}

std::vector<double> attribute_per_cell(const Mesh& mesh, const Attribute& attribute, bool at_points, int threads) {
  if (!at_points) return attribute.values;
  const std::size_t cells = mesh.cell_count(), k = std::size_t(attribute.components);
  std::vector<double> out(cells * k, 0.0);
  parallel_for(0, (cells + kVoxelBlock - 1) / kVoxelBlock, threads, [&](std::size_t b) {
    std::vector<std::int64_t> ids;
    for (std::size_t c = b * kVoxelBlock; c < std::min(cells, (b + 1) * kVoxelBlock); ++c) {
      ids = cell_point_ids(mesh, c);
      for (std::size_t comp = 0; comp < k; ++comp) {
        double sum = 0;
        for (std::int64_t id : ids) sum += attribute.values[std::size_t(id) * k + comp];
        out[c * k + comp] = ids.empty() ? std::numeric_limits<double>::quiet_NaN() : sum / double(ids.size());
      }
    }
  });
  return out;
}

std::vector<CellArray> cell_arrays(const Mesh& mesh, const std::vector<std::string>& attributes, int threads, const std::string& where) {
  std::vector<CellArray> out;
  for (const std::string& name : attributes) {
    const Attribute* a = mesh.find_point_attribute(name);
    const bool at_points = a != nullptr;
    if (!a) a = mesh.find_cell_attribute(name);
    if (!a) fail_input(where, "lookup: the mesh has no point or cell attribute '" + name + "'");
    out.push_back(CellArray{name, a->components, attribute_per_cell(mesh, *a, at_points, threads)});
  }
  return out;
}

void lookup_arrays(const std::vector<CellArray>& arrays, std::size_t cells, const std::vector<double>& doi_per_cell, VoxelGrid& grid,
                   int threads, const std::string& where) {
  const std::size_t voxels = grid.voxels();
  if (grid.cell.size() != voxels) fail_input(where, "grid: no cell per voxel to look attributes up through");
  auto append = [&](const std::string& name, int components, const std::vector<double>& per_cell) {
    GridArray a;
    a.name = name;
    a.components = components;
    a.values.resize(voxels * std::size_t(components));
    const std::size_t k = std::size_t(components);
    parallel_for(0, (voxels + kVoxelBlock - 1) / kVoxelBlock, threads, [&](std::size_t b) {
      for (std::size_t v = b * kVoxelBlock; v < std::min(voxels, (b + 1) * kVoxelBlock); ++v) {
        const std::int32_t c = grid.cell[v];
        for (std::size_t comp = 0; comp < k; ++comp)
          a.values[v * k + comp] = c == kOutsideCell ? std::numeric_limits<float>::quiet_NaN() : float(per_cell[std::size_t(c) * k + comp]);
      }
    });
    grid.arrays.push_back(std::move(a));
  };
  for (const CellArray& a : arrays) {
    if (a.values.size() != cells * std::size_t(a.components))
      fail_input(where, "lookup: '" + a.name + "' has " + std::to_string(a.values.size()) + " values for " + std::to_string(cells) + " cells");
    append(a.name, a.components, a.values);
  }
  if (!doi_per_cell.empty()) {
    if (doi_per_cell.size() != cells)
      fail_input(where, "doi: " + std::to_string(doi_per_cell.size()) + " values for " + std::to_string(cells) + " cells");
    append("doi", 1, doi_per_cell);
  }
}

void lookup_arrays(const Mesh& mesh, const std::vector<std::string>& attributes, const std::vector<double>& doi_per_cell,
                   VoxelGrid& grid, int threads, const std::string& where) {
  lookup_arrays(cell_arrays(mesh, attributes, threads, where), mesh.cell_count(), doi_per_cell, grid, threads, where);
}

}  // namespace fcv::flowfc
