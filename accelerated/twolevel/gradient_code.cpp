#include "accelerated/twolevel/gradient_code.h"

#include <algorithm>
#include <cmath>

namespace fcv::shearwarp {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr int kPolarSteps = 1 << kPolarBits, kAzimuthSteps = 1 << kAzimuthBits;
}  // namespace

std::uint16_t encode_direction(const Eigen::Vector3f& gradient) {
  const Eigen::Vector3d n = normal_from_gradient(gradient.cast<double>());
  if (n.isZero()) return kZeroGradient;
  const Eigen::Vector3d h = n.z() < 0 ? Eigen::Vector3d(-n) : n;  // two-sided: the upper hemisphere
  const double polar = std::acos(std::clamp(h.z(), 0.0, 1.0));   // [0, pi/2]
  double azimuth = std::atan2(h.y(), h.x());                      // (-pi, pi]
  if (azimuth < 0) azimuth += 2 * kPi;
  const int p = std::min(kPolarSteps - 1, int(polar / (0.5 * kPi) * kPolarSteps));
  const int a = int(azimuth / (2 * kPi) * kAzimuthSteps) % kAzimuthSteps;
  return std::uint16_t(p * kAzimuthSteps + a);
}

Eigen::Vector3d decode_direction(std::uint16_t code) {
  if (code >= kDirectionCodes) return Eigen::Vector3d::Zero();
  const double polar = (code / kAzimuthSteps + 0.5) * (0.5 * kPi) / kPolarSteps;
  const double azimuth = (code % kAzimuthSteps + 0.5) * (2 * kPi) / kAzimuthSteps;
  return {std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth), std::cos(polar)};
}

void ShadingTable::update(const Eigen::Vector3d& view_dir, const PhongMaterial& m) {
  const bool same_material = m.ambient == material.ambient && m.diffuse == material.diffuse &&
                             m.specular == material.specular && m.shininess == material.shininess;
  if (!factor.empty() && view_dir == view && same_material) return;
  view = view_dir;
  material = m;
  factor.resize(kCodeCount);
  highlight.resize(kCodeCount);
  for (std::size_t code = 0; code < kCodeCount; ++code) {
    const Eigen::Vector3d n = decode_direction(std::uint16_t(code));
    const double black = phong_headlight(Eigen::Vector3d::Zero(), n, view_dir, m).x();
    const double white = phong_headlight(Eigen::Vector3d::Ones(), n, view_dir, m).x();
    highlight[code] = float(black);
    factor[code] = float(white - black);
  }
}

void ViewWeightTable::update(const Eigen::Vector3d& view_dir, double n) {
  if (!weight.empty() && view_dir == view && n == exponent) return;
  view = view_dir;
  exponent = n;
  weight.resize(kCodeCount);
  for (std::size_t code = 0; code < kCodeCount; ++code)
    weight[code] = float(contour_view_weight(decode_direction(std::uint16_t(code)), view_dir, n));
}

}  // namespace fcv::shearwarp
