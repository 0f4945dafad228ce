// An RBF-encoded scalar field (seed paper "RBF encoding", §4, Eq. 1) and its exact evaluation:
//
//   f(x) = w0 + Σ_i w_i · φ(‖x − μ_i‖² / σ_i²)
//
// with one of two radial bases of the scaled squared distance t = ‖x − μ‖² / σ²:
//   gaussian: φ(t) = exp(−t / 2)            (the paper's choice, §4; CONTRACT.md "RBF model files")
//   imq:      φ(t) = 1 / sqrt(1 + t)         (inverse multiquadric, the paper's second basis)
// σ is the "width" for both: the Gaussian's standard deviation, the IMQ's shape length (at
// distance σ the IMQ has fallen to 1/√2). Both have the same analytic gradient form
//   ∇f(x) = Σ_i −(w_i / σ_i²) (x − μ_i) · s(t),   s = φ for the Gaussian (the paper's ∇f, §6),
//                                                 s = φ³ for the IMQ,
// see `radial_basis` below. Everything is evaluated as a full sum in double precision: this is
// the reference the octree and GPU variants are measured against.
#pragma once
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace fcv::rbf {

enum class Basis { Gaussian, InverseMultiquadric };

const char* to_string(Basis b);  // "gaussian", "imq" (the model file's "basis" values)
Basis parse_basis(const std::string& name, const std::string& where);  // InputError naming `where`

// One basis function at scaled squared distance t = ‖x − μ‖²/σ² (t ≥ 0):
//   value = φ(t);  slope = −2 φ'(t), so that ∂φ/∂x = −(x − μ)/σ² · slope and
//   ∂φ/∂(ln σ) = t · slope.  Gaussian: slope = φ;  IMQ: slope = φ³.
struct BasisValue {
  double value;
  double slope;
};
BasisValue radial_basis(Basis b, double t);

// Distance beyond which |w · φ| < epsilon (the paper's radius of influence, §5:
// r = σ sqrt(2 ln(|w|/ε)) for Gaussians; σ sqrt((w/ε)² − 1) for the IMQ, which decays only as
// σ/r and so is effectively global). 0 when |w| ≤ ε.
double influence_radius(Basis b, double weight, double width, double epsilon);

// What the model was encoded from (CONTRACT.md "input"); bounds and range in world units / values.
struct InputInfo {
  std::string name;
  std::size_t points = 0;
  std::array<Eigen::Vector3d, 2> bounds{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<double, 2> range{0, 0};
};

// Errors relative to the input's value range (CONTRACT.md "error").
struct RelativeError {
  double rms_rel = 0;
  double max_rel = 0;
  double mean_rel = 0;  // mean |error|: the RBF paper's "mean error" (§7, "just under 2%")
};

struct Model {
  Basis basis = Basis::Gaussian;
  double bias = 0;                        // w0
  std::vector<Eigen::Vector3d> centers;   // μ_i, world coordinates of the input
  std::vector<double> widths;             // σ_i > 0
  std::vector<double> weights;            // w_i
  InputInfo input;
  RelativeError error;
  nlohmann::json extra = nlohmann::json::object();  // further keys of the file ("trajectory", "encoder", ...), kept verbatim

  std::size_t size() const { return centers.size(); }
  void add(const Eigen::Vector3d& center, double width, double weight);

  // Full sums (all RBFs, no truncation).
  double evaluate(const Eigen::Vector3d& x) const;
  Eigen::Vector3d gradient(const Eigen::Vector3d& x) const;
  // evaluate() at every point, threaded over points (core/parallel.h); same result for any thread count.
  std::vector<double> evaluate(const std::vector<Eigen::Vector3d>& points, int threads) const;

  // Bytes of the representation a renderer needs: float32 centre, width and weight per RBF plus the bias.
  std::size_t bytes() const { return sizeof(float) * (5 * size() + 1); }

  // Throws InputError("<where>: <field>: ...") on mismatched lengths, widths ≤ 0, non-finite numbers.
  void validate(const std::string& where) const;
};

// Errors of `predicted` against `values`, relative to range[1] − range[0] (1 if the range is empty).
RelativeError relative_error(const std::vector<double>& values, const std::vector<double>& predicted,
                             const std::array<double, 2>& range);

// JSON per CONTRACT.md "RBF model files", extra keys appended.
nlohmann::json to_json(const Model& model);
// Strict: every error is InputError naming `file` and the field ("m.json: widths[3]: expected a number > 0").
// "input" and "error" may be absent (hand-written models); if present they are checked too.
Model model_from_json(const nlohmann::json& j, const std::string& file);
Model read_model(const std::filesystem::path& path);
void write_model(const std::filesystem::path& path, const Model& model);  // atomic (core/files.h)

}  // namespace fcv::rbf
