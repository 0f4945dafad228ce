// A Cartesian grid of voxels resampled from a mesh (thesis §4.3, the redirection table): for each
// voxel centre the cell that contains it, and attributes and DOI looked up through it. The
// "grid" output kind (bench/runner/output_kinds.h) compares two of them; `fcv render --out
// x.vti` writes one for ParaView.
#pragma once
#include "core/uninitialized_allocator.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace fcv {

// The cell ID of a voxel whose centre lies in no cell (outside the mesh, or in a hole).
constexpr std::int32_t kOutsideCell = -1;

// A grid's arrays (hundreds of MB at 512 voxels along a side) skip the zero fill: the lookup's
// threads write, and first touch, every element (measured: the span table's 512 frame went from 1.65 to 1.38 s).
using FloatArray = std::vector<float, UninitializedAllocator<float>>;

struct GridArray {
  std::string name;
  int components = 1;
  FloatArray values;  // voxel-major: values[voxel * components + c]; NaN where the voxel is outside
};

struct VoxelGrid {
  std::array<int, 3> dims{0, 0, 0};        // voxels along x, y, z
  std::array<double, 3> origin{0, 0, 0};   // the centre of voxel (0, 0, 0)
  std::array<double, 3> spacing{1, 1, 1};  // voxel (i, j, k) has its centre at origin + (i, j, k) * spacing
  std::vector<std::int32_t> cell;          // per voxel, x fastest: the containing cell's ID, or kOutsideCell
  // Per voxel, only in a reference's grid (may be empty): 1 where the centre lies on a face,
  // edge or vertex shared by two or more cells, or on the mesh's outer boundary (within the
  // point-location tolerance), so that which cell contains it, or whether any does, is a
  // convention; the grid error counts those voxels apart.
  std::vector<std::uint8_t> tie;
  std::vector<GridArray> arrays;           // attributes by lookup, the DOI

  std::size_t voxels() const { return std::size_t(dims[0]) * std::size_t(dims[1]) * std::size_t(dims[2]); }
  std::size_t index(int i, int j, int k) const {
    return (std::size_t(k) * std::size_t(dims[1]) + std::size_t(j)) * std::size_t(dims[0]) + std::size_t(i);
  }
  std::array<double, 3> centre(int i, int j, int k) const {
    return {origin[0] + i * spacing[0], origin[1] + j * spacing[1], origin[2] + k * spacing[2]};
  }
  const GridArray* find(const std::string& name) const {
    for (const auto& a : arrays)
      if (a.name == name) return &a;
    return nullptr;
  }
  std::size_t bytes() const {
    std::size_t b = cell.size() * sizeof(std::int32_t) + tie.size();
    for (const auto& a : arrays) b += a.values.size() * sizeof(float);
    return b;
  }
};

}  // namespace fcv
