// The orbit camera of CONTRACT.md ("Camera"): view direction, up vector, zoom-1 framing of
// the bounding sphere, and ray()/project() being inverses, for both projections.
#include "core/camera.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

using namespace fcv;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

CameraSpec spec(double a, double e, Projection p = Projection::Orthographic, double zoom = 1) {
  CameraSpec s;
  s.azimuth_deg = a;
  s.elevation_deg = e;
  s.projection = p;
  s.zoom = zoom;
  return s;
}

const double kAngles[][2] = {{0, 0}, {30, 20}, {90, 0}, {180, -45}, {-120, 60}, {270, 89}, {45, 90}, {10, -90}, {400, 5}};

}  // namespace

TEST(Camera, ViewDirectionFollowsContract) {
  for (const auto& ae : kAngles) {
    const double a = ae[0] * kDeg, e = ae[1] * kDeg;
    const Eigen::Vector3d want = -Eigen::Vector3d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    EXPECT_NEAR((view_direction(ae[0], ae[1]) - want).norm(), 0, 1e-12);
    const Camera cam(spec(ae[0], ae[1]), 10, 64, 48);
    EXPECT_NEAR((cam.view_dir() - want).norm(), 0, 1e-12) << ae[0] << "," << ae[1];
    // The eye sits on the far side of the centre, looking at it.
    EXPECT_NEAR(cam.eye().normalized().dot(-want), 1, 1e-12);
  }
  // Azimuth 0, elevation 0 looks along -x; elevation 90 looks straight down.
  EXPECT_NEAR((view_direction(0, 0) - Eigen::Vector3d(-1, 0, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((view_direction(90, 0) - Eigen::Vector3d(0, -1, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((view_direction(0, 90) - Eigen::Vector3d(0, 0, -1)).norm(), 0, 1e-15);
}

TEST(Camera, OrthonormalFrameWithUpZOrYAtThePoles) {
  for (const auto& ae : kAngles) {
    const Camera cam(spec(ae[0], ae[1]), 10, 64, 48);
    const Eigen::Vector3d &v = cam.view_dir(), &r = cam.right(), &u = cam.up();
    EXPECT_NEAR(r.norm(), 1, 1e-12);
    EXPECT_NEAR(u.norm(), 1, 1e-12);
    EXPECT_NEAR(r.dot(v), 0, 1e-12);
    EXPECT_NEAR(u.dot(v), 0, 1e-12);
    EXPECT_NEAR(r.dot(u), 0, 1e-12);
    // Right-handed: right x up = -view (the camera looks along -(right x up)).
    EXPECT_NEAR((r.cross(u) + v).norm(), 0, 1e-12);
    const Eigen::Vector3d up_world = std::abs(std::abs(ae[1]) - 90) < 1e-9 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
    // Up is the projection of the world up onto the image plane.
    const Eigen::Vector3d want = (up_world - up_world.dot(v) * v).normalized();
    EXPECT_NEAR((u - want).norm(), 0, 1e-9) << ae[0] << "," << ae[1];
  }
}

TEST(Camera, WorldUpIsImageUp) {
  // A point above the centre appears above the image centre (y grows downward).
  const Camera side(spec(30, 10), 10, 100, 80);
  EXPECT_LT(side.project({0, 0, 5}).y(), 40);
  const Camera top(spec(0, 90), 10, 100, 80);
  EXPECT_LT(top.project({0, 5, 0}).y(), 40);
  const Camera bottom(spec(0, -90), 10, 100, 80);
  EXPECT_LT(bottom.project({0, 5, 0}).y(), 40);
  // From azimuth 0 (eye on +x looking toward -x, up z) the +y axis is on the right.
  const Camera front(spec(0, 0), 10, 100, 80);
  EXPECT_GT(front.project({0, 5, 0}).x(), 50);
}

TEST(Camera, OrthographicZoomOneFitsBoundingSphereInShorterSide) {
  const double r = 7.5;
  for (auto [w, h] : {std::pair{200, 100}, std::pair{90, 160}, std::pair{64, 64}}) {
    for (const auto& ae : kAngles) {
      for (double zoom : {1.0, 2.0}) {
        const Camera cam(spec(ae[0], ae[1], Projection::Orthographic, zoom), r, w, h);
        const int shorter = std::min(w, h);
        // The sphere's extreme points in the image plane project to the shorter side's edges / zoom.
        const Eigen::Vector2d left = cam.project(-r * cam.right()), right = cam.project(r * cam.right());
        const Eigen::Vector2d top = cam.project(r * cam.up()), bottom = cam.project(-r * cam.up());
        EXPECT_NEAR(right.x() - left.x(), shorter * zoom, 1e-9);
        EXPECT_NEAR(bottom.y() - top.y(), shorter * zoom, 1e-9);
        EXPECT_NEAR(0.5 * (left.x() + right.x()), 0.5 * w, 1e-9);
        EXPECT_NEAR(0.5 * (top.y() + bottom.y()), 0.5 * h, 1e-9);
        EXPECT_NEAR(cam.pixel_size(), 2 * r / zoom / shorter, 1e-12);
        // All rays are parallel to the view direction.
        EXPECT_NEAR((cam.ray(3.5, 17.25).dir - cam.view_dir()).norm(), 0, 1e-12);
      }
    }
  }
}

TEST(Camera, PerspectiveZoomOneFitsBoundingSphereInShorterSide) {
  const double r = 4;
  for (auto [w, h] : {std::pair{200, 100}, std::pair{90, 160}}) {
    for (const auto& ae : kAngles) {
      CameraSpec s = spec(ae[0], ae[1], Projection::Perspective);
      s.fov_deg = 40;
      const Camera cam(s, r, w, h);
      const int shorter = std::min(w, h);
      // The silhouette of the sphere: the cone from the eye tangent to it has half-angle
      // asin(r / D); its tangent points must project onto the edges of the shorter side.
      const double D = cam.eye().norm();
      const double half = std::asin(r / D);
      EXPECT_NEAR(half, 20 * kDeg, 1e-12);
      const double L = std::sqrt(D * D - r * r);
      for (int sgn : {-1, 1}) {
        const Eigen::Vector3d tr = cam.eye() + L * (std::cos(half) * cam.view_dir() + sgn * std::sin(half) * cam.right());
        const Eigen::Vector3d tu = cam.eye() + L * (std::cos(half) * cam.view_dir() + sgn * std::sin(half) * cam.up());
        EXPECT_NEAR(tr.norm(), r, 1e-9);  // on the sphere
        EXPECT_NEAR(cam.project(tr).x(), 0.5 * w + sgn * 0.5 * shorter, 1e-7);
        EXPECT_NEAR(cam.project(tu).y(), 0.5 * h - sgn * 0.5 * shorter, 1e-7);
      }
      // The ray through the middle of the shorter side's edge grazes the sphere.
      const Ray edge = w < h ? cam.ray(0, 0.5 * h) : cam.ray(0.5 * w, 0);
      const Eigen::Vector3d to_centre = -edge.origin;
      const double dist = (to_centre - to_centre.dot(edge.dir) * edge.dir).norm();
      EXPECT_NEAR(dist, r, 1e-9);
      // Zoom 2 halves the visible extent: the same tangent point lands at a quarter of the side.
      s.zoom = 2;
      s.distance = D / r;  // keep the eye where it was
      const Camera zoomed(s, r, w, h);
      const Eigen::Vector3d t = cam.eye() + L * (std::cos(half) * cam.view_dir() + std::sin(half) * cam.right());
      EXPECT_NEAR(zoomed.project(t).x(), 0.5 * w + shorter, 1e-7);
    }
  }
}

TEST(Camera, RayAndProjectAreInverses) {
  for (auto p : {Projection::Orthographic, Projection::Perspective}) {
    for (const auto& ae : kAngles) {
      const Camera cam(spec(ae[0], ae[1], p, 1.7), 12, 160, 90);
      for (double px : {0.0, 10.5, 80.0, 159.75})
        for (double py : {0.0, 33.25, 89.5}) {
          const Ray ray = cam.ray(px, py);
          EXPECT_NEAR(ray.dir.norm(), 1, 1e-12);
          for (double t : {1.0, 20.0, 35.0}) {
            const Eigen::Vector2d q = cam.project(ray.origin + t * ray.dir);
            EXPECT_NEAR(q.x(), px, 1e-8);
            EXPECT_NEAR(q.y(), py, 1e-8);
          }
        }
      // The centre pixel's ray passes through the volume centre.
      const Ray c = cam.ray(80, 45);
      EXPECT_NEAR((c.origin - c.origin.dot(c.dir) * c.dir).norm(), 0, 1e-9);
      EXPECT_NEAR(c.dir.dot(cam.view_dir()), 1, 1e-12);
    }
  }
}

TEST(Camera, EyeOutsideTheBoundingSphere) {
  for (auto p : {Projection::Orthographic, Projection::Perspective}) {
    const Camera cam(spec(30, 20, p), 5, 64, 64);
    EXPECT_GT(cam.eye().norm(), 5);
  }
  CameraSpec s = spec(0, 0, Projection::Perspective);
  s.distance = 3;
  EXPECT_NEAR(Camera(s, 5, 64, 64).eye().norm(), 15, 1e-12);
}
