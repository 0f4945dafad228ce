// The analytic fields of the procedural flow ("flow:cells=N,cell=tet|hex,field=F,seed=S,jitter=J,hole=R";
// datasets/procedural_meshes.h; thesis ch. 4, TECHNIQUES.md §3): the velocity, its gradient and
// vorticity, and two scalars, at any point of the box [0, 2] x [0, 1] x [0, 1]. The generator
// samples them at the mesh's points; the tests and the variants' error counters compare against
// the same formulas, so resampling, derived attributes and streamlines have analytic answers.
//
// The mesh: the box split into 2m x m x m cubes of side h = 1/m, m = max(1, round(cbrt(N / (2 q))))
// with q = 6 tetrahedra per cube (cell=tet, the Freudenthal/Kuhn split along the cube's main
// diagonal: conforming across cubes) or q = 1 (cell=hex: the cubes as hexahedra); so 12 m^3 or 2 m^3
// cells, the nearest to N. Every coordinate of a point not on the box's face normal to it moves by
// J h (u - 1/2), u uniform in [0, 1) (datasets/procedural.h procedural_uniform of seed, stream 3,
// the axis and the point index): boundary points stay on their faces; J < 1/2 keeps every
// tetrahedron positively oriented (each Kuhn tetrahedron's altitudes are >= h / sqrt(2)), and
// the hexahedra's faces become non-planar for J > 0. hole=R (default 0) removes the cells whose
// centroid lies within R of the box's centre: a hole in the mesh (the stability cases).
//
// Fields (c = (1, 1/2, 1/2) the box's centre, p - c = (X, Y, Z)):
//   rotation  v = omega z^ x (p - c) = omega (-Y, X, 0): rigid rotation about the z axis through c;
//             vorticity 2 omega z^, lambda2 = -omega^2 (S = 0, Omega^2 = diag(-omega^2, -omega^2, 0))
//   abc       Arnold-Beltrami-Childress: v = (A sin kz + C cos ky, B sin kx + A cos kz, C sin ky + B cos kx),
//             k = pi; a Beltrami flow: vorticity = k v
//   uniform   v = (U, 0, 0); vorticity 0
//   saddle    v = s (X, Y, -2 Z): a divergence-free saddle (critical) point at c; vorticity 0
// Scalars (every field): pressure = |p - c|^2 / 2 (gradient p - c), temperature = 300 + 10 x + 5 y + 2 z
// (a linear field: gradient (10, 5, 2), exact for any linear interpolation).
#pragma once
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <optional>
#include <string>

