// Analytic side of the procedural data sets: parameter parsing, exact geometry of the
// ellipsoid phantoms, the Gaussian blob, the ramp, the Marschner-Lobb signal and the basins
// of attraction of a 3D Newton map (datasets/phantoms.h).
#include "datasets/phantoms.h"

#include "datasets/param_reader.h"

#include "core/error.h"

#include <Eigen/Dense>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <set>

namespace fcv {

namespace {

constexpr double kPi = 3.14159265358979323846;


}  // namespace

// "gaussian-blob" when `where` is empty or is the data set reference itself ("gaussian-blob" or
// "gaussian-blob:size=0", as the registry passes it), else "<where>: gaussian-blob".
std::string procedural_error_prefix(const std::string& where, const std::string& name) {
  if (where.empty() || where == name || where.rfind(name + ":", 0) == 0) return name;
  return where + ": " + name;
}

namespace {

Grid cube_grid(int n, double spacing) {
  Grid g;
  g.dims = {n, n, n};
  g.spacing = Eigen::Vector3d::Constant(spacing);
  return g;
}

constexpr long kMinSize = 2, kMaxSize = 1024;

}  // namespace

// ---------------------------------------------------------------------------------------------
// Ellipsoid phantoms

double Ellipsoid::implicit(const Eigen::Vector3d& p) const {
  return (p - centre).cwiseQuotient(semi_axes).squaredNorm() - 1.0;
}

double Ellipsoid::volume() const { return 4.0 / 3.0 * kPi * semi_axes.prod(); }

int Phantom::shape_at(const Eigen::Vector3d& p) const {
  for (int s = int(shapes.size()) - 1; s >= 0; --s)
    if (shapes[std::size_t(s)].contains(p)) return s;
  return -1;
}

double Phantom::density_at(const Eigen::Vector3d& p) const {
  const int s = shape_at(p);
  return s < 0 ? 0.0 : shapes[std::size_t(s)].density;
}

std::uint16_t Phantom::label_at(const Eigen::Vector3d& p) const {
  const int s = shape_at(p);
  return s < 0 ? 0 : shapes[std::size_t(s)].label;
}

Phantom phantom_from_params(const ProceduralParams& params, const std::string& name, const std::string& where) {
  ParamReader r(params, name, where);
  Phantom ph;
  const int n = int(r.integer("size", 64, kMinSize, kMaxSize));
  ph.preset = r.choice("preset", "three", {"three", "nested", "thin", "shell"});
  ph.supersampling = int(r.integer("aa", 1, 1, 8));
  // Only the thin presets have a thickness (the others' canonical parameters stay as they were).
  const bool thin = ph.preset == "thin" || ph.preset == "shell";
  const double thickness = thin ? r.number("thickness", ph.preset == "thin" ? 1.2 : 1.0, 0.1, 16) : 0.0;
  ph.parameters = r.finish();
  ph.grid = cube_grid(n, 1.0);
  const double h = 0.5 * ph.grid.extent().minCoeff();  // half the shortest side
  auto shape = [&](Eigen::Vector3d c, Eigen::Vector3d a, double density, int label) {
    ph.shapes.push_back({c * h, a * h, density, std::uint16_t(label)});
  };
  if (ph.preset == "three") {
    shape({-0.45, -0.35, 0.05}, {0.32, 0.32, 0.32}, 1.0, 1);
    shape({0.42, -0.28, -0.1}, {0.38, 0.22, 0.3}, 0.6, 2);
    shape({0.0, 0.5, 0.2}, {0.24, 0.24, 0.24}, 0.3, 3);
  } else if (ph.preset == "nested") {
    shape({0, 0, 0}, {0.8, 0.8, 0.8}, 0.3, 1);
    shape({0, 0, 0}, {0.5, 0.5, 0.5}, 0.6, 2);
    shape({0.1, -0.05, 0.08}, {0.2, 0.2, 0.2}, 1.0, 3);
  } else if (ph.preset == "thin") {  // thickness in voxels (default 1.2), independent of the size
    const double t = 0.5 * thickness;
    ph.shapes.push_back({Eigen::Vector3d(0, 0, -0.3 * h), Eigen::Vector3d(0.75 * h, 0.75 * h, t), 1.0, 1});
    ph.shapes.push_back({Eigen::Vector3d(0, 0.1 * h, 0.35 * h), Eigen::Vector3d(0.85 * h, t, t), 0.5, 2});
  } else {  // shell: a spherical shell and a plate inside it, both `thickness` voxels thick
    const double t = 0.5 * thickness, radius = 0.7 * h;
    ph.shapes.push_back({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d::Constant(radius + t), 1.0, 1});
    ph.shapes.push_back({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d::Constant(radius - t), 0.0, 0});  // the hollow
    ph.shapes.push_back({Eigen::Vector3d(0, 0, 0.1 * h), Eigen::Vector3d(0.55 * h, 0.55 * h, t), 0.5, 2});
  }
  return ph;
}

bool intersect_ellipsoid(const Ellipsoid& e, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double& t0,
                         double& t1) {
  // In the frame where the ellipsoid is the unit sphere: |o' + t d'|^2 = 1 with
  // o' = (origin - c) / a, d' = dir / a (component-wise); t is unchanged by the scaling.
  const Eigen::Vector3d o = (origin - e.centre).cwiseQuotient(e.semi_axes);
  const Eigen::Vector3d d = dir.cwiseQuotient(e.semi_axes);
  const double A = d.squaredNorm(), B = o.dot(d), C = o.squaredNorm() - 1.0;
  if (A <= 0) return false;
  const double disc = B * B - A * C;
  if (disc <= 0) return false;
  // Numerically stable roots (no cancellation between -B and sqrt(disc)).
  const double q = -(B + std::copysign(std::sqrt(disc), B));
  double ta = q / A, tb = q != 0 ? C / q : -ta;
  if (ta > tb) std::swap(ta, tb);
  t0 = ta;
  t1 = tb;
  return true;
}

double chord_length(const Ellipsoid& e, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_min,
                    double t_max) {
  double t0, t1;
  if (!intersect_ellipsoid(e, origin, dir, t0, t1)) return 0.0;
  const double lo = std::max(t0, t_min), hi = std::min(t1, t_max);
  return hi > lo ? (hi - lo) * dir.norm() : 0.0;
}

double chord_length(const Ellipsoid& e, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  return chord_length(e, origin, dir, -inf, inf);
}

namespace {

// Eberly 2013, "Distance from a point to an ellipse, an ellipsoid, or a hyperellipsoid":
// for a point y in the first octant outside the degenerate cases, the closest point is
// x_i = r_i y_i / (s + r_i) with r_i = (e_i / e_last)^2 and s the unique root of
// G(s) = sum (r_i z_i / (s + r_i))^2 - 1, z_i = y_i / e_i, bracketed in [z_last - 1, |r z| - 1].
double robust_length(double a, double b, double c = 0) {
  const double m = std::max({std::abs(a), std::abs(b), std::abs(c)});
  if (m == 0) return 0;
  return m * std::sqrt((a / m) * (a / m) + (b / m) * (b / m) + (c / m) * (c / m));
}

double root_bisect(const double* r, const double* z, int n, double g) {
  double nr[3];
  for (int i = 0; i < n; ++i) nr[i] = r[i] * z[i];
  double s0 = z[n - 1] - 1;
  double s1 = g < 0 ? 0 : (n == 2 ? robust_length(nr[0], z[1]) : robust_length(nr[0], nr[1], z[2])) - 1;
  double s = 0;
  for (int it = 0; it < 2200; ++it) {
    s = 0.5 * (s0 + s1);
    if (s == s0 || s == s1) break;
    double sum = 0;
    for (int i = 0; i < n; ++i) {
      const double ratio = nr[i] / (s + r[i]);
      sum += ratio * ratio;
    }
    const double gs = sum - 1;
    if (gs > 0) s0 = s;
    else if (gs < 0) s1 = s;
    else break;
  }
  return s;
}

// Ellipse with semi-axes e0 >= e1 > 0, point (y0, y1) with y0, y1 >= 0.
void closest_on_ellipse(double e0, double e1, double y0, double y1, double& x0, double& x1) {
  if (y1 > 0) {
    if (y0 > 0) {
      const double z[2] = {y0 / e0, y1 / e1};
      const double g = z[0] * z[0] + z[1] * z[1] - 1;
      if (g != 0) {
        const double r[2] = {(e0 / e1) * (e0 / e1), 1.0};
        const double s = root_bisect(r, z, 2, g);
        x0 = r[0] * y0 / (s + r[0]);
        x1 = y1 / (s + 1);
      } else {
        x0 = y0;
        x1 = y1;
      }
    } else {
      x0 = 0;
      x1 = e1;
    }
  } else {
    const double numer0 = e0 * y0, denom0 = e0 * e0 - e1 * e1;
    if (numer0 < denom0) {
      const double xde0 = numer0 / denom0;
      x0 = e0 * xde0;
      x1 = e1 * std::sqrt(std::max(0.0, 1 - xde0 * xde0));
    } else {
      x0 = e0;
      x1 = 0;
    }
  }
}

// Ellipsoid with semi-axes e0 >= e1 >= e2 > 0, point y with y_i >= 0.
void closest_on_ellipsoid(const double e[3], const double y[3], double x[3]) {
  if (y[2] > 0) {
    if (y[1] > 0) {
      if (y[0] > 0) {
        const double z[3] = {y[0] / e[0], y[1] / e[1], y[2] / e[2]};
        const double g = z[0] * z[0] + z[1] * z[1] + z[2] * z[2] - 1;
        if (g != 0) {
          const double r[3] = {(e[0] / e[2]) * (e[0] / e[2]), (e[1] / e[2]) * (e[1] / e[2]), 1.0};
          const double s = root_bisect(r, z, 3, g);
          for (int i = 0; i < 3; ++i) x[i] = r[i] * y[i] / (s + r[i]);
        } else {
          for (int i = 0; i < 3; ++i) x[i] = y[i];
        }
      } else {
        x[0] = 0;
        closest_on_ellipse(e[1], e[2], y[1], y[2], x[1], x[2]);
      }
    } else if (y[0] > 0) {
      x[1] = 0;
      closest_on_ellipse(e[0], e[2], y[0], y[2], x[0], x[2]);
    } else {
      x[0] = x[1] = 0;
      x[2] = e[2];
    }
  } else {
    const double denom0 = e[0] * e[0] - e[2] * e[2], denom1 = e[1] * e[1] - e[2] * e[2];
    const double numer0 = e[0] * y[0], numer1 = e[1] * y[1];
    if (numer0 < denom0 && numer1 < denom1) {
      const double xde0 = numer0 / denom0, xde1 = numer1 / denom1;
      const double discr = 1 - xde0 * xde0 - xde1 * xde1;
      if (discr > 0) {
        x[0] = e[0] * xde0;
        x[1] = e[1] * xde1;
        x[2] = e[2] * std::sqrt(discr);
        return;
      }
    }
    x[2] = 0;
    closest_on_ellipse(e[0], e[1], y[0], y[1], x[0], x[1]);
  }
}

}  // namespace

Eigen::Vector3d closest_surface_point(const Ellipsoid& el, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = p - el.centre;
  const Eigen::Vector3d& a = el.semi_axes;
  if (a.x() == a.y() && a.y() == a.z()) {  // sphere: radial projection
    const double len = q.norm();
    if (len == 0) return el.centre + Eigen::Vector3d(0, 0, a.z());
    return el.centre + q * (a.x() / len);
  }
  // Sort the axes by decreasing semi-axis, solve in the first octant, then undo both.
  int order[3] = {0, 1, 2};
  std::stable_sort(order, order + 3, [&](int i, int j) { return a[i] > a[j]; });
  double e[3], y[3], x[3];
  for (int i = 0; i < 3; ++i) {
    e[i] = a[order[i]];
    y[i] = std::abs(q[order[i]]);
  }
  closest_on_ellipsoid(e, y, x);
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) out[order[i]] = std::copysign(x[i], q[order[i]]);
  return el.centre + out;
}

