// Thick streamlines rasterized into the voxel grid, and their illumination (thesis §4.4.3):
// "we assume that streamlines have a certain width and rasterize them into our voxel grid such
// that the voxel opacities are set according to the proportional overlap of the streamline and
// the respective voxel. We use a 4x4x4 sub-voxels accuracy ... For lighting, we use the
// illuminated streamlines model [Zöckler, Stalling, Hege 1996]."
//
// The shape of a line of width w: every point within distance r = w/2 voxels of the polyline,
// i.e. the union of one capsule per segment (a cylinder of radius r with hemispherical caps). So
// joints are rounded (the capsules of two segments share the sphere at their common point) and
// both ends of a line carry a half-ball cap; several lines are united the same way (a voxel
// covered by two lines counts its covered volume once). Zero-length segments add nothing.
//
// Per covered voxel this keeps the covered fraction, and the tangent, DOI and line of the segment
// nearest to the voxel centre (opacity = coverage x DOI is the render mode's business, so the two
// stay apart here). Two coverage rules:
//   Exact       the covered volume fraction, converged to 2e-3 of a voxel for widths >= 1 voxel
//               (the reference; measured <= 1.8e-3 against the analytic circle-square overlap in
//               tests/flowfc/line_raster_test.cpp, and < 1e-3 of pi r^2 L + 4/3 pi r^3 summed
//               over a straight tube): an octree over the voxel whose cells are decided inside or
//               outside exactly by the 1-Lipschitz distance to the lines, down to cells of 1/16
//               voxel, where the covered part is that of the nearest capsule's tangent plane.
//               Thinner lines curve more within a cell and err more (the error grows as 1/width).
//   Subvoxels4  the thesis' rule: the fraction of the 4x4x4 sub-voxel centres within r of a
//               line (the fast rule). Against Exact: <= 1/8 per crossing of the tube's surface
//               through the voxel (a plane normal to an axis halfway between two sample layers
//               of 16), so <= 1/4 + 2e-3 where a thin tube passes through; measured on random
//               polylines worst 0.11, mean 0.011.
// Both visit only the voxels within reach of each segment (radius + half the voxel diagonal),
// share that search and the nearest-segment choice, and are bit-identical for any thread count.
// Voxels outside the grid are clipped (not reported).
#pragma once
#include "core/geometry.h"
#include "core/shading.h"
#include "core/voxel_grid.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace fcv::flowfc {

// The covered voxels, sorted by voxel index, with per voxel (all arrays of one length):
struct LineVoxels {
  std::vector<std::uint32_t> voxel;      // voxel index (VoxelGrid::index), ascending
  std::vector<float> coverage;           // covered fraction of the voxel, in (0, 1]
  std::vector<Eigen::Vector3f> tangent;  // unit direction of the segment nearest to the voxel centre
  std::vector<float> doi;                // the "doi" attribute at the nearest point of that segment
                                         // (linear along it; 1 when the line has no "doi")
  std::vector<std::uint32_t> line;       // index of that segment's line in `lines`
  std::size_t size() const { return voxel.size(); }
};

enum class CoverageRule { Exact, Subvoxels4 };

// Rasterizes `lines` (world coordinates, the frame of geometry.origin/spacing) of width
// `width_voxels` (in units of geometry.spacing[0]; > 0, else InputError naming "width") into the
// voxels of `geometry` (only dims, origin and spacing are read). Ties for the nearest segment
// go to the lower (line, segment) index. threads: 0 = all cores.
LineVoxels rasterize_lines(const std::vector<Polyline>& lines, const VoxelGrid& geometry, double width_voxels,
                           CoverageRule rule, int threads);

// Zöckler, Stalling & Hege 1996, "Interactive visualization of 3D-vector fields using illuminated
// stream lines": a line has a normal plane rather than a normal, and is lit with the normal of that
// plane that reflects most, giving for unit tangent T, unit light direction L and unit view
// direction V (both pointing from the line towards the light and the eye)
//   L.N = sqrt(1 - (L.T)^2)                                      (the diffuse term)
//   V.R = sqrt(1 - (L.T)^2) sqrt(1 - (V.T)^2) - (L.T)(V.T)       (the specular term)
// and the Phong terms of core/shading.h on them (the paper's diffuse exponent p = 1):
//   colour' = colour * (k_a + k_d L.N) + k_s max(0, V.R)^shininess   (white highlight).
// The sign of T does not matter. For fcv's headlight pass light_dir = view_dir = -(ray direction).
Eigen::Vector3d illuminated_line_colour(const Eigen::Vector3d& colour, const Eigen::Vector3d& tangent,
                                        const Eigen::Vector3d& light_dir, const Eigen::Vector3d& view_dir,
                                        const PhongMaterial& material);

}  // namespace fcv::flowfc
