#include "reference/rbf/render_frame.h"

#include "core/parallel.h"
#include "core/shading.h"
#include "core/transfer_function.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

namespace fcv::rbf {

namespace {

// Bounds to render: the model's input box, or (hand-written models without "input") the
// centres' box grown by two widths.
std::array<Eigen::Vector3d, 2> render_box(const Model& model) {
  auto box = model.input.bounds;
  if ((box[1] - box[0]).minCoeff() > 0) return box;
  box = {Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()),
         Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity())};
  for (std::size_t i = 0; i < model.size(); ++i) {
    box[0] = box[0].cwiseMin(model.centers[i] - Eigen::Vector3d::Constant(2 * model.widths[i]));
    box[1] = box[1].cwiseMax(model.centers[i] + Eigen::Vector3d::Constant(2 * model.widths[i]));
  }
  if (model.size() == 0) box = {Eigen::Vector3d::Constant(-1), Eigen::Vector3d::Constant(1)};
  return box;
}

// The ray's parameter interval inside the (centred) box; empty when t_in > t_out.
std::pair<double, double> box_interval(const Ray& ray, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  double t_in = -std::numeric_limits<double>::infinity(), t_out = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (ray.dir[a] == 0) {
      if (ray.origin[a] < lo[a] || ray.origin[a] > hi[a]) return {1, 0};
      continue;
    }
    double t0 = (lo[a] - ray.origin[a]) / ray.dir[a], t1 = (hi[a] - ray.origin[a]) / ray.dir[a];
    if (t0 > t1) std::swap(t0, t1);
    t_in = std::max(t_in, t0);
    t_out = std::min(t_out, t1);
  }
  return {t_in, t_out};
}

}  // namespace

RenderFrame::RenderFrame(const Scene& scene, const Model& model, const RbfScene& rbf)
    : camera_(scene.camera, 0.5 * (render_box(model)[1] - render_box(model)[0]).norm(), scene.width, scene.height),
      mode_(rbf.mode),
      slices_(rbf.slices),
      plane_normal_(rbf.plane_normal),
      plane_offset_(rbf.plane_offset) {
  const auto box = render_box(model);
  lo_ = box[0];
  hi_ = box[1];
  centre_ = 0.5 * (lo_ + hi_);
  view_ = camera_.view_dir();
  const Eigen::Vector3d half = 0.5 * (hi_ - lo_);
  half_depth_ = half.dot(view_.cwiseAbs());
  spacing_ = 2 * half_depth_ / slices_;

  const std::size_t pixels = std::size_t(width()) * std::size_t(height());
  spans_.resize(pixels);
  offsets_.resize(pixels + 1);
  std::size_t total = 0;
  for (int y = 0; y < height(); ++y)
    for (int x = 0; x < width(); ++x) {
      const std::size_t p = std::size_t(y) * std::size_t(width()) + std::size_t(x);
      const Ray ray = camera_.ray(x + 0.5, y + 0.5);
      const auto [t_in, t_out] = box_interval(ray, -half, half);
      Span s;
      if (t_in <= t_out) {
        if (mode_ == RenderMode::Plane) {
          const double t = ray_parameter(ray, 0);
          if (std::isfinite(t) && t >= t_in && t <= t_out) s = {0, 1};
        } else {
          s = {slices_, slices_};
          for (int k = 0; k < slices_; ++k) {
            const double t = ray_parameter(ray, k);
            if (t >= t_in && t <= t_out) {
              s.begin = std::min(s.begin, k);
              s.end = k + 1;
            }
          }
          if (s.begin >= s.end) s = {};
        }
      }
      spans_[p] = s;
      offsets_[p] = total;
      total += std::size_t(s.end - s.begin);
    }
  offsets_[pixels] = total;
}

double RenderFrame::ray_parameter(const Ray& ray, int k) const {
  if (mode_ == RenderMode::Plane) {
    const double d = ray.dir.dot(plane_normal_);
    if (std::abs(d) < 1e-12) return std::numeric_limits<double>::quiet_NaN();
    return (plane_offset_ - ray.origin.dot(plane_normal_)) / d;
  }
  return (slice_depth(k) - ray.origin.dot(view_)) / ray.dir.dot(view_);
}

