#include "reference/rbf/encoder.h"

#include "core/error.h"
#include "core/json_fields.h"
#include "core/parallel.h"
#include "reference/rbf/least_squares.h"
#include "reference/rbf/point_bins.h"
#include "reference/rbf/width_fit.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <set>

namespace fcv::rbf {

const char* to_string(CentrePlacement c) { return c == CentrePlacement::WeightedMean ? "mean" : "max-error"; }

CentrePlacement parse_centre_placement(const std::string& name, const std::string& where) {
  if (name == "mean") return CentrePlacement::WeightedMean;
  if (name == "max-error") return CentrePlacement::MaxError;
  fail_input(where, "expected \"mean\" or \"max-error\", got \"" + name + "\"");
}

const char* to_string(ErrorMeasure m) { return m == ErrorMeasure::Mean ? "mean" : "rms"; }

ErrorMeasure parse_error_measure(const std::string& name, const std::string& where) {
  if (name == "rms") return ErrorMeasure::Rms;
  if (name == "mean") return ErrorMeasure::Mean;
  fail_input(where, "expected \"rms\" or \"mean\", got \"" + name + "\"");
}

double measured(const RelativeError& e, ErrorMeasure m) { return m == ErrorMeasure::Mean ? e.mean_rel : e.rms_rel; }

void EncoderOptions::set_basis(Basis b) {
  basis = b;
  if (b == Basis::InverseMultiquadric) max_fit_points = std::min<std::size_t>(max_fit_points, 16384);
}

EncoderOptions encoder_options_from(const JsonFields& f) {
  EncoderOptions o;
  o.tolerance = f.number("tolerance", std::nullopt, 1e-9, 1.0);
  o.criterion = parse_error_measure(f.choice("criterion", {"rms", "mean"}, "rms"), f.field("criterion"));
  o.max_rbfs = std::size_t(f.integer("max_rbfs", long(o.max_rbfs), 1, 1000000));
  if (f.has("max_error")) o.max_error = f.number("max_error", std::nullopt, 1e-9, 1e9);
  o.centres = parse_centre_placement(f.choice("centres", {"mean", "max-error"}, "max-error"), f.field("centres"));
  o.set_basis(parse_basis(f.choice("basis", {"gaussian", "imq"}, "gaussian"), f.field("basis")));
  o.seed = std::uint64_t(f.integer("seed", 1, 0, std::numeric_limits<long>::max()));
  o.max_width = f.number("max_width", 1.0, 1e-6, 1.0);
  return o;
}

void EncoderOptions::validate() const {
  if (!(tolerance > 0) || !std::isfinite(tolerance))
    fail_input("--tolerance", std::string("expected a relative ") + (criterion == ErrorMeasure::Mean ? "mean" : "RMS") +
                                  " error > 0, got " + std::to_string(tolerance));
  if (max_error && (!(*max_error > 0) || !std::isfinite(*max_error)))
    fail_input("--max-error", "expected a relative error > 0, got " + std::to_string(*max_error));
  if (max_rbfs == 0) fail_input("--max-rbfs", "expected at least 1 RBF, got 0");
  if (max_fit_points < 16) fail_input("max_fit_points", "expected at least 16");
  if (!(max_width > 0) || !(max_width <= 1)) fail_input("--max-width", "expected a fraction of the diagonal in (0, 1], got " + std::to_string(max_width));
  if (threads < 0) fail_input("--threads", "expected a number >= 0");
}

namespace {

constexpr double kPointsPerBin = 16;
constexpr int kStallRounds = 5;

using Clock = std::chrono::steady_clock;

// Typical distance between neighbouring points: the side of the cube each point occupies
// in the bounding box (flat axes ignored).
double typical_spacing(const ScalarPoints& pts) {
  const Eigen::Vector3d extent = pts.bounds[1] - pts.bounds[0];
  const double longest = extent.maxCoeff();
  if (!(longest > 0)) return 1.0;
  double volume = 1;
  int axes = 0;
  for (int a = 0; a < 3; ++a)
    if (extent[a] > 1e-9 * longest) volume *= extent[a], ++axes;
  return std::pow(volume / double(pts.size()), 1.0 / axes);
}

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Indices of the least-squares fit sample: all points, or `count` of them drawn with `seed`.
std::vector<std::uint32_t> fit_sample(std::size_t n, std::size_t count, std::uint64_t seed) {
  std::vector<std::uint32_t> index(n);
  std::iota(index.begin(), index.end(), 0u);
  if (n <= count) return index;
  std::uint64_t state = seed;
  for (std::size_t i = 0; i < count; ++i) std::swap(index[i], index[i + splitmix64(state) % (n - i)]);
  index.resize(count);
  std::sort(index.begin(), index.end());
  return index;
}

// The model's sum over the points of `bins`, each basis function cut off where φ < cutoff: the
// same truncated basis the least-squares fit sees (least_squares.h), so that adding RBFs never
// raises the fitted error. Full sums (Model::evaluate) give the errors that are reported.
class TruncatedSum {
 public:
  TruncatedSum(const Model& model, const PointBins& bins, const std::vector<Eigen::Vector3d>& positions, double cutoff)
      : model_(model), positions_(positions), radius_(model.size()) {
    for (std::size_t i = 0; i < model.size(); ++i) radius_[i] = influence_radius(model.basis, 1.0, model.widths[i], cutoff);
    balls_ = bins.balls_per_bin(model.centers, radius_);
  }
  // f at point p, which lies in bin b.
  double at(std::uint32_t p, std::size_t b) const {
    double f = model_.bias;
    for (std::size_t k = balls_.offsets[b]; k < balls_.offsets[b + 1]; ++k) {
      const std::uint32_t i = balls_.list[k];
      const double d2 = (positions_[p] - model_.centers[i]).squaredNorm();
      if (d2 <= radius_[i] * radius_[i])
        f += model_.weights[i] * radial_basis(model_.basis, d2 / (model_.widths[i] * model_.widths[i])).value;
    }
    return f;
  }
  // f at every point, threaded over bins.
  std::vector<double> everywhere(const PointBins& bins, int threads) const {
    std::vector<double> out(positions_.size());
    parallel_for(0, bins.bin_count(), threads, [&](std::size_t b) {
      for (const std::uint32_t* p = bins.begin(b); p != bins.end(b); ++p) out[*p] = at(*p, b);
    });
    return out;
  }