double surface_distance(const Ellipsoid& e, const Eigen::Vector3d& p) {
  const double d = (p - closest_surface_point(e, p)).norm();
  return e.implicit(p) < 0 ? -d : d;
}

Eigen::Vector3d surface_normal(const Ellipsoid& e, const Eigen::Vector3d& p) {
  const Eigen::Vector3d x = closest_surface_point(e, p) - e.centre;
  return x.cwiseQuotient(e.semi_axes.cwiseProduct(e.semi_axes)).normalized();
}

// ---------------------------------------------------------------------------------------------
// Gaussian blob

double GaussianBlob::value(const Eigen::Vector3d& p) const {
  return amplitude * std::exp(-(p - centre).squaredNorm() / (2 * sigma * sigma));
}

Eigen::Vector3d GaussianBlob::gradient(const Eigen::Vector3d& p) const {
  return -(p - centre) / (sigma * sigma) * value(p);
}

double GaussianBlob::max_voxel_value() const {
  // The Gaussian is separable and falls off monotonically on every axis, so the largest voxel
  // value is at the voxel whose every coordinate is nearest to the centre's.
  const Eigen::Vector3d ijk = grid.centred_to_index(centre);
  Eigen::Vector3d nearest;
  for (int a = 0; a < 3; ++a) nearest[a] = std::clamp(std::round(ijk[a]), 0.0, double(grid.dims[a] - 1));
  return value(grid.index_to_centred(nearest));
}

