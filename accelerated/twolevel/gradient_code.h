// Quantized gradient directions and the shading lookup tables of the shear-warp variants
// (thesis §2.4 "Implementation": "gradients quantized to 12 bits (polar coordinates)", and a
// table of ambient + diffuse + specular per direction, recomputed when light, view or
// material change; §3.3: the same table gives the contour view weight s(P, V), with gradients
// quantized to 12-16 bits).
//
// All shading of two-level and contour rendering is two-sided (|n.v|, core/shading.h), so a
// direction and its negation shade alike: the codes cover the hemisphere n.z >= 0 in polar
// coordinates. With b bits (even, 8 ... 16; 12 by default, the scene's
// "shearwarp": {"gradient_bits": b}), b/2 - 1 bits of polar angle and b/2 + 1 of azimuth:
// 2^(b/2-1) polar steps over [0, pi/2] and 2^(b/2+1) azimuth steps over [0, 2 pi), the same
// angle per step along each (12 bits: 32 x 128, about 2.8 degrees per step; 8 bits: 11.25;
// 16 bits: 0.7). At 16 bits the polar steps are 127 instead of 128, so that the zero gradient
// keeps a code of its own (65024 directions); below 16 bits the zero gradient is code 2^b.
#pragma once
#include "core/shading.h"

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace fcv::shearwarp {

constexpr int kDefaultGradientBits = 12;
constexpr int kMinGradientBits = 8, kMaxGradientBits = 16;
// Whether `bits` is a supported gradient code size (even, in [8, 16]).
constexpr bool valid_gradient_bits(int bits) {
  return bits >= kMinGradientBits && bits <= kMaxGradientBits && bits % 2 == 0;
}

// The quantization of gradient directions to `bits` bits (see above).
class DirectionCode {
 public:
  // Throws std::invalid_argument unless valid_gradient_bits(bits) (scenes are checked before:
  // scene_gradient_bits in shearwarp_variant.h).
  explicit DirectionCode(int bits = kDefaultGradientBits);

  int bits() const { return bits_; }
  int polar_steps() const { return polar_steps_; }
  int azimuth_steps() const { return azimuth_steps_; }
  // The code of a zero gradient (a homogeneous region: no direction, no surface); the
  // direction codes are [0, zero()).
  std::uint16_t zero() const { return zero_; }
  std::size_t count() const { return std::size_t(zero_) + 1; }  // table size, the zero code included
  // Angle of one step along the polar angle (the largest quantization error is half a step
  // along each coordinate, at most step / sqrt(2) in all).
  double step_radians() const;

  std::uint16_t encode(const Eigen::Vector3f& gradient) const;
  // The unit direction a code stands for (the centre of its cell; zero for zero()).
  Eigen::Vector3d decode(std::uint16_t code) const;
  // decode() of every code, computed once.
  const std::vector<Eigen::Vector3d>& directions() const { return directions_; }

 private:
  int bits_, polar_steps_, azimuth_steps_;
  std::uint16_t zero_;
  std::vector<Eigen::Vector3d> directions_;
};

// Phong with the headlight is linear in the colour (core/shading.h): per direction code,
// phong_headlight(c) = c * factor + highlight. Filled by calling phong_headlight.
struct ShadingTable {
  std::vector<float> factor, highlight;  // code.count() entries each
  Eigen::Vector3d view{0, 0, 0};
  PhongMaterial material;
  int bits = 0;
  // Recomputes the table when the view, the material or the code differ from the last call.
  void update(const Eigen::Vector3d& view_dir, const PhongMaterial& m, const DirectionCode& code);
};

// Contour view weight s(P, V) = (1 - |n.V|)^n of eq. (3.1) per direction code, for one exponent.
struct ViewWeightTable {
  std::vector<float> weight;  // code.count() entries
  Eigen::Vector3d view{0, 0, 0};
  double exponent = -1;
  int bits = 0;
  void update(const Eigen::Vector3d& view_dir, double n, const DirectionCode& code);
};

}  // namespace fcv::shearwarp
