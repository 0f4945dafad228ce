// A regular grid: dimensions, spacing, origin. World coordinates of voxel (i,j,k) are
// origin + (i,j,k)*spacing. Renderers use the *centred* frame of CONTRACT.md ("Camera"):
// the bounding box [0, (dims-1)*spacing] shifted so that its centre is the origin.
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>

namespace fcv {

struct Grid {
  std::array<int, 3> dims{0, 0, 0};
  Eigen::Vector3d spacing{1, 1, 1};
  Eigen::Vector3d origin{0, 0, 0};

  std::size_t voxel_count() const {
    return std::size_t(dims[0]) * std::size_t(dims[1]) * std::size_t(dims[2]);
  }
  std::size_t index(int i, int j, int k) const {
    return (std::size_t(k) * std::size_t(dims[1]) + std::size_t(j)) * std::size_t(dims[0]) + std::size_t(i);
  }
  bool contains(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < dims[0] && j < dims[1] && k < dims[2];
  }
  // Size of the bounding box in world units: (dims - 1) * spacing.
  Eigen::Vector3d extent() const {
    return {(dims[0] - 1) * spacing.x(), (dims[1] - 1) * spacing.y(), (dims[2] - 1) * spacing.z()};
  }
  double bounding_radius() const { return 0.5 * extent().norm(); }
  // Centred world frame <-> continuous index coordinates.
  Eigen::Vector3d centred_to_index(const Eigen::Vector3d& p) const {
    return (p + 0.5 * extent()).cwiseQuotient(spacing);
  }
  Eigen::Vector3d index_to_centred(const Eigen::Vector3d& ijk) const {
    return ijk.cwiseProduct(spacing) - 0.5 * extent();
  }
  bool same_shape(const Grid& o) const { return dims == o.dims; }
};

}  // namespace fcv