GaussianBlob gaussian_blob_from_params(const ProceduralParams& params, const std::string& where) {
  ParamReader r(params, "gaussian-blob", where);
  GaussianBlob b;
  const int n = int(r.integer("size", 64, kMinSize, kMaxSize));
  b.sigma = r.number("sigma", 8, 0, 1e6, true);
  b.amplitude = r.number("amplitude", 1, 0, 1e6, true);
  b.centre.x() = r.number("cx", 0, -1e6, 1e6);
  b.centre.y() = r.number("cy", 0, -1e6, 1e6);
  b.centre.z() = r.number("cz", 0, -1e6, 1e6);
  b.parameters = r.finish();
  b.grid = cube_grid(n, 1.0);
  return b;
}

// ---------------------------------------------------------------------------------------------
// Ramp

Ramp ramp_from_params(const ProceduralParams& params, const std::string& where) {
  ParamReader r(params, "ramp", where);
  Ramp ramp;
  const int n = int(r.integer("size", 32, kMinSize, kMaxSize));
  ramp.a = r.number("a", 1, -1e6, 1e6);
  ramp.b = r.number("b", 0.5, -1e6, 1e6);
  ramp.c = r.number("c", 0.25, -1e6, 1e6);
  ramp.d = r.number("d", 0, -1e6, 1e6);
  ramp.parameters = r.finish();
  ramp.grid = cube_grid(n, 1.0);
  return ramp;
}

