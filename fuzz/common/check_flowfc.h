// "A valid object" for flowfc's part-2 modes (fuzz/README.md, target `scene`): the frame that a
// scene's reference rendered after prepare() accepted the scene. Lines (modes streamlines, trace):
// at least one point each, every point and attribute value finite, one attribute value per point;
// iso voxels (isosurface): every array one value per component and voxel, none infinite (NaN
// marks a voxel outside the mesh, core/voxel_grid.h), and the opacity arrays in [0, 1]; the image (render): finite premultiplied RGBA, alpha in [0, 1]. A
// violation aborts (a fuzz finding).
#pragma once
#include "common/check_data.h"
#include "core/registry.h"

#include <cmath>
#include <string>

namespace fcv::fuzz {

inline void check_part2_output(const RenderOutput& out, const std::string& mode) {
  for (const Polyline& line : out.polylines) {
    if (line.points.empty()) invalid("flowfc: a line without points");
    for (const auto& p : line.points)
      if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) invalid("flowfc: a line point is not finite");
    for (const auto& [name, values] : line.attributes) {
      if (values.size() != line.points.size()) invalid("flowfc: a line attribute without one value per point");
      for (double v : values)
        if (!std::isfinite(v)) invalid("flowfc: a line attribute value is not finite");
    }
  }
  if (mode == "isosurface") {
    const std::size_t voxels = out.grid.voxels();
    for (const GridArray& a : out.grid.arrays) {
      if (a.values.size() != voxels * std::size_t(a.components)) invalid("flowfc: an iso array without one value per voxel and component");
      const bool opacity = a.name.find("alpha") != std::string::npos;
      for (float v : a.values)
        if (std::isinf(v) || (opacity && !std::isnan(v) && !(v >= 0 && v <= 1)))
          invalid("flowfc: an iso array value is infinite (or an opacity outside [0, 1])");
    }
  }
  if (mode == "render") {
    const Image& im = out.image;
    if (im.pixels.size() != std::size_t(im.width) * std::size_t(im.height) * 4) invalid("flowfc: the image's pixels do not match its size");
    for (std::size_t i = 0; i < im.pixels.size(); i += 4) {
      const float a = im.pixels[i + 3];
      if (!(a >= 0 && a <= 1.0f + 1e-5f)) invalid("flowfc: an image alpha is not in [0, 1]");
      for (int c = 0; c < 3; ++c)
        if (!std::isfinite(im.pixels[i + std::size_t(c)])) invalid("flowfc: an image colour is not finite");
    }
  }
}

}  // namespace fcv::fuzz