 private:
  const Model& model_;
  const std::vector<Eigen::Vector3d>& positions_;
  std::vector<double> radius_;
  PointBins::BallLists balls_;
};

struct Cluster {
  std::vector<std::uint32_t> points;  // ascending (canonical order)
  double sse = 0;                     // Σ r² over its points
};

// Splits by the plane through the centroid normal to the principal axis of the positions
// (PCA, §4). `second` is empty when the points cannot be separated (all coincide).
std::pair<Cluster, Cluster> split_by_pca(const Cluster& c, const std::vector<Eigen::Vector3d>& positions) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (auto p : c.points) mean += positions[p];
  mean /= double(c.points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (auto p : c.points) {
    const Eigen::Vector3d d = positions[p] - mean;
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d axis = eig.eigenvectors().col(2);  // largest eigenvalue
  std::pair<Cluster, Cluster> out;
  for (auto p : c.points) ((positions[p] - mean).dot(axis) < 0 ? out.first : out.second).points.push_back(p);
  if (out.first.points.empty() || out.second.points.empty()) {
    // Rounding put everything on one side (e.g. two distinct positions): split by order along the axis.
    std::vector<std::uint32_t> sorted = c.points;
    std::stable_sort(sorted.begin(), sorted.end(), [&](auto a, auto b) { return positions[a].dot(axis) < positions[b].dot(axis); });
    const double lo = positions[sorted.front()].dot(axis), hi = positions[sorted.back()].dot(axis);
    out = {};
    if (!(hi > lo)) {
      out.first.points = c.points;
      return out;
    }
    const double middle = 0.5 * (lo + hi);
    for (auto p : c.points) (positions[p].dot(axis) < middle ? out.first : out.second).points.push_back(p);
  }
  return out;
}

// A new centre in a cluster (§4): its maximum-error point, or the value-weighted mean of its
// dominant residual lobe (the points whose residual has the sign of the largest one, weighted
// by |r|). Also an initial width: the |r|-weighted RMS distance of that lobe from the centre,
// per axis. Points that already are centres are not chosen again as maximum-error points.
struct Placement {
  Eigen::Vector3d center;
  double width;
};

Placement place_centre(const Cluster& c, const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& residual,
                       CentrePlacement mode, const std::set<std::array<double, 3>>& taken) {
  auto key = [&](std::uint32_t p) { return std::array<double, 3>{positions[p].x(), positions[p].y(), positions[p].z()}; };
  std::uint32_t worst = c.points.front();
  bool found = false;
  for (auto p : c.points)
    if ((!found || std::abs(residual[p]) > std::abs(residual[worst])) && !taken.count(key(p))) {
      worst = p;
      found = true;
    }
  const double sign = residual[worst] < 0 ? -1.0 : 1.0;
  double mass = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (auto p : c.points) {
    const double w = std::max(0.0, sign * residual[p]);
    mass += w;
    mean += w * positions[p];
  }
  Placement out;
  out.center = (mode == CentrePlacement::MaxError || !(mass > 0)) ? positions[worst] : Eigen::Vector3d(mean / mass);
  double spread = 0;
  for (auto p : c.points) spread += std::max(0.0, sign * residual[p]) * (positions[p] - out.center).squaredNorm();
  out.width = mass > 0 ? std::sqrt(spread / (3.0 * mass)) : 0.0;
  return out;
}

// The points within `reach` of `center` (at most 4096 of them, by a fixed stride) with their bins.
std::vector<std::pair<std::uint32_t, std::size_t>> neighbourhood(const Eigen::Vector3d& center, double reach,
                                                                 const PointBins& bins) {
  constexpr std::size_t kMaxLocalPoints = 4096;
  std::vector<std::pair<std::uint32_t, std::size_t>> near;
  bins.for_each_in_ball(center, reach, [&](std::uint32_t p, std::size_t b) { near.emplace_back(p, b); });
  const std::size_t stride = std::max<std::size_t>(1, (near.size() + kMaxLocalPoints - 1) / kMaxLocalPoints);
  if (stride > 1) {
    std::size_t kept = 0;
    for (std::size_t k = 0; k < near.size(); k += stride) near[kept++] = near[k];
    near.resize(kept);
  }
  return near;
}

// The LM width fit of one RBF at `center` on target(p, bin) over the points within 3 widths of
// it, refitted on a larger neighbourhood when the width grows beyond what it saw.
template <class Target>
WidthFit fit_local_width(Basis basis, const Eigen::Vector3d& center, double width, const std::vector<Eigen::Vector3d>& positions,
                         const PointBins& bins, double min_width, double max_width, Target&& target) {
  width = std::clamp(width, min_width, max_width);
  WidthFit fit;
  for (int attempt = 0; attempt < 3; ++attempt) {
    const double reach = 3.0 * width;
    std::vector<Eigen::Vector3d> offsets;
    std::vector<double> local;
    for (const auto& [p, b] : neighbourhood(center, reach, bins)) {
      offsets.push_back(positions[p] - center);
      local.push_back(target(p, b));
    }
    fit = fit_width(basis, offsets, local, width, min_width, max_width);
    if (!fit.accepted || fit.width <= reach / 2.5 || reach >= 2 * max_width) break;
    width = fit.width;
  }
  return fit;
}

// How many RBFs to add next: predicted from the last two rounds assuming error ∝ M^−α, within
// [max(1, M/50), max(1, M/3)] so that the tolerance is overshot by at most ~2%.
std::size_t next_batch(const std::vector<RoundReport>& trajectory, const EncoderOptions& opt) {
  const RoundReport& now = trajectory.back();
  const std::size_t m = now.rbfs;
  const std::size_t lo = std::max<std::size_t>(1, m / 50), hi = std::max<std::size_t>(1, (m + 2) / 3);
  std::size_t batch = hi;
  if (trajectory.size() >= 2 && trajectory[trajectory.size() - 2].rbfs > 0) {
    const RoundReport& before = trajectory[trajectory.size() - 2];
    auto needed = [&](double e_before, double e_now, double target) -> double {
      if (e_now <= target) return double(m);
      const double alpha = std::log(e_before / e_now) / std::log(double(m) / double(before.rbfs));
      if (!(alpha > 0.05)) return 1e300;
      return double(m) * std::pow(e_now / target, 1.0 / alpha);
    };
    double want = needed(measured(before.error, opt.criterion), measured(now.error, opt.criterion), opt.tolerance);
    if (opt.max_error) want = std::max(want, needed(before.error.max_rel, now.error.max_rel, *opt.max_error));
    if (want < 1e18) batch = std::size_t(std::ceil(std::max(0.0, want - double(m))));
  }
  batch = std::clamp(batch, lo, hi);
  return std::min(batch, opt.max_rbfs - m);
}

bool meets(const RelativeError& e, const EncoderOptions& opt) {
  return measured(e, opt.criterion) <= opt.tolerance && (!opt.max_error || e.max_rel <= *opt.max_error);
}

nlohmann::json trajectory_json(const std::vector<RoundReport>& trajectory) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : trajectory) {
    nlohmann::json row = {{"round", r.round},   {"rbfs", r.rbfs},       {"rms_rel", r.error.rms_rel},
                          {"max_rel", r.error.max_rel}, {"mean_rel", r.error.mean_rel}, {"seconds", r.seconds}, {"added", r.added},
                          {"lm_rejected", r.lm_rejected}, {"rcond", r.rcond}, {"ridge", r.ridge}};
    if (!r.lm_failure.empty()) row["lm_failure"] = r.lm_failure;
    if (r.refined) row["refined"] = true;
    out.push_back(row);
  }
  return out;
}

}  // namespace

