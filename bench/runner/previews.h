// The picture `fcv run --images` saves for a variant's frame, whatever its output kind, so that
// the report can show every technique's results side by side: the image itself; for a resampled
// grid (core/voxel_grid.h), its middle z slice as panels left to right — the cell IDs (a hashed
// colour per cell, black outside), then each array (the magnitude of a vector) and the DOI last,
// each on a colour ramp over its slice's finite range; for a layout, its boxes (outlined) on black.
// Empty for kinds with nothing to picture (field, rows, polylines).
#pragma once
#include "core/image.h"
#include "core/registry.h"

namespace fcv {

Image preview_picture(const RenderOutput& out);

}  // namespace fcv
