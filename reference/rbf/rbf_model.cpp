#include "reference/rbf/rbf_model.h"

#include "core/error.h"
#include "core/files.h"
#include "core/json_fields.h"
#include "core/parallel.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fcv::rbf {

const char* to_string(Basis b) { return b == Basis::Gaussian ? "gaussian" : "imq"; }

Basis parse_basis(const std::string& name, const std::string& where) {
  if (name == "gaussian") return Basis::Gaussian;
  if (name == "imq") return Basis::InverseMultiquadric;
  fail_input(where, "unknown basis \"" + name + "\", expected gaussian|imq");
}

BasisValue radial_basis(Basis b, double t) {
  if (b == Basis::Gaussian) {
    const double phi = std::exp(-0.5 * t);
    return {phi, phi};
  }
  const double phi = 1.0 / std::sqrt(1.0 + t);
  return {phi, phi * phi * phi};
}

double influence_radius(Basis b, double weight, double width, double epsilon) {
  const double ratio = std::abs(weight) / epsilon;
  if (!(ratio > 1)) return 0;
  if (b == Basis::Gaussian) return width * std::sqrt(2.0 * std::log(ratio));
  return width * std::sqrt(ratio * ratio - 1.0);
}

void Model::add(const Eigen::Vector3d& center, double width, double weight) {
  centers.push_back(center);
  widths.push_back(width);
  weights.push_back(weight);
}

double Model::evaluate(const Eigen::Vector3d& x) const {
  double f = bias;
  for (std::size_t i = 0; i < centers.size(); ++i) {
    const double t = (x - centers[i]).squaredNorm() / (widths[i] * widths[i]);
    f += weights[i] * radial_basis(basis, t).value;
  }
  return f;
}

Eigen::Vector3d Model::gradient(const Eigen::Vector3d& x) const {
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < centers.size(); ++i) {
    const Eigen::Vector3d d = x - centers[i];
    const double s2 = widths[i] * widths[i];
    g -= (weights[i] / s2) * radial_basis(basis, d.squaredNorm() / s2).slope * d;
  }
  return g;
}

std::vector<double> Model::evaluate(const std::vector<Eigen::Vector3d>& points, int threads) const {
  std::vector<double> out(points.size());
  constexpr std::size_t chunk = 1024;
  parallel_for(0, (points.size() + chunk - 1) / chunk, threads, [&](std::size_t c) {
    const std::size_t end = std::min(points.size(), (c + 1) * chunk);
    for (std::size_t p = c * chunk; p < end; ++p) out[p] = evaluate(points[p]);
  });
  return out;
}

void Model::validate(const std::string& where) const {
  auto finite3 = [](const Eigen::Vector3d& v) { return v.allFinite(); };
  if (widths.size() != centers.size())
    fail_input(where, "widths: expected " + std::to_string(centers.size()) + " values (one per center), got " + std::to_string(widths.size()));
  if (weights.size() != centers.size())
    fail_input(where, "weights: expected " + std::to_string(centers.size()) + " values (one per center), got " + std::to_string(weights.size()));
  if (!std::isfinite(bias)) fail_input(where, "bias: expected a finite number");
  auto field = [](const char* name, std::size_t i) { return std::string(name) + "[" + std::to_string(i) + "]: "; };
  for (std::size_t i = 0; i < centers.size(); ++i) {
    if (!finite3(centers[i])) fail_input(where, field("centers", i) + "expected finite coordinates");
    if (!std::isfinite(widths[i]) || !(widths[i] > 0)) fail_input(where, field("widths", i) + "expected a finite number > 0");
    if (!std::isfinite(weights[i])) fail_input(where, field("weights", i) + "expected a finite number");
  }
}

RelativeError relative_error(const std::vector<double>& values, const std::vector<double>& predicted,
                             const std::array<double, 2>& range) {
  const double span = range[1] > range[0] ? range[1] - range[0] : 1.0;
  double sum2 = 0, sum_abs = 0, max_abs = 0;
  for (std::size_t p = 0; p < values.size(); ++p) {
    const double e = values[p] - predicted[p];
    sum2 += e * e;
    sum_abs += std::abs(e);
    max_abs = std::max(max_abs, std::abs(e));
  }
  const double n = values.empty() ? 1.0 : double(values.size());
  return {std::sqrt(sum2 / n) / span, max_abs / span, sum_abs / n / span};
}

// ---- files (CONTRACT.md "RBF model files")

