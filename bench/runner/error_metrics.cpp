#include "bench/runner/error_metrics.h"

#include "core/error.h"
#include "core/metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace fcv {

const std::vector<std::string>& error_metric_names() {
  static const std::vector<std::string> names = {"rmse", "psnr_db", "ssim", "max_abs", "rms_rel", "max_rel", "mean_rel"};
  return names;
}

std::string error_metric_list() {
  std::string s;
  for (const auto& n : error_metric_names()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

namespace {

nlohmann::json image_error(const Image& reference, const Image& test) {
  const ImageError e = compare_images(reference, test);
  return {{"rmse", e.rmse},
          {"psnr_db", std::isfinite(e.psnr_db) ? std::min(e.psnr_db, kPsnrIdentical) : kPsnrIdentical},
          {"ssim", e.ssim},
          {"max_abs", e.max_abs}};
}

nlohmann::json field_error(const std::vector<double>& reference, const std::vector<double>& test) {
  if (reference.size() != test.size())
    throw InputError("field error: the variant produced " + std::to_string(test.size()) + " values, the reference " +
                     std::to_string(reference.size()));
  double lo = INFINITY, hi = -INFINITY, sum_sq = 0, sum_abs = 0, max_abs = 0;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    lo = std::min(lo, reference[i]);
    hi = std::max(hi, reference[i]);
    const double d = std::abs(test[i] - reference[i]);
    sum_sq += d * d;
    sum_abs += d;
    max_abs = std::max(max_abs, d);
  }
  const double rmse = reference.empty() ? 0 : std::sqrt(sum_sq / double(reference.size()));
  const double range = hi > lo ? hi - lo : 1.0;
  const double mean_abs = reference.empty() ? 0 : sum_abs / double(reference.size());
  return {{"rms_rel", rmse / range}, {"max_rel", max_abs / range}, {"mean_rel", mean_abs / range}, {"rmse", rmse}, {"max_abs", max_abs}};
}

std::string format_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

}  // namespace

nlohmann::json error_between(const RenderOutput& reference, const RenderOutput& test) {
  if (!reference.field.empty() || !test.field.empty()) return field_error(reference.field, test.field);
  if (reference.image.pixels.empty()) throw InputError("error: the reference produced neither an image nor a field");
  if (test.image.pixels.empty()) throw InputError("error: the variant produced no image");
  if (reference.image.width != test.image.width || reference.image.height != test.image.height)
    throw InputError("error: the variant's image is " + std::to_string(test.image.width) + "x" +
                     std::to_string(test.image.height) + ", the reference's " + std::to_string(reference.image.width) +
                     "x" + std::to_string(reference.image.height));
  return image_error(reference.image, test.image);
}

std::vector<std::string> budget_violations(const nlohmann::json& error, const nlohmann::json& budget) {
  std::vector<std::string> out;
  if (!error.is_object()) return out;
  for (auto it = budget.begin(); it != budget.end(); ++it) {
    const std::string& key = it.key();
    if (key.size() < 5 || !it.value().is_number()) continue;
    const bool is_min = key.ends_with("_min");
    const std::string metric = key.substr(0, key.size() - 4);
    if (!error.contains(metric) || !error[metric].is_number()) continue;
    const double value = error[metric].get<double>(), limit = it.value().get<double>();
    if (is_min ? value < limit : value > limit)
      out.push_back(metric + " " + format_number(value) + (is_min ? " < " : " > ") + key + " " + format_number(limit));
  }
  return out;
}

}  // namespace fcv
