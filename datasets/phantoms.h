// The analytic side of the procedural data sets (datasets/procedural.h): every generator's
// exact formula, so that tests of any technique can compute the exact answer (chord lengths,
// surface distances and normals, maxima, gradients) instead of trusting another renderer.
//
// Coordinates are those of the *centred world frame* of core/grid.h (Grid::index_to_centred):
// the bounding box [0, (dims-1)*spacing] shifted so that its centre is the origin. A voxel's
// value is the exact function value at its centre (point sampling) unless the data set's
// `aa=N` option asks for N^3 supersamples per voxel.
//
// Parameters are parsed strictly (datasets/procedural.h): an unknown key, a value that is not
// a number of the expected kind, or a value out of range is an InputError naming the data set
// and the key, e.g. "gaussian-blob: size: expected an integer in [2, 1024], got 0".
#pragma once
#include "core/grid.h"
#include "datasets/procedural.h"

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace fcv {

// Prefix of parameter errors: the data set's name, after `where` unless `where` is empty or is
// the reference itself ("gaussian-blob:size=0"): "scene.json: dataset: gaussian-blob".
std::string procedural_error_prefix(const std::string& where, const std::string& name);

// ---------------------------------------------------------------------------------------------
// phantom-spheres / phantom-labels: axis-aligned ellipsoids (spheres when the semi-axes agree).

struct Ellipsoid {
  Eigen::Vector3d centre{0, 0, 0};     // centred world frame
  Eigen::Vector3d semi_axes{1, 1, 1};  // world units, along x, y, z
  double density = 1;                  // value inside (phantom-spheres)
  std::uint16_t label = 1;             // label inside (phantom-labels)

  // Implicit function q(p) = sum ((p - c)_i / a_i)^2 - 1: < 0 inside, 0 on the surface.
  double implicit(const Eigen::Vector3d& p) const;
  bool contains(const Eigen::Vector3d& p) const { return implicit(p) <= 0; }
  double volume() const;  // 4/3 pi a b c
};

// Shapes are painted in order: where they overlap, the later shape wins (a nested phantom
// lists its outer shell first). Outside every shape: density 0, label 0.
struct Phantom {
  std::vector<Ellipsoid> shapes;
  Grid grid;
  int supersampling = 1;  // `aa`: samples per voxel and axis (1 = point sampling)
  std::string preset = "three";
  std::string parameters;  // canonical "key=value,..." (every parameter, defaults filled in)

  // Index of the shape that owns p (the last one containing it), -1 for background.
  int shape_at(const Eigen::Vector3d& p) const;
  double density_at(const Eigen::Vector3d& p) const;
  std::uint16_t label_at(const Eigen::Vector3d& p) const;
};

// Presets (`preset=`), in units of h = half the shortest box side (so they scale with `size`):
//   three   three disjoint objects: a sphere (label 1, density 1), an ellipsoid (label 2,
//           density 0.6) and a smaller sphere (label 3, density 0.3) — default;
//   nested  a sphere (label 1, 0.3) containing a sphere (label 2, 0.6) containing an
//           off-centre sphere (label 3, 1.0): every ray through the centre crosses 5 segments;
//   thin    a flat disc `thickness` voxels thick (default 1.2; label 1, 1.0) and a rod of the
//           same thickness (label 2, 0.5) — the "thin objects one voxel wide" failure regime of
//           TECHNIQUES.md §1;
//   shell   a spherical shell of mid radius 0.7 h, `thickness` voxels thick (default 1; label 1,
//           1.0; a hollow sphere painted over a full one: label 0, density 0 inside), and a
//           plate of the same thickness inside it at z = 0.1 h (semi-axes 0.55 h; label 2, 0.5):
//           rays cross shell, plate, shell. With point sampling a shell thinner than about
//           sqrt(3) voxels has holes a ray can pass through (the sampled surface is not closed).
// `thickness` (voxels, in [0.1, 16]) exists only for thin and shell.
// `where` names the source in errors; `name` is "phantom-spheres" or "phantom-labels".
Phantom phantom_from_params(const ProceduralParams& params, const std::string& name = "phantom-spheres",
                            const std::string& where = "");

// Parametric interval [t0, t1] where origin + t*dir lies inside the ellipsoid (dir need not be
// unit); false when the line misses it or only touches it.
bool intersect_ellipsoid(const Ellipsoid& e, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                         double& t0, double& t1);
// Exact length (world units) of the part of the whole line origin + t*dir inside the ellipsoid.
double chord_length(const Ellipsoid& e, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir);
// Same for the ray t >= 0 only, and for the segment t in [t_min, t_max].
double chord_length(const Ellipsoid& e, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_min,
                    double t_max);

// Closest point of the ellipsoid's surface to p (Eberly, "Distance from a point to an
// ellipse, an ellipsoid, or a hyperellipsoid", 2013: bisection on the root of
// sum (a_i z_i / (t + a_i^2))^2 = 1), exact to double precision.
Eigen::Vector3d closest_surface_point(const Ellipsoid& e, const Eigen::Vector3d& p);
// Signed Euclidean distance to the surface: < 0 inside, > 0 outside.
double surface_distance(const Ellipsoid& e, const Eigen::Vector3d& p);
// Outward unit normal at the surface point closest to p (for p on the surface: the normal there,
// proportional to (p - c)_i / a_i^2).
Eigen::Vector3d surface_normal(const Ellipsoid& e, const Eigen::Vector3d& p);

// ---------------------------------------------------------------------------------------------
// gaussian-blob: f(x) = amplitude * exp(-|x - c|^2 / (2 sigma^2)).

struct GaussianBlob {
  Grid grid;
  double sigma = 8;       // world units (spacing 1: voxels)
  double amplitude = 1;
  Eigen::Vector3d centre{0, 0, 0};  // centred world frame (params cx, cy, cz)
  std::string parameters;  // canonical "key=value,..."

  double value(const Eigen::Vector3d& p) const;
  Eigen::Vector3d gradient(const Eigen::Vector3d& p) const;  // -(p - c)/sigma^2 * f(p)
  // The function's maximum (= amplitude, at `centre`), and the largest voxel value of the
  // sampled grid (smaller when the centre is not a voxel centre or lies outside the box).
  double max_value() const { return amplitude; }
  double max_voxel_value() const;
};
GaussianBlob gaussian_blob_from_params(const ProceduralParams& params, const std::string& where = "");
inline double gaussian_blob_value(const GaussianBlob& blob, const Eigen::Vector3d& p) { return blob.value(p); }

// ---------------------------------------------------------------------------------------------
// ramp: f(x, y, z) = a x + b y + c z + d in the centred world frame; gradient (a, b, c) exactly.

struct Ramp {
  Grid grid;
  double a = 1, b = 0, c = 0, d = 0;
  std::string parameters;  // canonical "key=value,..."
  double value(const Eigen::Vector3d& p) const { return a * p.x() + b * p.y() + c * p.z() + d; }
  Eigen::Vector3d gradient() const { return {a, b, c}; }
};
Ramp ramp_from_params(const ProceduralParams& params, const std::string& where = "");

// ---------------------------------------------------------------------------------------------
// marschner-lobb: Marschner & Lobb, "An evaluation of reconstruction filters for volume
// rendering", Visualization 1994, eq. (the test signal) on [-1, 1]^3:
//   rho(r) = cos(2 pi f_M cos(pi r / 2)),
//   f(x, y, z) = (1 - sin(pi z / 2) + alpha (1 + rho(sqrt(x^2 + y^2)))) / (2 (1 + alpha)),
// values in [0, 1]. The grid spans exactly [-1, 1]^3 (spacing 2 / (size - 1)), so the centred
// world frame *is* the signal's coordinate frame. The paper's setting: 41^3, f_M = 6, alpha = 0.25.

struct MarschnerLobb {
  Grid grid;
  double fm = 6, alpha = 0.25;
  std::string parameters;  // canonical "key=value,..."
  double value(const Eigen::Vector3d& p) const;
  Eigen::Vector3d gradient(const Eigen::Vector3d& p) const;
};
MarschnerLobb marschner_lobb_from_params(const ProceduralParams& params, const std::string& where = "");

// ---------------------------------------------------------------------------------------------
// basins / basins-labels: basins of attraction of a 3D discrete dynamical system (thesis
// §2.4.2, Fig. 2.9). See datasets/src/phantoms.cpp for the map; in short, the (optionally
// damped) Newton map T(p) = p - h J(p)^-1 F(p) of F = grad(xyz - |p|^2 / 2), i.e.
//   F(x, y, z) = (yz - x, zx - y, xy - z),
// whose five fixed points (the attractors) are the origin and the tetrahedron vertices
// (1,1,1), (1,-1,-1), (-1,1,-1), (-1,-1,1). T is undefined on the Cayley cubic surface
// det J = x^2 + y^2 + z^2 + 2xyz - 1 = 0, around which the basin boundaries interleave fractally.
// The grid spans [-range, range]^3 (spacing 2 range / (size - 1)), so the centred world frame is
// phase space. Parameters: size (64), range (2), damping (1), iterations (32), tolerance (1e-6),
// ball (0 = 2 voxels).

struct BasinResult {
  int attractor = -1;   // index into Basins::attractors, -1 when not converged
  int iterations = 0;   // iterations until |p - attractor| < tolerance
  double smooth = 0;    // continuous iteration count (see phantoms.cpp); == iterations when not converged
};

struct Basins {
  Grid grid;                                   // spans [-range, range]^3 of phase space
  double range = 2;                            // half the side of the phase-space box
  double damping = 1;                          // Newton step factor h in (0, 1]
  int max_iterations = 32;
  double tolerance = 1e-6;                     // convergence radius around an attractor
  double ball = 0;                             // radius (world units) of the attractor marks; 0 = 2 voxels
  std::string parameters;  // canonical "key=value,..."
  std::vector<Eigen::Vector3d> attractors;     // fixed points of T; label i+1 for the basin of i,
                                               // label n+1+i for the ball around attractor i

  // One application of the map; false where it is undefined (|det J| tiny).
  bool step(Eigen::Vector3d& p) const;
  BasinResult iterate(const Eigen::Vector3d& start) const;
  // Label of a voxel (basin label, or attractor-mark label inside a ball), and its scalar
  // value: 1 inside an attractor mark, else 1 - smooth/max_iterations for converged starts
  // (fast convergence near an attractor is bright, slow convergence near basin boundaries is
  // dark), 0 where it does not converge.
  std::uint16_t label_at(const Eigen::Vector3d& p) const;
  double value_at(const Eigen::Vector3d& p) const;
  int attractor_count() const { return int(attractors.size()); }
  std::uint16_t basin_label(int attractor) const { return std::uint16_t(attractor + 1); }
  std::uint16_t attractor_label(int attractor) const { return std::uint16_t(attractors.size() + 1 + attractor); }
  double ball_radius() const;
};
Basins basins_from_params(const ProceduralParams& params, const std::string& name = "basins",
                          const std::string& where = "");

}  // namespace fcv
