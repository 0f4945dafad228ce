// RBF encoding of a scalar field (seed paper §4): greedy rounds that add RBFs where the error is
// largest until the user's error criterion holds.
//
// Each round, with the current model f and residual r = v − f at every input point:
//  1. the k clusters with the largest squared error Σ r² are split in two by PCA (the plane
//     through their |r|-weighted mean, normal to the principal axis of the |r|-weighted
//     positions); the k children with the largest error each get a new centre: the
//     value-weighted mean of the child's dominant residual lobe ("mean"), or its maximum-error
//     point ("max-error") — the paper's two choices, "value" being the residual the RBF is to
//     explain;
//  2. each new width by Levenberg–Marquardt on the squared error of the local residual
//     (width_fit.h), rejected and reported when LM fails;
//  3. all weights and the bias by regularized linear least squares (least_squares.h) on a fit
//     sample (every point, or a seeded random subset of max_fit_points);
//  3b. back-fitting: the widths of this and the previous round's RBFs by LM once more,
//     against what the whole model leaves around each one (its own share added back), and the
//     weights again; kept if the fitted error drops;
//  4. the error is measured at every input point (truncated sums); k is chosen from the
//     error-vs-count trajectory so that the count needed for the tolerance is not overshot by
//     much (at most ~2% + 1 RBFs).
// The encoder stops at the first model whose full-sum error (Model::evaluate) meets the
// tolerance (on the relative RMS error by default, or on the mean |error| that the paper's
// results quote: criterion "mean"), or at max_rbfs, or when 5 rounds in a row bring no improvement.
// Results do not depend on the thread count or on the order of the input points (they are
// sorted canonically first); the seed only picks the fit sample.
#pragma once
#include "reference/rbf/rbf_model.h"
#include "reference/rbf/scalar_points.h"
#include "core/json_fields.h"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace fcv::rbf {

enum class CentrePlacement { WeightedMean, MaxError };
const char* to_string(CentrePlacement c);  // "mean", "max-error"
CentrePlacement parse_centre_placement(const std::string& name, const std::string& where);

// The error measure the tolerance bounds: relative RMS (CONTRACT.md) or relative mean |error|.
enum class ErrorMeasure { Rms, Mean };
const char* to_string(ErrorMeasure m);  // "rms", "mean"
ErrorMeasure parse_error_measure(const std::string& name, const std::string& where);
double measured(const RelativeError& e, ErrorMeasure m);

// One line of the error-vs-count trajectory: the model after a round (round 0: bias only).
struct RoundReport {
  int round = 0;
  std::size_t rbfs = 0;
  RelativeError error;       // at every input point (truncated sums: φ < 1e-7 omitted)
  double seconds = 0;        // since the encoder started
  std::size_t added = 0;     // RBFs added this round
  std::size_t lm_rejected = 0;  // of those, widths whose LM fit was rejected (kept the scan's width)
  std::string lm_failure;    // the first rejection's reason
  bool refined = false;      // the back-fitted widths were kept (step 4)
  double rcond = 1;          // least-squares normal matrix, as solved
  double ridge = 0;          // Tikhonov λ the solve needed (> 1e-12: ill-conditioned)
};

struct EncoderOptions {
  double tolerance = 0.02;                 // relative error over the value range, of `criterion`
  ErrorMeasure criterion = ErrorMeasure::Rms;
  std::optional<double> max_error;         // optional relative max-error criterion
  std::size_t max_rbfs = 2000;
  std::uint64_t seed = 1;
  int threads = 0;
  CentrePlacement centres = CentrePlacement::MaxError;
  Basis basis = Basis::Gaussian;
  // Widest σ allowed, as a fraction of the input's bounding-box diagonal: narrower RBFs reach
  // fewer octree cells (accelerated/rbf), at the price of more RBFs for the same error.
  double max_width = 1.0;
  std::size_t max_fit_points = 1 << 19;    // least-squares sample size (more points: a seeded random subset)
  std::function<void(const RoundReport&)> progress;  // called after every round

  // InputError naming the option: tolerance ≤ 0, max_rbfs 0, max_error ≤ 0, ...
  void validate() const;
  // The basis and what it needs: the IMQ reaches every point, so its least-squares columns
  // cost points × RBFs each and it fits on a 16384-point sample.
  void set_basis(Basis b);
};

// Encoder options from a scene's or suite case's fields (scenes/rbf/README.md): "tolerance"
// (required), "criterion", "max_rbfs", "max_error", "centres", "basis", "seed", "max_width".
EncoderOptions encoder_options_from(const JsonFields& f);

struct EncodeResult {
  Model model;                     // input, error (full sums), extra["trajectory"], extra["encoder"]
  std::vector<RoundReport> trajectory;
  bool tolerance_met = false;
  std::string stop_reason;         // "tolerance met", "max-rbfs reached", "no improvement in 5 rounds"
  double seconds = 0;
  std::size_t lm_rejected = 0;     // over all rounds
};

EncodeResult encode(const ScalarPoints& points, const EncoderOptions& options);

}  // namespace fcv::rbf
