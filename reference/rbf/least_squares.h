// RBF weights and bias by linear least squares (seed paper §4: "the individual RBF weight and
// global bias are computed by minimizing the sum squared error for all data points"), for fixed
// centres and widths:
//
//   minimise Σ_p (w0 + Σ_i w_i φ_i(x_p) − v_p)²
//
// through the normal equations A y = b, A = Φᵀ Φ, Φ: points × (1 + M), column 0 the bias' ones,
// column 1 + i the truncated basis function i (φ < cutoff dropped, as in the encoder's sums).
// The encoder only appends RBFs, so A and b are kept between rounds and only the new columns
// are computed: one column costs Σ over the points it reaches of the RBFs reaching each point.
//
// Crowded centres make A ill-conditioned, so the solve is regularized and says so: A is scaled
// to unit diagonal, its reciprocal condition number is estimated (LDLT rcond), and while it is
// below `min_rcond` a Tikhonov term λI is added, λ growing ×100 from 1e-12 (up to 1e-2).
#pragma once
#include "reference/rbf/point_bins.h"
#include "reference/rbf/rbf_model.h"

#include <Eigen/Core>

#include <vector>

namespace fcv::rbf {

struct WeightSolution {
  double bias = 0;
  std::vector<double> weights;
  double rcond = 1;        // of the scaled normal matrix as solved (with the ridge)
  double rcond_plain = 1;  // with the minimal ridge 1e-12: below min_rcond means ill-conditioned
  double ridge = 0;        // λ used (relative to the unit diagonal)
  double sse = 0;          // Σ_p (f(x_p) − v_p)² over the fit points, truncated basis
  bool ill_conditioned() const { return ridge > 1e-12; }
};

struct WeightSolveSettings {
  double basis_cutoff = 1e-7;  // φ below this is treated as 0 (Gaussians: beyond 5.7 σ)
  double min_rcond = 1e-10;
  int threads = 0;
};

class NormalEquations {
 public:
  // The fit points; `bins` must be built on `positions`. All three must outlive this object.
  NormalEquations(const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& values,
                  const PointBins& bins, const WeightSolveSettings& settings);

  // Brings A and b up to date with `model`: RBFs [0, first_changed) are as at the last update
  // (same centres and widths), the others are new or changed and get their columns computed.
  // Deterministic for any thread count (one task per column, fixed summation order).
  void update(const Model& model, std::size_t first_changed);

  // Weights and bias minimising the squared error for the model of the last update.
  WeightSolution solve() const;

 private:
  const std::vector<Eigen::Vector3d>& positions_;
  const std::vector<double>& values_;
  const PointBins& bins_;
  WeightSolveSettings settings_;
  double sum_v2_ = 0;
  Eigen::MatrixXd a_;
  Eigen::VectorXd b_;
};

}  // namespace fcv::rbf
