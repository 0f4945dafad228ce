#include "core/shading.h"

#include <algorithm>
#include <cmath>

namespace fcv {

Eigen::Vector3d normal_from_gradient(const Eigen::Vector3d& gradient) {
  const double length = gradient.norm();
  if (!(length > 1e-12)) return Eigen::Vector3d::Zero();
  return gradient / length;
}

Eigen::Vector3d phong_headlight(const Eigen::Vector3d& colour, const Eigen::Vector3d& normal,
                                const Eigen::Vector3d& view_dir, const PhongMaterial& m) {
  const double facing = normal.isZero() ? 1.0 : std::abs(normal.dot(view_dir));
  const double highlight = m.specular * std::pow(facing, m.shininess);
  return colour * (m.ambient + m.diffuse * facing) + Eigen::Vector3d::Constant(highlight);
}

double contour_view_weight(const Eigen::Vector3d& normal, const Eigen::Vector3d& view_dir, double exponent) {
  if (normal.isZero()) return 0.0;
  const double facing = std::min(1.0, std::abs(normal.dot(view_dir)));
  return std::pow(1.0 - facing, exponent);
}

}  // namespace fcv
