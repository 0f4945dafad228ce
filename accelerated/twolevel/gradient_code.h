// Quantized gradient directions and the shading lookup tables of the shear-warp variants
// (thesis §2.4 "Implementation": "gradients quantized to 12 bits (polar coordinates)", and a
// table of ambient + diffuse + specular per direction, recomputed when light, view or
// material change; §3.3: the same table gives the contour view weight s(P, V)).
//
// All shading of two-level and contour rendering is two-sided (|n.v|, core/shading.h), so a
// direction and its negation shade alike: the 12 bits cover the hemisphere n.z >= 0, 5 bits
// of polar angle and 7 of azimuth (about 1.4 degrees per step along each).
#pragma once
#include "core/shading.h"

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace fcv::shearwarp {

constexpr int kPolarBits = 5;
constexpr int kAzimuthBits = 7;
constexpr std::uint16_t kDirectionCodes = 1u << (kPolarBits + kAzimuthBits);  // 4096
// The code of a zero gradient (a homogeneous region: no direction, no surface).
constexpr std::uint16_t kZeroGradient = kDirectionCodes;
constexpr std::size_t kCodeCount = std::size_t(kDirectionCodes) + 1;

std::uint16_t encode_direction(const Eigen::Vector3f& gradient);
// The unit direction a code stands for (zero for kZeroGradient).
Eigen::Vector3d decode_direction(std::uint16_t code);

// Phong with the headlight is linear in the colour (core/shading.h): per direction code,
// phong_headlight(c) = c * factor + highlight. Filled by calling phong_headlight.
struct ShadingTable {
  std::vector<float> factor, highlight;  // kCodeCount entries each
  Eigen::Vector3d view{0, 0, 0};
  PhongMaterial material;
  // Recomputes the table when the view or the material differ from the last call.
  void update(const Eigen::Vector3d& view_dir, const PhongMaterial& m);
};

// Contour view weight s(P, V) = (1 - |n.V|)^n of eq. (3.1) per direction code, for one exponent.
struct ViewWeightTable {
  std::vector<float> weight;  // kCodeCount entries
  Eigen::Vector3d view{0, 0, 0};
  double exponent = -1;
  void update(const Eigen::Vector3d& view_dir, double n);
};

}  // namespace fcv::shearwarp