static nlohmann::json vec3(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

nlohmann::json to_json(const Model& model) {
  nlohmann::json centers = nlohmann::json::array();
  for (const auto& c : model.centers) centers.push_back(vec3(c));
  nlohmann::json j = {
      {"basis", to_string(model.basis)},
      {"bias", model.bias},
      {"centers", centers},
      {"widths", model.widths},
      {"weights", model.weights},
      {"input",
       {{"name", model.input.name},
        {"points", model.input.points},
        {"bounds", {vec3(model.input.bounds[0]), vec3(model.input.bounds[1])}},
        {"range", {model.input.range[0], model.input.range[1]}}}},
      {"error", {{"rms_rel", model.error.rms_rel}, {"max_rel", model.error.max_rel}, {"mean_rel", model.error.mean_rel}}},
  };
  for (const auto& [key, value] : model.extra.items())
    if (!j.contains(key)) j[key] = value;
  return j;
}

// An array of `count` numbers (count 0: any), each finite; errors name "<key>[i]".
static std::vector<double> finite_numbers(const JsonFields& f, const std::string& key, std::size_t count) {
  if (!f.has(key)) f.fail(key, "missing required field");
  const auto& v = f.json()[key];
  if (!v.is_array()) f.fail(key, "expected an array");
  if (count && v.size() != count)
    f.fail(key, "expected " + std::to_string(count) + " numbers, got " + std::to_string(v.size()));
  std::vector<double> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string at = key + "[" + std::to_string(i) + "]";
    if (!v[i].is_number()) f.fail(at, "expected a number, got " + v[i].dump());
    const double x = v[i].get<double>();
    if (!std::isfinite(x)) f.fail(at, "expected a finite number");
    out.push_back(x);
  }
  return out;
}

static Eigen::Vector3d point3(const JsonFields& f, const std::string& key, const nlohmann::json& v) {
  if (!v.is_array() || v.size() != 3) f.fail(key, "expected [x, y, z]");
  Eigen::Vector3d p;
  for (int a = 0; a < 3; ++a) {
    if (!v[a].is_number() || !std::isfinite(v[a].get<double>())) f.fail(key, "expected three finite numbers");
    p[a] = v[a].get<double>();
  }
  return p;
}

Model model_from_json(const nlohmann::json& j, const std::string& file) {
  const JsonFields f(j, file);
  if (!j.is_object()) throw InputError(file + ": expected a JSON object (an RBF model)");
  Model m;
  m.basis = parse_basis(f.choice("basis", {"gaussian", "imq"}), file + ": basis");
  m.bias = f.number("bias");
  if (!f.has("centers") || !j["centers"].is_array()) f.fail("centers", "expected an array of [x, y, z]");
  const auto& centers = j["centers"];
  for (std::size_t i = 0; i < centers.size(); ++i)
    m.centers.push_back(point3(f, "centers[" + std::to_string(i) + "]", centers[i]));
  m.widths = finite_numbers(f, "widths", m.centers.size());
  m.weights = finite_numbers(f, "weights", m.centers.size());
  for (std::size_t i = 0; i < m.widths.size(); ++i)
    if (!(m.widths[i] > 0)) f.fail("widths[" + std::to_string(i) + "]", "expected a width > 0, got " + nlohmann::json(m.widths[i]).dump());

  if (f.has("input")) {
    const JsonFields in = f.child("input");
    m.input.name = in.string("name", "");
    m.input.points = std::size_t(in.integer("points", 0, 0));
    if (in.has("bounds")) {
      const auto& b = in.json()["bounds"];
      if (!b.is_array() || b.size() != 2) in.fail("bounds", "expected [[x0, y0, z0], [x1, y1, z1]]");
      m.input.bounds = {point3(in, "bounds[0]", b[0]), point3(in, "bounds[1]", b[1])};
      if ((m.input.bounds[0].array() > m.input.bounds[1].array()).any()) in.fail("bounds", "expected min <= max on every axis");
    }
    if (in.has("range")) {
      const auto r = finite_numbers(in, "range", 2);
      if (r[0] > r[1]) in.fail("range", "expected [lo, hi] with lo <= hi");
      m.input.range = {r[0], r[1]};
    }
  }
  if (f.has("error")) {
    const JsonFields e = f.child("error");
    m.error.rms_rel = e.number("rms_rel", 0.0, 0.0);
    m.error.max_rel = e.number("max_rel", 0.0, 0.0);
    m.error.mean_rel = e.number("mean_rel", 0.0, 0.0);
  }
  for (const auto& [key, value] : j.items())
    if (key != "basis" && key != "bias" && key != "centers" && key != "widths" && key != "weights" && key != "input" && key != "error")
      m.extra[key] = value;
  return m;
}

Model read_model(const std::filesystem::path& path) {
  return model_from_json(read_json_file(path), path.string());
}

void write_model(const std::filesystem::path& path, const Model& model) {
  model.validate(path.string());
  // One top-level key per line, each value compact: readable, and a fraction of dump(1)'s size.
  const nlohmann::json j = to_json(model);
  std::string text = "{";
  for (auto it = j.begin(); it != j.end(); ++it)
    text += std::string(it == j.begin() ? "\n" : ",\n") + " " + nlohmann::json(it.key()).dump() + ": " + it.value().dump();
  write_text_atomically(path, text + "\n}\n");
}

}  // namespace fcv::rbf
