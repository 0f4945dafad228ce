#include "reference/rbf/width_fit.h"

#include <unsupported/Eigen/NonLinearOptimization>

#include <algorithm>
#include <cmath>

namespace fcv::rbf {
namespace {

// Residuals e_p = w φ(t_p) + c − r_p of the local fit, t_p = ‖x_p − μ‖² / σ², parameters (ln σ, w, c).
struct LocalFit {
  using Scalar = double;
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };

  Basis basis;
  std::vector<double> distance2;  // ‖x_p − μ‖²
  const std::vector<double>& residuals;

  int inputs() const { return 3; }
  int values() const { return int(residuals.size()); }

  static double inverse_width2(double log_width) { return std::exp(-2.0 * std::clamp(log_width, -300.0, 300.0)); }

  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& e) const {
    const double inv2 = inverse_width2(x[0]);
    for (std::size_t p = 0; p < residuals.size(); ++p)
      e[Eigen::Index(p)] = x[1] * radial_basis(basis, distance2[p] * inv2).value + x[2] - residuals[p];
    return 0;
  }
  int df(const Eigen::VectorXd& x, Eigen::MatrixXd& jacobian) const {
    const double inv2 = inverse_width2(x[0]);
    for (std::size_t p = 0; p < residuals.size(); ++p) {
      const double t = distance2[p] * inv2;
      const BasisValue b = radial_basis(basis, t);
      const auto row = Eigen::Index(p);
      jacobian(row, 0) = x[1] * t * b.slope;  // ∂φ/∂(ln σ) = t · slope (rbf_model.h)
      jacobian(row, 1) = b.value;
      jacobian(row, 2) = 1.0;
    }
    return 0;
  }

  // Best (w, c) for a fixed width: 2×2 linear least squares. Returns the squared error.
  double solve_linear(double width, double& w, double& c) const {
    const double inv2 = 1.0 / (width * width);
    double sff = 0, sf = 0, sfr = 0, sr = 0;
    const double n = double(residuals.size());
    std::vector<double> phi(residuals.size());
    for (std::size_t p = 0; p < residuals.size(); ++p) {
      phi[p] = radial_basis(basis, distance2[p] * inv2).value;
      sff += phi[p] * phi[p];
      sf += phi[p];
      sfr += phi[p] * residuals[p];
      sr += residuals[p];
    }
    const double det = sff * n - sf * sf;
    if (std::abs(det) > 1e-12 * std::max(sff * n, 1e-300)) {
      w = (sfr * n - sf * sr) / det;
      c = (sff * sr - sf * sfr) / det;
    } else {  // φ is (nearly) constant over the points: the offset alone explains the data
      w = 0;
      c = sr / n;
    }
    double sse = 0;
    for (std::size_t p = 0; p < residuals.size(); ++p) {
      const double e = w * phi[p] + c - residuals[p];
      sse += e * e;
    }
    return sse;
  }
};

}  // namespace

WidthFit fit_width(Basis basis, const std::vector<Eigen::Vector3d>& offsets, const std::vector<double>& residuals,
                   double initial_width, double min_width, double max_width) {
  LocalFit fit{basis, {}, residuals};
  fit.distance2.reserve(offsets.size());
  for (const auto& d : offsets) fit.distance2.push_back(d.squaredNorm());

  WidthFit out;
  double w = 0, c = 0;
  out.width = std::clamp(initial_width, min_width, max_width);
  out.sse_initial = fit.solve_linear(out.width, w, c);
  out.weight = w;
  if (residuals.size() < 3) {
    out.failure = "fewer than 3 points around the centre";
    out.sse_final = out.sse_initial;
    return out;
  }

  // Start LM from the best of a coarse scan around the initial width (it has local minima).
  double start = out.width, best = out.sse_initial;
  for (int k = -3; k <= 3; ++k) {
    const double s = std::clamp(out.width * std::pow(2.0, k), min_width, max_width);
    double ws, cs;
    const double e = fit.solve_linear(s, ws, cs);
    if (e < best) best = e, start = s, w = ws, c = cs;
  }

  Eigen::VectorXd x(3);
  x << std::log(start), w, c;
  Eigen::LevenbergMarquardt<LocalFit> lm(fit);
  lm.parameters.maxfev = 200;
  const auto status = lm.minimize(x);

  const double width = std::exp(x[0]);
  if (status == Eigen::LevenbergMarquardtSpace::ImproperInputParameters || status == Eigen::LevenbergMarquardtSpace::UserAsked) {
    out.failure = "LM status " + std::to_string(int(status));
  } else if (!x.allFinite() || !std::isfinite(width)) {
    out.failure = "LM result is not finite";
  } else if (width < min_width * (1 - 1e-9) || width > max_width * (1 + 1e-9)) {
    out.failure = "LM width " + std::to_string(width) + " outside [" + std::to_string(min_width) + ", " + std::to_string(max_width) + "]";
  }
  if (out.failure.empty()) {
    double wf, cf;
    const double sse = fit.solve_linear(width, wf, cf);
    if (!(sse <= out.sse_initial)) {
      out.failure = "LM did not reduce the local error";
    } else {
      out.width = width;
      out.weight = wf;
      out.sse_final = sse;
      out.accepted = true;
      return out;
    }
  }
  out.width = start;  // LM rejected: keep the best width of the scan
  out.sse_final = fit.solve_linear(start, out.weight, c);
  return out;
}

}  // namespace fcv::rbf
