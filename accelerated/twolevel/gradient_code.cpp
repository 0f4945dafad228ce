#include "accelerated/twolevel/gradient_code.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fcv::shearwarp {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

DirectionCode::DirectionCode(int bits) : bits_(bits) {
  if (!valid_gradient_bits(bits))
    throw std::invalid_argument("gradient code: expected an even number of bits in [8, 16], got " + std::to_string(bits));
  azimuth_steps_ = 1 << (bits / 2 + 1);
  polar_steps_ = 1 << (bits / 2 - 1);
  if (bits == 16) polar_steps_ -= 1;  // 128 x 512 would use every 16-bit code: keep one for zero
  zero_ = std::uint16_t(polar_steps_ * azimuth_steps_);
  directions_.resize(count());
  for (std::size_t c = 0; c < count(); ++c) directions_[c] = decode(std::uint16_t(c));
}

double DirectionCode::step_radians() const { return 0.5 * kPi / polar_steps_; }

std::uint16_t DirectionCode::encode(const Eigen::Vector3f& gradient) const {
  const Eigen::Vector3d n = normal_from_gradient(gradient.cast<double>());
  if (n.isZero()) return zero_;
  const Eigen::Vector3d h = n.z() < 0 ? Eigen::Vector3d(-n) : n;  // two-sided: the upper hemisphere
  const double polar = std::acos(std::clamp(h.z(), 0.0, 1.0));   // [0, pi/2]
  double azimuth = std::atan2(h.y(), h.x());                      // (-pi, pi]
  if (azimuth < 0) azimuth += 2 * kPi;
  const int p = std::min(polar_steps_ - 1, int(polar / (0.5 * kPi) * polar_steps_));
  const int a = int(azimuth / (2 * kPi) * azimuth_steps_) % azimuth_steps_;
  return std::uint16_t(p * azimuth_steps_ + a);
}

Eigen::Vector3d DirectionCode::decode(std::uint16_t code) const {
  if (code >= zero_) return Eigen::Vector3d::Zero();
  const double polar = (code / azimuth_steps_ + 0.5) * (0.5 * kPi) / polar_steps_;
  const double azimuth = (code % azimuth_steps_ + 0.5) * (2 * kPi) / azimuth_steps_;
  return {std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth), std::cos(polar)};
}

void ShadingTable::update(const Eigen::Vector3d& view_dir, const PhongMaterial& m, const DirectionCode& code) {
  const bool same_material = m.ambient == material.ambient && m.diffuse == material.diffuse &&
                             m.specular == material.specular && m.shininess == material.shininess;
  if (!factor.empty() && view_dir == view && same_material && bits == code.bits()) return;
  view = view_dir;
  material = m;
  bits = code.bits();
  factor.resize(code.count());
  highlight.resize(code.count());
  for (std::size_t c = 0; c < code.count(); ++c) {
    const Eigen::Vector3d& n = code.directions()[c];
    const double black = phong_headlight(Eigen::Vector3d::Zero(), n, view_dir, m).x();
    const double white = phong_headlight(Eigen::Vector3d::Ones(), n, view_dir, m).x();
    highlight[c] = float(black);
    factor[c] = float(white - black);
  }
}

void ViewWeightTable::update(const Eigen::Vector3d& view_dir, double n, const DirectionCode& code) {
  if (!weight.empty() && view_dir == view && n == exponent && bits == code.bits()) return;
  view = view_dir;
  exponent = n;
  bits = code.bits();
  weight.resize(code.count());
  for (std::size_t c = 0; c < code.count(); ++c)
    weight[c] = float(contour_view_weight(code.directions()[c], view_dir, n));
}

}  // namespace fcv::shearwarp