namespace fcv::flow {

inline Eigen::Vector3d box_lo() { return {0, 0, 0}; }
inline Eigen::Vector3d box_hi() { return {2, 1, 1}; }
inline Eigen::Vector3d box_centre() { return 0.5 * (box_lo() + box_hi()); }

enum class FlowField { Rotation, Abc, Uniform, Saddle };

inline const char* to_string(FlowField f) {
  switch (f) {
    case FlowField::Rotation: return "rotation";
    case FlowField::Abc: return "abc";
    case FlowField::Uniform: return "uniform";
    case FlowField::Saddle: return "saddle";
  }
  return "rotation";
}
inline std::optional<FlowField> flow_field_from_name(const std::string& name) {
  for (FlowField f : {FlowField::Rotation, FlowField::Abc, FlowField::Uniform, FlowField::Saddle})
    if (name == to_string(f)) return f;
  return std::nullopt;
}
// The field of a procedural flow's canonical parameters ("cells=...,field=abc,..."), if any.
inline std::optional<FlowField> flow_field_of_parameters(const std::string& canonical) {
  const std::string key = "field=";
  std::size_t at = canonical.rfind(",field=");
  at = at == std::string::npos ? (canonical.rfind(key, 0) == 0 ? 0 : std::string::npos) : at + 1;
  if (at == std::string::npos) return std::nullopt;
  const std::size_t b = at + key.size(), e = canonical.find(',', b);
  return flow_field_from_name(canonical.substr(b, e == std::string::npos ? std::string::npos : e - b));
}

constexpr double kRotationRate = 1.0;  // omega
constexpr double kAbcA = 1.0;
inline double abc_b() { return std::sqrt(2.0 / 3.0); }
inline double abc_c() { return std::sqrt(1.0 / 3.0); }
constexpr double kAbcWavenumber = 3.14159265358979323846;  // k
constexpr double kUniformSpeed = 1.0;                      // U
constexpr double kSaddleRate = 1.0;                        // s

inline Eigen::Vector3d velocity(FlowField f, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = p - box_centre();
  switch (f) {
    case FlowField::Rotation: return kRotationRate * Eigen::Vector3d(-d.y(), d.x(), 0);
    case FlowField::Abc: {
      const double k = kAbcWavenumber, B = abc_b(), C = abc_c();
      return {kAbcA * std::sin(k * p.z()) + C * std::cos(k * p.y()), B * std::sin(k * p.x()) + kAbcA * std::cos(k * p.z()),
              C * std::sin(k * p.y()) + B * std::cos(k * p.x())};
    }
    case FlowField::Uniform: return {kUniformSpeed, 0, 0};
    case FlowField::Saddle: return kSaddleRate * Eigen::Vector3d(d.x(), d.y(), -2 * d.z());
  }
  return Eigen::Vector3d::Zero();
}

// The velocity gradient J(i, j) = d v_i / d x_j.
inline Eigen::Matrix3d velocity_gradient(FlowField f, const Eigen::Vector3d& p) {
  Eigen::Matrix3d j = Eigen::Matrix3d::Zero();
  switch (f) {
    case FlowField::Rotation:
      j(0, 1) = -kRotationRate;
      j(1, 0) = kRotationRate;
      break;
    case FlowField::Abc: {
      const double k = kAbcWavenumber, B = abc_b(), C = abc_c();
      j(0, 1) = -C * k * std::sin(k * p.y());
      j(0, 2) = kAbcA * k * std::cos(k * p.z());
      j(1, 0) = B * k * std::cos(k * p.x());
      j(1, 2) = -kAbcA * k * std::sin(k * p.z());
      j(2, 0) = -B * k * std::sin(k * p.x());
      j(2, 1) = C * k * std::cos(k * p.y());
      break;
    }
    case FlowField::Uniform: break;
    case FlowField::Saddle: j.diagonal() << kSaddleRate, kSaddleRate, -2 * kSaddleRate; break;
  }
  return j;
}

// Vorticity (the curl) and lambda2 of a velocity gradient: the one formula the analytic answers
// and the derived attributes (reference/flowfc/derived.h) share.
inline Eigen::Vector3d curl_of_gradient(const Eigen::Matrix3d& j) { return {j(2, 1) - j(1, 2), j(0, 2) - j(2, 0), j(1, 0) - j(0, 1)}; }
// Jeong & Hussain (1995): the middle eigenvalue of S^2 + Omega^2, S and Omega the symmetric and
// antisymmetric parts of J (a vortex core where lambda2 < 0).
inline double lambda2_of_gradient(const Eigen::Matrix3d& j) {
  const Eigen::Matrix3d s = 0.5 * (j + j.transpose()), w = 0.5 * (j - j.transpose());
  const Eigen::Matrix3d m = s * s + w * w;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m, Eigen::EigenvaluesOnly);
  return eig.eigenvalues()[1];  // ascending
}

inline Eigen::Vector3d vorticity(FlowField f, const Eigen::Vector3d& p) { return curl_of_gradient(velocity_gradient(f, p)); }
inline double lambda2(FlowField f, const Eigen::Vector3d& p) { return lambda2_of_gradient(velocity_gradient(f, p)); }

inline double pressure(const Eigen::Vector3d& p) { return 0.5 * (p - box_centre()).squaredNorm(); }
inline Eigen::Vector3d pressure_gradient(const Eigen::Vector3d& p) { return p - box_centre(); }
constexpr double kTemperatureBase = 300;
inline Eigen::Vector3d temperature_gradient() { return {10, 5, 2}; }
inline double temperature(const Eigen::Vector3d& p) { return kTemperatureBase + temperature_gradient().dot(p); }

}  // namespace fcv::flow