EncodeResult encode(const ScalarPoints& input, const EncoderOptions& opt) {
  opt.validate();
  input.validate(input.name.empty() ? "input" : input.name);
  const auto start = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };

  ScalarPoints pts = input;
  sort_canonically(pts);
  pts.update_extent();
  const std::size_t n = pts.size();
  const double spacing = typical_spacing(pts);
  const double min_width = 0.5 * spacing;
  const double max_width = std::max(opt.max_width * (pts.bounds[1] - pts.bounds[0]).norm(), 2 * spacing);
  const PointBins bins(pts.positions, kPointsPerBin);

  const auto sample = fit_sample(n, opt.max_fit_points, opt.seed);
  std::vector<Eigen::Vector3d> sample_positions;
  std::vector<double> sample_values;
  for (auto p : sample) sample_positions.push_back(pts.positions[p]), sample_values.push_back(pts.values[p]);
  const PointBins sample_bins(sample_positions, kPointsPerBin);
  WeightSolveSettings solve_settings;
  solve_settings.threads = opt.threads;
  NormalEquations normal_equations(sample_positions, sample_values, sample_bins, solve_settings);

  EncodeResult result;
  Model& model = result.model;
  model.basis = opt.basis;
  model.bias = std::accumulate(sample_values.begin(), sample_values.end(), 0.0) / double(sample_values.size());
  std::set<std::array<double, 3>> taken;
  std::vector<Cluster> clusters(1);
  clusters[0].points.resize(n);
  std::iota(clusters[0].points.begin(), clusters[0].points.end(), 0u);

  std::vector<double> residual(n);
  RoundReport report;
  std::size_t previous_first_new = 0;  // first RBF added in the previous round
  double best_rms = std::numeric_limits<double>::infinity();
  int rounds_without_gain = 0;
  for (int round = 0;; ++round) {
    // Error of the current model at every point.
    const auto predicted = TruncatedSum(model, bins, pts.positions, solve_settings.basis_cutoff).everywhere(bins, opt.threads);
    for (std::size_t p = 0; p < n; ++p) residual[p] = pts.values[p] - predicted[p];
    report.round = round;
    report.rbfs = model.size();
    report.error = relative_error(pts.values, predicted, pts.range);
    report.seconds = elapsed();
    result.trajectory.push_back(report);
    if (opt.progress) opt.progress(report);

    if (meets(report.error, opt)) {
      model.error = relative_error(pts.values, model.evaluate(pts.positions, opt.threads), pts.range);
      if (meets(model.error, opt)) {
        result.tolerance_met = true;
        result.stop_reason = "tolerance met";
        break;
      }
    }
    if (model.size() >= opt.max_rbfs) {
      result.stop_reason = "max-rbfs reached";
      break;
    }
    if (report.error.rms_rel < best_rms * (1 - 1e-4)) {
      best_rms = report.error.rms_rel;
      rounds_without_gain = 0;
    } else if (++rounds_without_gain >= kStallRounds) {
      result.stop_reason = "no improvement in " + std::to_string(kStallRounds) + " rounds";
      break;
    }

    // 1. The clusters with the largest squared error get a new centre each, then are split.
    parallel_for(0, clusters.size(), opt.threads, [&](std::size_t c) {
      double sse = 0;
      for (auto p : clusters[c].points) sse += residual[p] * residual[p];
      clusters[c].sse = sse;
    });
    std::vector<std::size_t> order(clusters.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return clusters[a].sse > clusters[b].sse; });
    const std::size_t batch = std::min(next_batch(result.trajectory, opt), clusters.size());
    std::vector<Placement> placements;
    for (std::size_t k = 0; k < batch; ++k) {
      const Cluster& c = clusters[order[k]];
      if (!(c.sse > 0)) break;
      placements.push_back(place_centre(c, pts.positions, residual, opt.centres, taken));
    }
    for (std::size_t k = 0; k < placements.size(); ++k) {
      auto halves = split_by_pca(clusters[order[k]], pts.positions);
      if (halves.second.points.empty()) continue;
      clusters[order[k]] = std::move(halves.first);
      clusters.push_back(std::move(halves.second));
    }

    // 2. Their widths by LM on the local residual.
    std::vector<WidthFit> fits(placements.size());
    parallel_for(0, placements.size(), opt.threads, [&](std::size_t k) {
      fits[k] = fit_local_width(opt.basis, placements[k].center, placements[k].width, pts.positions, bins, min_width, max_width,
                                [&](std::uint32_t p, std::size_t) { return residual[p]; });
    });
    report = RoundReport{};
    report.added = placements.size();
    for (std::size_t k = 0; k < placements.size(); ++k) {
      if (!fits[k].accepted) {
        ++report.lm_rejected;
        if (report.lm_failure.empty()) report.lm_failure = fits[k].failure;
      }
      model.add(placements[k].center, fits[k].width, fits[k].weight);
      const auto& c = placements[k].center;
      taken.insert({c.x(), c.y(), c.z()});
    }
    result.lm_rejected += report.lm_rejected;

    // 3. All weights and the bias by least squares on the fit sample.
    const std::size_t first_new = model.size() - placements.size();
    normal_equations.update(model, first_new);
    WeightSolution solution = normal_equations.solve();
    model.weights = solution.weights;
    model.bias = solution.bias;

    // 4. Back-fitting: the widths of this round's and the previous round's RBFs once more by LM,
    //    now against what the model leaves around each of them with its own contribution added
    //    back, then the weights again; kept only if the fitted error drops.
    const std::size_t refit_from = std::min(first_new, previous_first_new);
    previous_first_new = first_new;
    if (!placements.empty()) {
      const TruncatedSum sum(model, bins, pts.positions, solve_settings.basis_cutoff);
      std::vector<WidthFit> refits(model.size() - refit_from);
      parallel_for(0, refits.size(), opt.threads, [&](std::size_t k) {
        const std::size_t i = refit_from + k;
        const Eigen::Vector3d& c = model.centers[i];
        const double s2 = model.widths[i] * model.widths[i];
        refits[k] = fit_local_width(opt.basis, c, model.widths[i], pts.positions, bins, min_width, max_width,
                                    [&](std::uint32_t p, std::size_t b) {
                                      const double own = model.weights[i] * radial_basis(opt.basis, (pts.positions[p] - c).squaredNorm() / s2).value;
                                      return pts.values[p] - sum.at(p, b) + own;
                                    });
      });
      Model trial = model;
      for (std::size_t k = 0; k < refits.size(); ++k)
        if (refits[k].accepted) trial.widths[refit_from + k] = refits[k].width;
      normal_equations.update(trial, refit_from);
      const WeightSolution refined = normal_equations.solve();
      if (refined.sse < solution.sse) {
        model.widths = trial.widths;
        model.weights = refined.weights;
        model.bias = refined.bias;
        solution = refined;
        report.refined = true;
      } else {
        normal_equations.update(model, refit_from);  // back to the widths kept
      }
    }
    report.rcond = solution.rcond;
    report.ridge = solution.ridge;
  }
  if (!result.tolerance_met)
    model.error = relative_error(pts.values, model.evaluate(pts.positions, opt.threads), pts.range);

  result.seconds = elapsed();
  model.input.name = input.name;
  model.input.points = n;
  model.input.bounds = pts.bounds;
  model.input.range = pts.range;
  model.extra["trajectory"] = trajectory_json(result.trajectory);
  nlohmann::json encoder = {{"tolerance", opt.tolerance},
                            {"criterion", to_string(opt.criterion)},
                            {"basis", to_string(opt.basis)},
                            {"max_rbfs", opt.max_rbfs},
                            {"seed", opt.seed},
                            {"centres", to_string(opt.centres)},
                            {"fit_points", sample.size()},
                            {"tolerance_met", result.tolerance_met},
                            {"stop", result.stop_reason},
                            {"seconds", result.seconds},
                            {"lm_rejected", result.lm_rejected},
                            {"input_bytes", input.source_bytes},
                            {"model_bytes", model.bytes()}};
  if (opt.max_error) encoder["max_error"] = *opt.max_error;
  model.extra["encoder"] = encoder;
  return result;
}

}  // namespace fcv::rbf
