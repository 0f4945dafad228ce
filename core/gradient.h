// Gradient estimators on volumes, in world units (per unit length, spacing respected).
//  - central differences: (f(x+h) - f(x-h)) / 2h per axis, one-sided at the border;
//  - linear regression (Neumann, Csebfalvi, Koenig, Groeller 2000; TECHNIQUES.md §2): the
//    weighted least-squares hyperplane through the 3x3x3 neighbourhood, weights 1/distance.
//    For this symmetric neighbourhood the normal equations decouple into
//    A = sum w_k f_k x_k / sum w_k x_k^2 per axis, i.e. a small convolution.
// Both are exact on a linear field (away from the border for the regression estimator).
#pragma once
#include "core/volume.h"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace fcv {

enum class GradientEstimator { CentralDifference, LinearRegression };

GradientEstimator parse_gradient_estimator(const std::string& s, const std::string& where);
const char* to_string(GradientEstimator e);

// Gradient at voxel (i, j, k).
Eigen::Vector3d gradient_at_voxel(const Volume& v, int i, int j, int k, GradientEstimator e);

// All voxel gradients (float), x-fastest like the volume.
struct GradientField {
  Grid grid;
  std::vector<Eigen::Vector3f> g;
  float max_magnitude = 0;
  const Eigen::Vector3f& at(int i, int j, int k) const { return g[grid.index(i, j, k)]; }
};
GradientField compute_gradients(const Volume& v, GradientEstimator e, int threads = 0);

// Trilinear interpolation of a gradient field at continuous index position p.
Eigen::Vector3d sample_gradient(const GradientField& f, const Eigen::Vector3d& p);

}  // namespace fcv
