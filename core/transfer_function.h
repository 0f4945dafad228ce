// 1D transfer functions: piecewise-linear colour and opacity over data values, plus the
// windowing metaphor (a centre and a width that map a value window onto the ramp 0..1).
#pragma once
#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include <string>
#include <vector>

namespace fcv {

class JsonFields;

struct TransferPoint {
  double value;
  Eigen::Vector3f color;
  float opacity;
};

class TransferFunction {
 public:
  TransferFunction() = default;
  explicit TransferFunction(std::vector<TransferPoint> points);  // sorted by value on construction

  // Colour and opacity at v (constant beyond the first/last point). Opacity is per unit length
  // (one voxel) of the reference sampling; renderers correct it for their step.
  Eigen::Vector4f operator()(double v) const;
  float opacity(double v) const { return (*this)(v)[3]; }
  bool empty() const { return points_.empty(); }
  const std::vector<TransferPoint>& points() const { return points_; }

  // Window ramp: opacity 0 below centre - width/2, rising linearly to max_opacity at
  // centre + width/2, constant colour.
  static TransferFunction window(double centre, double width, const Eigen::Vector3f& color, float max_opacity);

  // Parses {"points": [[value, r, g, b, a], ...]} or {"window": [centre, width], "opacity": a}
  // (colour from `default_color`). Errors name the field.
  static TransferFunction from_json(const JsonFields& f, const Eigen::Vector3f& default_color);

 private:
  std::vector<TransferPoint> points_;
};

// Opacity correction for a sampling step (in voxels) differing from the reference unit step:
// alpha' = 1 - (1 - alpha)^step.
float correct_opacity(float alpha, double step);

}  // namespace fcv
