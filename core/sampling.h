// Reconstruction filters on volumes in continuous index coordinates (voxel centres at
// integers). Outside the grid, sampling clamps to the border.
#pragma once
#include "core/volume.h"

#include <Eigen/Core>

namespace fcv {

// Trilinear interpolation (double precision) at continuous index position p.
double sample_trilinear(const Volume& v, const Eigen::Vector3d& p);
// Label of the nearest voxel (rounded index), 0 outside the grid.
std::uint16_t sample_nearest_label(const LabelVolume& labels, const Eigen::Vector3d& p);
// True when p lies inside [0, dims-1] on every axis.
bool inside_grid(const Grid& g, const Eigen::Vector3d& p);

// Parametric entry/exit of a ray with an axis-aligned box; false when it misses.
bool intersect_box(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, const Eigen::Vector3d& lo,
                   const Eigen::Vector3d& hi, double& t_enter, double& t_exit);

}  // namespace fcv
