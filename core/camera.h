// The orbit camera of CONTRACT.md ("Camera"). The scene's bounding box is centred at the
// origin. View direction -(cos e cos a, cos e sin a, sin e), up +z (+y when |e| = 90).
// Zoom 1 fits the bounding sphere into the shorter image side; zoom 2 halves the extent.
#pragma once
#include <Eigen/Core>

namespace fcv {

enum class Projection { Orthographic, Perspective };

struct CameraSpec {
  double azimuth_deg = 0;
  double elevation_deg = 0;
  double zoom = 1;
  Projection projection = Projection::Orthographic;
  // Perspective only: full vertical field of view on the shorter image side at zoom 1.
  double fov_deg = 30;
  // Eye distance from the centre in units of the bounding radius; 0 = automatic (the
  // distance at which the bounding sphere just fits the field of view).
  double distance = 0;
};

struct Ray {
  Eigen::Vector3d origin;
  Eigen::Vector3d dir;  // unit length
};

class Camera {
 public:
  Camera(const CameraSpec& spec, double bounding_radius, int width, int height);

  // Ray through image position (px, py); pixel (x, y) has its centre at (x + 0.5, y + 0.5),
  // y grows downward.
  Ray ray(double px, double py) const;
  // Image position of a world point (inverse of ray()); for perspective also the depth.
  Eigen::Vector2d project(const Eigen::Vector3d& p) const;

  const Eigen::Vector3d& view_dir() const { return view_dir_; }
  const Eigen::Vector3d& right() const { return right_; }
  const Eigen::Vector3d& up() const { return up_; }
  const Eigen::Vector3d& eye() const { return eye_; }
  // World units per pixel at the centre of the volume.
  double pixel_size() const { return pixel_size_; }
  const CameraSpec& spec() const { return spec_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  CameraSpec spec_;
  int width_, height_;
  Eigen::Vector3d view_dir_, right_, up_, eye_;
  double pixel_size_;   // orthographic: world size of a pixel; perspective: at distance 1 from the eye
  double focal_dist_;   // perspective: distance from the eye to the centre
};

// View direction for azimuth/elevation in degrees (CONTRACT.md).
Eigen::Vector3d view_direction(double azimuth_deg, double elevation_deg);

}  // namespace fcv