// ---------------------------------------------------------------------------------------------
// Marschner-Lobb (Visualization 1994)

double MarschnerLobb::value(const Eigen::Vector3d& p) const {
  const double r = std::hypot(p.x(), p.y());
  const double rho = std::cos(2 * kPi * fm * std::cos(kPi * r / 2));
  return (1 - std::sin(kPi * p.z() / 2) + alpha * (1 + rho)) / (2 * (1 + alpha));
}

Eigen::Vector3d MarschnerLobb::gradient(const Eigen::Vector3d& p) const {
  const double r = std::hypot(p.x(), p.y());
  const double k = 1.0 / (2 * (1 + alpha));
  // d rho / dr = pi^2 fM sin(pi r / 2) sin(2 pi fM cos(pi r / 2)); divided by r for x/r, y/r
  // (the limit at r = 0 uses sin(pi r / 2) / r -> pi / 2).
  const double sin_over_r = r > 1e-12 ? std::sin(kPi * r / 2) / r : kPi / 2;
  const double drho_over_r = kPi * kPi * fm * sin_over_r * std::sin(2 * kPi * fm * std::cos(kPi * r / 2));
  return {k * alpha * drho_over_r * p.x(), k * alpha * drho_over_r * p.y(), -k * (kPi / 2) * std::cos(kPi * p.z() / 2)};
}

MarschnerLobb marschner_lobb_from_params(const ProceduralParams& params, const std::string& where) {
  ParamReader r(params, "marschner-lobb", where);
  MarschnerLobb ml;
  const int n = int(r.integer("size", 41, kMinSize, kMaxSize));
  ml.fm = r.number("fm", 6, 0, 1e3);
  ml.alpha = r.number("alpha", 0.25, 0, 1e3);
  ml.parameters = r.finish();
  ml.grid = cube_grid(n, 2.0 / (n - 1));  // exactly [-1, 1]^3
  return ml;
}

// ---------------------------------------------------------------------------------------------
// Basins of attraction (thesis §2.4.2).
//
// The thesis studies discrete dynamical systems x_{t+1} = T(x_t) in 3D — a triopoly game of
// three competing producers and a non-invertible quadratic map — and renders the basins of
// attraction (the sets of starting points converging to each attractor) together with the
// attractors nested inside them (Fig. 2.9: basins by DVR, attractors by MIP). Neither map's
// parameter set is given in the text, so this generator uses a map whose attractors are known
// exactly and whose basins still have the fractal boundaries the thesis describes: Newton's
// method for the critical points of phi(p) = xyz - |p|^2 / 2,
//   F(p) = grad phi = (yz - x, zx - y, xy - z),
//   J(p) = [[-1, z, y], [z, -1, x], [y, x, -1]],  det J = x^2 + y^2 + z^2 + 2xyz - 1,
//   T(p) = p - h J(p)^-1 F(p)   (damping h in (0, 1]; h = 1 is the pure Newton map).
// F = 0 at the origin and at the four tetrahedron vertices with x^2 = y^2 = z^2 = 1 and
// xyz = 1; det J is -1 and 4 there, so all five are attracting fixed points of T (super-
// attracting for h = 1). T is undefined on Cayley's nodal cubic det J = 0, a surface of the
// kind the thesis calls critical; starting points near it are thrown far away and the basins'
// boundaries interleave fractally around it. The Newton map of the dominant quadratic part
// halves |p| far away, so almost every start in the box converges.

