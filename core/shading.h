// Shading shared by the volume renderers: Phong illumination with a headlight, and the
// view-dependent weight of non-photorealistic contour rendering.
//
// Normals come from gradients (core/gradient.h). Both functions are two-sided: a gradient
// and its negation shade alike, because a volume has no consistent "outside".
#pragma once
#include <Eigen/Core>

namespace fcv {

// Phong reflection coefficients (thesis §2.3.4: "ambient, diffuse and specular components").
struct PhongMaterial {
  double ambient = 0.25;
  double diffuse = 0.65;
  double specular = 0.3;
  double shininess = 24;
};

// Phong illumination with the light at the eye ("headlight"): the light direction is the
// reverse viewing direction, so the half vector equals it and
//   colour' = colour * (k_a + k_d |n.v|) + k_s |n.v|^shininess   (white highlight)
// for unit normal n and unit viewing direction v. A zero normal (homogeneous region, no
// gradient) is shaded as if it faced the viewer.
Eigen::Vector3d phong_headlight(const Eigen::Vector3d& colour, const Eigen::Vector3d& normal,
                                const Eigen::Vector3d& view_dir, const PhongMaterial& m);

// Thesis eq. (3.1): the view dependence s(P, V) = (1 - |n.V|)^exponent of contour rendering,
// for unit normal n (the normalised gradient) and unit viewing direction V; 1 where the
// gradient is perpendicular to the view (a silhouette), 0 where it points at the viewer.
// A zero normal gives 0 (no surface, no contour).
double contour_view_weight(const Eigen::Vector3d& normal, const Eigen::Vector3d& view_dir, double exponent);

// Unit normal from a gradient; zero when the gradient is (numerically) zero.
Eigen::Vector3d normal_from_gradient(const Eigen::Vector3d& gradient);

}  // namespace fcv
