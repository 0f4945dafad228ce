// Distance to an object, for the per-voxel opacity modulation of two-level volume rendering
// (thesis §2.3.4 and §2.4.2, Fig. 2.9b: "opacity of the boundary voxels modulated according to
// the distance to the closest point of the attractor"). Computed once per scene.
#pragma once
#include "core/volume.h"

#include <cstdint>

namespace fcv {

// Exact Euclidean distance (world units, spacing respected) from every voxel centre to the
// nearest voxel centre labelled `target`: the separable squared-distance transform of
// Felzenszwalb & Huttenlocher ("Distance transforms of sampled functions", 2012), one pass
// per axis. Where no voxel has the label, every distance is the grid's diagonal length.
Volume distance_to_label(const LabelVolume& labels, std::uint16_t target, int threads = 0);

}  // namespace fcv