Eigen::Vector3d RenderFrame::fragment(int x, int y, int k) const {
  const Ray ray = camera_.ray(x + 0.5, y + 0.5);
  return centre_ + ray.origin + ray_parameter(ray, k) * ray.dir;
}

void RenderFrame::fragments(int x, int y, Eigen::Vector3d* out) const {
  const Span& s = span(x, y);
  if (s.end <= s.begin) return;
  const Ray ray = camera_.ray(x + 0.5, y + 0.5);
  for (int k = s.begin; k < s.end; ++k) out[k - s.begin] = centre_ + ray.origin + ray_parameter(ray, k) * ray.dir;
}

Eigen::Vector4f classify(const RbfScene& rbf, double value, double alpha_step) {
  const Eigen::Vector4f c = rbf.table((value + rbf.bias) * rbf.scale);
  // At step 1 the correction is the identity (1 − (1 − α) is exact in double): skip its pow.
  const float alpha = std::clamp(c[3], 0.0f, 1.0f);
  const float a = alpha_step == 1.0 ? alpha : correct_opacity(alpha, alpha_step);
  return {c[0] * a, c[1] * a, c[2] * a, a};
}

Eigen::Vector4f plane_colour(const RbfScene& rbf, double value) {
  const Eigen::Vector4f c = rbf.table((value + rbf.bias) * rbf.scale);
  return {c[0], c[1], c[2], 1.0f};
}

Eigen::Vector4f iso_colour(const RbfScene& rbf, const Eigen::Vector3d& gradient, const Eigen::Vector3d& view_dir) {
  const Eigen::Vector3d c = phong_headlight(rbf.iso_color, normal_from_gradient(gradient), view_dir, PhongMaterial{});
  return {float(c[0]), float(c[1]), float(c[2]), 1.0f};
}

int iso_hit(const RenderFrame& frame, const RbfScene& rbf, const std::vector<double>& field, int x, int y) {
  const RenderFrame::Span& s = frame.span(x, y);
  const double* f = field.data() + frame.field_offset(x, y);
  for (int k = s.end - 1; k >= s.begin; --k)
    if (f[k - s.begin] >= rbf.isovalue) return k;
  return -1;
}

Image compose_image(const RenderFrame& frame, const RbfScene& rbf, const std::vector<double>& field,
                    const std::function<Eigen::Vector3d(int x, int y, const Eigen::Vector3d& position)>& gradient_at, int threads,
                    std::size_t* hits) {
  Image image(frame.width(), frame.height());
  const double alpha_step = rbf.opacity_slices / double(rbf.slices);
  std::atomic<std::size_t> shaded{0};
  parallel_for(0, std::size_t(frame.height()), threads, [&](std::size_t row) {
    const int y = int(row);
    for (int x = 0; x < frame.width(); ++x) {
      const RenderFrame::Span& s = frame.span(x, y);
      const double* f = field.data() + frame.field_offset(x, y);
      Eigen::Vector4f c = Eigen::Vector4f::Zero();
      if (rbf.mode == RenderMode::Slices) {
        for (int k = s.begin; k < s.end; ++k) composite_over(c, classify(rbf, f[k - s.begin], alpha_step));
      } else if (rbf.mode == RenderMode::Plane) {
        if (s.end > s.begin) c = plane_colour(rbf, f[0]);
      } else {
        if (const int k = iso_hit(frame, rbf, field, x, y); k >= 0) {
          c = iso_colour(rbf, gradient_at(x, y, frame.fragment(x, y, k)), frame.camera().view_dir());
          shaded.fetch_add(1, std::memory_order_relaxed);
        }
      }
      image.set(x, y, c);
    }
  });
  if (hits) *hits = shaded.load();
  return image;
}

}  // namespace fcv::rbf
