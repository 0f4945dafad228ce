#include "reference/rbf/least_squares.h"

#include "core/parallel.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>

namespace fcv::rbf {

NormalEquations::NormalEquations(const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& values,
                                 const PointBins& bins, const WeightSolveSettings& settings)
    : positions_(positions), values_(values), bins_(bins), settings_(settings) {
  a_ = Eigen::MatrixXd::Constant(1, 1, double(values.size()));
  double sum_v = 0;
  for (double v : values) sum_v += v, sum_v2_ += v * v;
  b_ = Eigen::VectorXd::Constant(1, sum_v);
}

void NormalEquations::update(const Model& model, std::size_t first_changed) {
  const auto m = Eigen::Index(model.size());
  const auto kept = Eigen::Index(std::min<std::size_t>(first_changed, std::size_t(a_.rows() - 1)));
  a_.conservativeResize(m + 1, m + 1);
  b_.conservativeResize(m + 1);
  a_.rightCols(m - kept).setZero();
  a_.bottomRows(m - kept).setZero();

  std::vector<double> radius(model.size());
  for (std::size_t i = 0; i < model.size(); ++i) radius[i] = influence_radius(model.basis, 1.0, model.widths[i], settings_.basis_cutoff);
  const auto balls = bins_.balls_per_bin(model.centers, radius);
  auto phi = [&](std::size_t i, const Eigen::Vector3d& x, double& value) {
    const double d2 = (x - model.centers[i]).squaredNorm();
    if (d2 > radius[i] * radius[i]) return false;
    value = radial_basis(model.basis, d2 / (model.widths[i] * model.widths[i])).value;
    return true;
  };

  // Column 1 + j: Σ_p φ_j(p) · (1, φ_0(p), ..., φ_{M-1}(p)) over the points j reaches.
  parallel_for(std::size_t(kept), model.size(), settings_.threads, [&](std::size_t j) {
    double* column = a_.col(Eigen::Index(j) + 1).data();
    double bj = 0;
    bins_.for_each_in_ball(model.centers[j], radius[j], [&](std::uint32_t p, std::size_t bin) {
      double phi_j;
      if (!phi(j, positions_[p], phi_j)) return;
      column[0] += phi_j;
      for (std::size_t k = balls.offsets[bin]; k < balls.offsets[bin + 1]; ++k) {
        const std::uint32_t i = balls.list[k];
        double phi_i;
        if (phi(i, positions_[p], phi_i)) column[i + 1] += phi_j * phi_i;
      }
      bj += phi_j * values_[p];
    });
    b_[Eigen::Index(j) + 1] = bj;
  });
  // Mirror the new columns into the rows of the kept ones (and the bias row).
  for (Eigen::Index j = kept + 1; j <= m; ++j) a_.row(j).head(kept + 1) = a_.col(j).head(kept + 1).transpose();
}

WeightSolution NormalEquations::solve() const {
  const Eigen::Index n = a_.rows();
  WeightSolution out;
  // Jacobi scaling: Â = D A D with unit diagonal; an RBF reaching no fit point gets weight 0.
  Eigen::VectorXd scale(n);
  for (Eigen::Index i = 0; i < n; ++i) scale[i] = a_(i, i) > 0 ? 1.0 / std::sqrt(a_(i, i)) : 0.0;
  const Eigen::MatrixXd scaled = scale.asDiagonal() * a_ * scale.asDiagonal();
  const Eigen::VectorXd rhs = scale.cwiseProduct(b_);

  Eigen::LDLT<Eigen::MatrixXd> ldlt;
  for (double ridge = 1e-12;; ridge *= 100) {
    Eigen::MatrixXd regularized = scaled;
    regularized.diagonal().array() += ridge;
    for (Eigen::Index i = 0; i < n; ++i)
      if (scale[i] == 0) regularized(i, i) = 1.0;
    ldlt.compute(regularized);
    out.rcond = ldlt.info() == Eigen::Success ? ldlt.rcond() : 0.0;
    out.ridge = ridge;
    if (ridge == 1e-12) out.rcond_plain = out.rcond;
    if (out.rcond >= settings_.min_rcond || ridge >= 1e-2) break;
  }
  const Eigen::VectorXd y = scale.cwiseProduct(ldlt.solve(rhs));
  out.bias = y[0];
  out.weights.assign(y.data() + 1, y.data() + n);
  // ‖Φy − v‖² = vᵀv − 2 yᵀb + yᵀAy
  out.sse = std::max(0.0, sum_v2_ - 2 * y.dot(b_) + y.dot(a_ * y));
  return out;
}

}  // namespace fcv::rbf
