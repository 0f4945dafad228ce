#include "reference/twolevel/representative.h"

#include <algorithm>
#include <cmath>

namespace fcv {

namespace {
double corrected(double alpha, double length_voxels) {
  alpha = std::clamp(alpha, 0.0, 1.0);
  return alpha >= 1.0 ? 1.0 : 1.0 - std::pow(1.0 - alpha, length_voxels);
}
}  // namespace

Rgba dvr_sample(const Eigen::Vector4f& tf_rgba, double modulation, double length_voxels,
                const Eigen::Vector3d& normal, const Eigen::Vector3d& view_dir, const PhongMaterial& material) {
  const double alpha = corrected(double(tf_rgba[3]) * modulation, length_voxels);
  if (alpha <= 0) return Rgba::Zero();
  return premultiplied(phong_headlight(tf_rgba.head<3>().cast<double>(), normal, view_dir, material), alpha);
}

Rgba voxel_colour_sample(const Rgba& c, double length_voxels) {
  if (!(c[3] > 0)) return Rgba::Zero();
  const double alpha = corrected(c[3], length_voxels);
  return c * (alpha / c[3]);  // straight colour c.rgb / c.a at the corrected opacity
}

Rgba mip_representative(const ObjectStyle& style, double value, double modulation) {
  const Eigen::Vector4f c = (*style.tf)(value);
  return premultiplied(c.head<3>().cast<double>(), std::clamp(double(c[3]) * modulation, 0.0, 1.0) * style.opacity);
}

Rgba xray_representative(const ObjectStyle& style, double integral) {
  const double intensity = std::clamp(style.xray_scale.value_or(1.0) * integral, 0.0, 1.0);
  return premultiplied(style.colour, intensity * style.opacity);
}

Rgba surface_representative(const ObjectStyle& style, const Eigen::Vector3d& normal, const Eigen::Vector3d& view_dir,
                            const PhongMaterial& material, double modulation) {
  return premultiplied(phong_headlight(style.colour, normal, view_dir, material),
                       std::clamp(style.opacity * modulation, 0.0, 1.0));
}

double contour_surfaceness(const ContourStyle& c, double gradient_magnitude) {
  const double lo = c.surfaceness[0], hi = c.surfaceness[1];
  return std::clamp((gradient_magnitude - lo) / (hi - lo), 0.0, 1.0);
}

double contour_intensity(const ContourStyle& c, const Eigen::Vector3d& gradient, const Eigen::Vector3d& view_dir) {
  const double g = contour_surfaceness(c, gradient.norm());
  if (g <= 0) return 0.0;
  return g * contour_view_weight(normal_from_gradient(gradient), view_dir, c.exponent);
}

double level_line_weight(const LevelLines& l, const Eigen::Vector3d& p_index) {
  if (!l.enabled) return 0.0;
  const double s = p_index.dot(l.normal);
  const double off_level = std::abs(s - l.every * std::round(s / l.every));
  return off_level <= 0.5 * l.thickness ? 1.0 : 0.0;
}

Rgba contour_blend_sample(const ContourStyle& c, const Eigen::Vector3d& colour, double g, double s,
                          double modulation, double length_voxels, const Eigen::Vector3d& normal,
                          const Eigen::Vector3d& view_dir, const PhongMaterial& material) {
  const bool by_intensity = c.blend_opacity == BlendOpacity::Intensity;
  const double alpha = corrected(c.blend_scale * (by_intensity ? g * s : g) * modulation, length_voxels);
  if (alpha <= 0) return Rgba::Zero();
  const Eigen::Vector3d contour_colour = by_intensity ? colour : Eigen::Vector3d(colour * s);
  const Eigen::Vector3d mixed =
      (1.0 - c.phong_weight) * contour_colour + c.phong_weight * phong_headlight(colour, normal, view_dir, material);
  return premultiplied(mixed, alpha);
}

Rgba contour_representative(const ObjectStyle& style, double projected, double level_lines) {
  const LevelLines& l = style.contour.level_lines;
  const double level = std::clamp(l.scale * level_lines, 0.0, 1.0);
  const double contour = std::clamp(projected, 0.0, 1.0);
  Rgba out = premultiplied(style.colour, contour);
  out.head<3>() += level * l.colour;
  out[3] = std::max(contour, level);
  return out * style.opacity;
}

Rgba contour_blend_representative(const ObjectStyle& style, const Rgba& blended, double level_lines) {
  const LevelLines& l = style.contour.level_lines;
  const double level = std::clamp(l.scale * level_lines, 0.0, 1.0);
  Rgba out = blended;
  out.head<3>() += level * l.colour;
  out[3] = std::max(blended[3], level);
  return out * style.opacity;
}

double global_mip_key(LocalMode mode, double value, const Rgba& rgba, const std::array<double, 2>& range) {
  if (mode == LocalMode::Mip || mode == LocalMode::Lmip) {
    const double span = range[1] - range[0];
    return span > 0 ? std::clamp((value - range[0]) / span, 0.0, 1.0) : 1.0;
  }
  return rgba[3];
}

Rgba composite_global(GlobalMode mode, const std::vector<Representative>& representatives) {
  if (mode == GlobalMode::Mip) {
    const Representative* best = nullptr;
    for (const auto& r : representatives)
      if (!best || r.intensity > best->intensity) best = &r;
    return best ? best->rgba : Rgba::Zero();
  }
  FrontToBack over;
  for (const auto& r : representatives) {
    over.add(r.rgba);
    if (over.saturated()) break;
  }
  return over.sum;
}

}  // namespace fcv
