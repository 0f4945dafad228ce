#include "core/transfer_function.h"

#include "core/json_fields.h"

#include <algorithm>
#include <cmath>

namespace fcv {

TransferFunction::TransferFunction(std::vector<TransferPoint> points) : points_(std::move(points)) {
  std::stable_sort(points_.begin(), points_.end(), [](const auto& a, const auto& b) { return a.value < b.value; });
}

Eigen::Vector4f TransferFunction::operator()(double v) const {
  if (points_.empty()) return Eigen::Vector4f::Zero();
  auto pack = [](const TransferPoint& p) { return Eigen::Vector4f(p.color.x(), p.color.y(), p.color.z(), p.opacity); };
  if (v <= points_.front().value) return pack(points_.front());
  if (v >= points_.back().value) return pack(points_.back());
  auto hi = std::upper_bound(points_.begin(), points_.end(), v, [](double x, const auto& p) { return x < p.value; });
  auto lo = hi - 1;
  const double span = hi->value - lo->value;
  const float t = span > 0 ? float((v - lo->value) / span) : 1.0f;
  return pack(*lo) * (1.0f - t) + pack(*hi) * t;
}

TransferFunction TransferFunction::window(double centre, double width, const Eigen::Vector3f& color, float max_opacity) {
  const double lo = centre - 0.5 * width, hi = centre + 0.5 * width;
  return TransferFunction({{lo, color, 0.0f}, {hi, color, max_opacity}});
}

TransferFunction TransferFunction::from_json(const JsonFields& f, const Eigen::Vector3f& default_color) {
  if (f.has("points")) {
    std::vector<TransferPoint> pts;
    const auto& arr = f.json().at("points");
    if (!arr.is_array() || arr.empty()) f.fail("points", "expected a non-empty array of [value, r, g, b, a]");
    for (std::size_t i = 0; i < arr.size(); ++i) {
      const auto& p = arr[i];
      if (!p.is_array() || p.size() != 5)
        f.fail("points[" + std::to_string(i) + "]", "expected [value, r, g, b, a]");
      for (const auto& x : p)
        if (!x.is_number()) f.fail("points[" + std::to_string(i) + "]", "expected numbers");
      const float a = p[4].get<float>();
      if (a < 0 || a > 1) f.fail("points[" + std::to_string(i) + "]", "opacity must lie in [0, 1]");
      pts.push_back({p[0].get<double>(), {p[1].get<float>(), p[2].get<float>(), p[3].get<float>()}, a});
    }
    return TransferFunction(std::move(pts));
  }
  if (f.has("window")) {
    const auto w = f.numbers("window", 2);
    if (w[1] <= 0) f.fail("window", "width (second value) must be > 0");
    return window(w[0], w[1], default_color, float(f.number("opacity", 1.0, 0.0, 1.0)));
  }
  f.fail("points", "a transfer function needs \"points\" or \"window\"");
}

float correct_opacity(float alpha, double step) {
  if (alpha >= 1.0f) return 1.0f;
  return float(1.0 - std::pow(1.0 - double(alpha), step));
}

}  // namespace fcv