bool Basins::step(Eigen::Vector3d& p) const {
  const double x = p.x(), y = p.y(), z = p.z();
  const Eigen::Vector3d F(y * z - x, z * x - y, x * y - z);
  Eigen::Matrix3d J;
  J << -1, z, y, z, -1, x, y, x, -1;
  const double det = x * x + y * y + z * z + 2 * x * y * z - 1;
  if (!(std::abs(det) > 1e-12 * std::max(1.0, p.squaredNorm()))) return false;
  // Adjugate / det (J is symmetric): exact enough and branch-free.
  Eigen::Matrix3d adj;
  adj << 1 - x * x, x * y + z, x * z + y,
         x * y + z, 1 - y * y, y * z + x,
         x * z + y, y * z + x, 1 - z * z;
  p -= damping * (adj * F) / det;
  return std::isfinite(p.squaredNorm());
}

BasinResult Basins::iterate(const Eigen::Vector3d& start) const {
  BasinResult res;
  Eigen::Vector3d p = start;
  const double log_tol = -std::log(tolerance);
  double prev_log = 0;  // -log(distance to the nearest attractor) before this step
  for (int n = 0; n <= max_iterations; ++n) {
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int a = 0; a < int(attractors.size()); ++a) {
      const double d = (p - attractors[std::size_t(a)]).norm();
      if (d < best_d) {
        best_d = d;
        best = a;
      }
    }
    const double cur_log = -std::log(std::max(best_d, 1e-300));
    if (best_d < tolerance) {
      res.attractor = best;
      res.iterations = n;
      // Continuous iteration count: interpolate, in log distance, where between the last two
      // iterates the orbit crossed the tolerance sphere (removes the terraces of integer counts).
      double frac = 0;
      if (n > 0 && cur_log > prev_log) frac = std::clamp((cur_log - log_tol) / (cur_log - prev_log), 0.0, 1.0);
      res.smooth = n - frac;
      return res;
    }
    prev_log = cur_log;
    if (n == max_iterations || !step(p) || p.squaredNorm() > 1e24) break;
  }
  res.iterations = max_iterations;
  res.smooth = max_iterations;
  return res;
}

double Basins::ball_radius() const { return ball > 0 ? ball : 2.0 * grid.spacing.maxCoeff(); }

std::uint16_t Basins::label_at(const Eigen::Vector3d& p) const {
  const double r = ball_radius();
  for (int a = 0; a < attractor_count(); ++a)
    if ((p - attractors[std::size_t(a)]).norm() <= r) return attractor_label(a);
  const BasinResult b = iterate(p);
  return b.attractor < 0 ? 0 : basin_label(b.attractor);
}

double Basins::value_at(const Eigen::Vector3d& p) const {
  const double r = ball_radius();
  for (const auto& a : attractors)
    if ((p - a).norm() <= r) return 1.0;
  const BasinResult b = iterate(p);
  return b.attractor < 0 ? 0.0 : 1.0 - b.smooth / max_iterations;
}

Basins basins_from_params(const ProceduralParams& params, const std::string& name, const std::string& where) {
  ParamReader r(params, name, where);
  Basins b;
  const int n = int(r.integer("size", 64, kMinSize, kMaxSize));
  b.range = r.number("range", 2, 0, 1e3, true);
  b.damping = r.number("damping", 1, 0, 1, true);
  b.max_iterations = int(r.integer("iterations", 32, 1, 100000));
  b.tolerance = r.number("tolerance", 1e-6, 0, 0.1, true);
  b.ball = r.number("ball", 0, 0, 1e3);
  b.parameters = r.finish();
  b.grid = cube_grid(n, 2 * b.range / (n - 1));  // exactly [-range, range]^3
  b.attractors = {{0, 0, 0}, {1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  return b;
}

}  // namespace fcv
