// Width of one new RBF by Levenberg–Marquardt (seed paper §4: "the RBF width is determined by
// a hybrid gradient-descent nonlinear optimization technique (Levenberg–Marquardt method)",
// cost = mean squared error). The fit is local: the new RBF at a fixed centre μ is fitted to
// the current residual r_p of the points around it,
//
//   minimise Σ_p (w · φ(‖x_p − μ‖²/σ²) + c − r_p)²   over (ln σ, w, c),
//
// where the offset c absorbs what the RBF should not explain (the other RBFs' and the bias'
// share, re-solved afterwards by least squares). σ = exp(ln σ) keeps widths positive.
// Uses Eigen's unsupported NonLinearOptimization LevenbergMarquardt with an analytic Jacobian.
#pragma once
#include "reference/rbf/rbf_model.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace fcv::rbf {

struct WidthFit {
  double width = 0;       // the LM result; if LM was rejected, the best width of a coarse scan around the initial one
  double weight = 0;      // the local weight w at that width (a starting value; LS re-solves it)
  bool accepted = false;  // false: LM failed (see `failure`) and the scan's width was kept
  std::string failure;    // why LM was rejected: "status ...", "not finite", "width outside [a, b]", "no improvement"
  double sse_initial = 0;  // local squared error at the initial width (w, c solved linearly)
  double sse_final = 0;    // at the accepted width
};

// `offsets` are x_p − μ; `residuals` r_p. Widths are confined to [min_width, max_width].
WidthFit fit_width(Basis basis, const std::vector<Eigen::Vector3d>& offsets, const std::vector<double>& residuals,
                   double initial_width, double min_width, double max_width);

}  // namespace fcv::rbf
