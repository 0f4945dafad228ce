#include "core/camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace fcv {

static constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

Eigen::Vector3d view_direction(double azimuth_deg, double elevation_deg) {
  const double a = azimuth_deg * kDegToRad, e = elevation_deg * kDegToRad;
  return -Eigen::Vector3d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
}

Camera::Camera(const CameraSpec& spec, double bounding_radius, int width, int height)
    : spec_(spec), width_(width), height_(height) {
  view_dir_ = view_direction(spec.azimuth_deg, spec.elevation_deg).normalized();
  const Eigen::Vector3d up_hint = std::abs(std::abs(spec.elevation_deg) - 90.0) < 1e-9 ? Eigen::Vector3d::UnitY()
                                                                                        : Eigen::Vector3d::UnitZ();
  right_ = view_dir_.cross(up_hint).normalized();
  up_ = right_.cross(view_dir_).normalized();
  const double r = std::max(bounding_radius, 1e-12);
  const int shorter = std::max(1, std::min(width, height));
  if (spec.projection == Projection::Orthographic) {
    // The shorter side spans the sphere's diameter at zoom 1.
    pixel_size_ = 2.0 * r / spec.zoom / shorter;
    focal_dist_ = spec.distance > 0 ? spec.distance * r : 2.0 * r;
  } else {
    const double half = 0.5 * spec.fov_deg * kDegToRad;
    focal_dist_ = spec.distance > 0 ? spec.distance * r : r / std::sin(half);
    // tan of the half-angle shrinks with zoom; pixel size measured at distance 1 from the eye.
    pixel_size_ = 2.0 * std::tan(half) / spec.zoom / shorter;
  }
  eye_ = -view_dir_ * focal_dist_;
}

Ray Camera::ray(double px, double py) const {
  const double u = (px - 0.5 * width_) * pixel_size_;
  const double v = (0.5 * height_ - py) * pixel_size_;
  if (spec_.projection == Projection::Orthographic) {
    return {eye_ + u * right_ + v * up_, view_dir_};
  }
  const Eigen::Vector3d d = (view_dir_ + u * right_ + v * up_).normalized();
  return {eye_, d};
}

Eigen::Vector2d Camera::project(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = p - eye_;
  double u = q.dot(right_), v = q.dot(up_);
  if (spec_.projection == Projection::Perspective) {
    const double z = q.dot(view_dir_);
    u /= z;
    v /= z;
  }
  return {u / pixel_size_ + 0.5 * width_, 0.5 * height_ - v / pixel_size_};
}

}  // namespace fcv
