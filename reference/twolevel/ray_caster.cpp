#include "reference/twolevel/ray_caster.h"

#include "core/parallel.h"
#include "core/sampling.h"
#include "reference/twolevel/bound_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fcv {

// One ray in continuous index coordinates: p(t) = origin + t * dir, t in world units.
struct TwoLevelRayCaster::Sampler {
  Eigen::Vector3d origin, dir;  // index space
  Eigen::Vector3d view;         // unit viewing direction, world space
  Eigen::Vector3d world_origin; // the ray's origin, world space
  double t_enter = 0, t_exit = 0;
  double step = 0.25;           // world units
  const Volume* volume = nullptr;
  std::size_t* samples = nullptr;

  Eigen::Vector3d at(double t) const { return origin + t * dir; }
  double value(double t) const {
    if (samples) ++*samples;
    return sample_trilinear(*volume, at(t));
  }
  // Sample positions t_enter, t_enter + step, ... and t_exit (both ends included).
  std::vector<double> points() const {
    const int n = std::max(1, int(std::ceil((t_exit - t_enter) / step - 1e-9)));
    std::vector<double> t(std::size_t(n) + 1);
    for (int k = 0; k < n; ++k) t[std::size_t(k)] = t_enter + k * step;
    t[std::size_t(n)] = t_exit;
    return t;
  }
};

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Golden-section search for the maximum of f on [a, b] (f unimodal there), to ~1e-12 of the
// bracket; used to refine a sampled maximum between its neighbouring samples.
template <class F>
std::pair<double, double> refine_maximum(F f, double a, double b) {
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - r * (b - a), x2 = a + r * (b - a);
  double f1 = f(x1), f2 = f(x2);
  const double width = b - a;
  for (int i = 0; i < 80 && b - a > 1e-12 * std::max(width, 1e-300); ++i) {
    if (f1 < f2) {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + r * (b - a);
      f2 = f(x2);
    } else {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - r * (b - a);
      f1 = f(x1);
    }
  }
  return f1 >= f2 ? std::pair{x1, f1} : std::pair{x2, f2};
}

// Index of the maximum of values (the first among equals).
std::size_t index_of_maximum(const std::vector<double>& v) {
  return std::size_t(std::max_element(v.begin(), v.end()) - v.begin());
}

// LMIP (thesis §3.2, Fig. 3.3): the first sample at or above `threshold` and then uphill to
// the first local maximum; the global maximum when no sample reaches the threshold.
std::size_t index_of_first_local_maximum(const std::vector<double>& v, double threshold) {
  std::size_t k = 0;
  while (k < v.size() && v[k] < threshold) ++k;
  if (k == v.size()) return index_of_maximum(v);
  while (k + 1 < v.size() && v[k + 1] >= v[k]) ++k;
  return k;
}

}  // namespace

TwoLevelRayCaster::TwoLevelRayCaster(TwoLevelScene scene, std::shared_ptr<const Volume> volume, LabelVolume labels,
                                     const std::string& file, int threads,
                                     std::shared_ptr<const VoxelColours> voxel_colours) {
  BoundScene b = bind_scene(std::move(scene), std::move(volume), std::move(labels), file, threads,
                            std::move(voxel_colours));
  scene_ = std::move(b.scene);
  volume_ = std::move(b.volume);
  labels_ = std::move(b.labels);
  gradients_ = std::move(b.gradients);
  distances_ = std::move(b.distances);
  summary_ = std::move(b.summary);
  object_of_label_ = std::move(b.object_of_label);
  voxel_length_ = b.voxel_length;
  step_ = scene_.step_voxels * voxel_length_;
  voxel_colours_ = std::move(b.voxel_colours);
}

std::size_t TwoLevelRayCaster::model_bytes() const {
  std::size_t bytes = volume_->bytes() + labels_.labels.size() * sizeof(std::uint16_t) +
                      gradients_.g.size() * sizeof(Eigen::Vector3f);
  for (const auto& [label, d] : distances_) bytes += d.bytes();
  if (voxel_colours_) bytes += voxel_colours_->size() * sizeof(Eigen::Vector4f);
  return bytes;
}

Eigen::Vector3d TwoLevelRayCaster::gradient(const Eigen::Vector3d& p_index) const {
  if (gradients_.g.empty()) return Eigen::Vector3d::Zero();
  return sample_gradient(gradients_, p_index);
}

double TwoLevelRayCaster::modulation(const ObjectStyle& style, const Eigen::Vector3d& p_index) const {
  return modulation_factor(
      style.modulation, [&] { return gradient(p_index).norm(); },
      [&](std::uint16_t label) { return sample_trilinear(distances_.at(label), p_index); });
}

// The style drawn at p for object `object` (-1 none): the first clipping plane that cuts
// this object and has p on its clipped side decides (its clipped style, or dropped).
int TwoLevelRayCaster::classify(int object, std::uint16_t label, const Eigen::Vector3d& p_index) const {
  if (object < 0) return -1;
  for (const ClipPlane& plane : scene_.clip_planes)
    if (plane.applies_to(label) && plane.signed_distance(p_index) > 0) return plane.clipped_style[std::size_t(object)];
  return object;
}

std::vector<Segment> TwoLevelRayCaster::segments(const Ray& ray) const {
  std::vector<Segment> out;
  const Grid& g = volume_->grid;
  const Eigen::Vector3d o = g.centred_to_index(ray.origin), d = ray.dir.cwiseQuotient(g.spacing);
  const Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  const Eigen::Vector3d hi(g.dims[0] - 1, g.dims[1] - 1, g.dims[2] - 1);
  double t0, t1;
  if (!intersect_box(o, d, lo, hi, t0, t1)) return out;
  t0 = std::max(t0, 0.0);
  if (!(t1 > t0)) return out;

  // Appends [a, b] for a run of one label, split where clipping planes cut it.
  auto emit = [&](std::uint16_t label, double a, double b) {
    const int object = object_of_label_[label];
    std::vector<double> cuts = {a, b};
    if (object >= 0)
      for (const ClipPlane& plane : scene_.clip_planes) {
        if (!plane.applies_to(label)) continue;
        const double rate = d.dot(plane.normal);
        if (rate == 0) continue;
        const double t = -plane.signed_distance(o) / rate;
        if (t > a && t < b) cuts.push_back(t);
      }
    std::sort(cuts.begin(), cuts.end());
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
      const double ta = cuts[i], tb = cuts[i + 1];
      if (!(tb > ta)) continue;
      const int style = classify(object, label, o + 0.5 * (ta + tb) * d);
      if (!out.empty() && out.back().label == label && out.back().style == style && out.back().t_exit == ta)
        out.back().t_exit = tb;
      else
        out.push_back({label, style, ta, tb});
    }
  };

  // 3D DDA over the cells of nearest-label lookup, [c - 1/2, c + 1/2] per axis.
  int cell[3], step[3];
  const Eigen::Vector3d start = o + t0 * d;
  for (int a = 0; a < 3; ++a) {
    cell[a] = std::clamp(int(std::floor(start[a] + 0.5)), 0, g.dims[a] - 1);
    step[a] = d[a] > 0 ? 1 : d[a] < 0 ? -1 : 0;
  }
  auto next_crossing = [&](int a) {
    if (step[a] == 0) return std::numeric_limits<double>::infinity();
    return (cell[a] + 0.5 * step[a] - o[a]) / d[a];
  };
  double t = t0;
  std::uint16_t run_label = labels_.at(cell[0], cell[1], cell[2]);
  double run_start = t0;
  while (t < t1) {
    const double tx = next_crossing(0), ty = next_crossing(1), tz = next_crossing(2);
    const int axis = tx <= ty && tx <= tz ? 0 : ty <= tz ? 1 : 2;
    const double t_next = std::min({tx, ty, tz, t1});
    t = std::max(t, t_next);
    if (t >= t1) break;
    cell[axis] += step[axis];
    if (cell[axis] < 0 || cell[axis] >= g.dims[axis]) break;
    const std::uint16_t label = labels_.at(cell[0], cell[1], cell[2]);
    if (label != run_label) {
      emit(run_label, run_start, t);
      run_label = label;
      run_start = t;
    }
  }
  emit(run_label, run_start, t1);
  return out;
}

Representative TwoLevelRayCaster::represent(const Segment& segment, const Ray& ray, std::size_t* samples) const {
  const ObjectStyle& style = scene_.styles[std::size_t(segment.style)];
  const Grid& g = volume_->grid;
  Sampler s;
  s.origin = g.centred_to_index(ray.origin);
  s.dir = ray.dir.cwiseQuotient(g.spacing);
  s.view = ray.dir;
  s.world_origin = ray.origin;
  s.t_enter = segment.t_enter;
  s.t_exit = segment.t_exit;
  s.step = step_;
  s.volume = volume_.get();
  s.samples = samples;

  Representative r;
  r.style = segment.style;
  r.label = segment.label;
  r.t_enter = segment.t_enter;
  r.t_exit = segment.t_exit;
  switch (style.mode) {
    case LocalMode::Dvr:
      if (style.voxel_colours) represent_voxel_colours(s, style, r);
      else represent_dvr(s, style, r);
      break;
    case LocalMode::Mip:
    case LocalMode::Lmip: represent_maximum(s, style, r); break;
    case LocalMode::Surface: represent_surface(s, style, r); break;
    case LocalMode::Xray: represent_xray(s, style, r); break;
    case LocalMode::Contour: represent_contour(s, style, r); break;
  }
  r.intensity = global_mip_key(style.mode, r.value, r.rgba, summary_.range);
  return r;
}

// DVR (thesis §2.3.2): front-to-back over the intervals of the fine step, one sample at
// each interval's midpoint, opacity corrected for the interval's length.
void TwoLevelRayCaster::represent_dvr(const Sampler& s, const ObjectStyle& style, Representative& r) const {
  const std::vector<double> ends = s.points();  // the ends of the sampling intervals
  FrontToBack over;
  for (std::size_t k = 0; k + 1 < ends.size() && !over.saturated(); ++k) {
    const double a = ends[k], b = ends[k + 1];
    const double t = 0.5 * (a + b);
    const Eigen::Vector4f tf = (*style.tf)(s.value(t));
    if (tf[3] <= 0) continue;
    const Eigen::Vector3d p = s.at(t);
    const Eigen::Vector3d normal = normal_from_gradient(gradient(p));
    over.add(dvr_sample(tf, modulation(style, p), (b - a) / voxel_length_, normal, s.view, scene_.material));
  }
  r.value = over.sum[3];
  r.rgba = over.sum * style.opacity;
}

// Pre-classified voxel objects (thesis §4.5, voxel_objects.h) at continuous index position p:
// trilinear interpolation of the premultiplied colours of the voxels of object `label`, the
// voxels of every other object counting as transparent (so that no colour of a neighbouring
// object bleeds in and an object fades out over the half voxel at its border). Clamped to the
// grid like sample_trilinear (core/sampling.h).
Rgba TwoLevelRayCaster::voxel_colour(std::uint16_t label, const Eigen::Vector3d& p_index) const {
  const Grid& g = labels_.grid;
  int i0[3], i1[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    const double c = std::clamp(p_index[a], 0.0, double(g.dims[a] - 1));
    i0[a] = std::min(int(std::floor(c)), g.dims[a] - 1);
    i1[a] = std::min(i0[a] + 1, g.dims[a] - 1);
    f[a] = c - i0[a];
  }
  Rgba sum = Rgba::Zero();
  for (int corner = 0; corner < 8; ++corner) {
    const int x = corner & 1 ? i1[0] : i0[0], y = corner & 2 ? i1[1] : i0[1], z = corner & 4 ? i1[2] : i0[2];
    const double w = (corner & 1 ? f[0] : 1 - f[0]) * (corner & 2 ? f[1] : 1 - f[1]) * (corner & 4 ? f[2] : 1 - f[2]);
    const std::size_t v = g.index(x, y, z);
    if (w == 0 || labels_.labels[v] != label) continue;
    const Eigen::Vector4d c = (*voxel_colours_)[v].cast<double>();
    sum += w * premultiplied(c.head<3>(), c[3]);
  }
  return sum;
}

// Voxel objects (thesis §4.5): DVR of the caller's colours (voxel_colour above), at the
// midpoints of the fine-step intervals, opacity corrected for the interval's length as
// dvr_sample does, no shading; the object opacity applies to the whole representative.
void TwoLevelRayCaster::represent_voxel_colours(const Sampler& s, const ObjectStyle& style, Representative& r) const {
  const std::vector<double> ends = s.points();
  FrontToBack over;
  for (std::size_t k = 0; k + 1 < ends.size() && !over.saturated(); ++k) {
    const double a = ends[k], b = ends[k + 1];
    if (s.samples) ++*s.samples;
    const Rgba c = voxel_colour(r.label, s.at(0.5 * (a + b)));
    if (c[3] <= 0) continue;
    over.add(voxel_colour_sample(c, (b - a) / voxel_length_));
  }
  r.value = over.sum[3];
  r.rgba = over.sum * style.opacity;
}

// MIP and LMIP (thesis §2.3.2, §3.2): the (first local) maximum of the samples, refined
// between its neighbouring samples by golden-section search on the trilinear interpolant.
void TwoLevelRayCaster::represent_maximum(const Sampler& s, const ObjectStyle& style, Representative& r) const {
  const std::vector<double> t = s.points();
  std::vector<double> v(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) v[k] = s.value(t[k]);
  const std::size_t k = style.mode == LocalMode::Lmip ? index_of_first_local_maximum(v, *style.lmip_threshold)
                                                      : index_of_maximum(v);
  double best_t = t[k], best = v[k];
  const double a = t[k > 0 ? k - 1 : k], b = t[k + 1 < t.size() ? k + 1 : k];
  if (b > a) {
    const auto [rt, rv] = refine_maximum([&](double x) { return s.value(x); }, a, b);
    if (rv > best) best_t = rt, best = rv;
  }
  r.value = best;
  r.t_hit = best_t;
  r.rgba = mip_representative(style, best, modulation(style, s.at(best_t)));
}

// Surface (thesis §2.2): the first crossing of the iso-value along the segment, refined by
// bisection on the trilinear interpolant, Phong-shaded with the interpolated gradient. A
// segment that starts above the iso-value hits at its entry.
void TwoLevelRayCaster::represent_surface(const Sampler& s, const ObjectStyle& style, Representative& r) const {
  const double iso = *style.iso;
  const std::vector<double> t = s.points();
  r.value = iso;
  double below = kNaN, above = kNaN;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (s.value(t[k]) >= iso) {
      above = t[k];
      break;
    }
    below = t[k];
  }
  if (std::isnan(above)) return;  // no crossing: a transparent representative
  if (!std::isnan(below)) {
    for (int i = 0; i < 100 && above - below > 1e-12 * std::max(1.0, std::abs(above)); ++i) {
      const double mid = 0.5 * (below + above);
      (s.value(mid) >= iso ? above : below) = mid;
    }
    above = std::abs(s.value(below) - iso) < std::abs(s.value(above) - iso) ? below : above;
  }
  const Eigen::Vector3d p = s.at(above);
  r.t_hit = above;
  r.normal = normal_from_gradient(gradient(p));
  r.rgba = surface_representative(style, r.normal, s.view, scene_.material, modulation(style, p));
}

// X-ray (thesis §2.4.1): the value integral along the segment by the trapezoidal rule over
// the fine samples (exact for values linear along the ray).
void TwoLevelRayCaster::represent_xray(const Sampler& s, const ObjectStyle& style, Representative& r) const {
  const std::vector<double> t = s.points();
  double integral = 0, previous = s.value(t[0]);
  for (std::size_t k = 1; k < t.size(); ++k) {
    const double v = s.value(t[k]);
    integral += 0.5 * (t[k] - t[k - 1]) * (previous + v);
    previous = v;
  }
  r.value = integral;
  r.rgba = xray_representative(style, integral);
}

// Contour rendering (thesis §3.2): the intensity I(P, V) of eq. (3.2) at the fine samples,
// projected by MIP, MIP with depth cueing, LMIP, or opacity-modulated blending; level lines
// as a MIP of g on the level slabs in their own channel.
void TwoLevelRayCaster::represent_contour(const Sampler& s, const ObjectStyle& style, Representative& r) const {
  const ContourStyle& c = style.contour;
  const bool blend = c.compositing == ContourCompositing::Blend;
  const std::vector<double> ends = s.points();
  // Blending samples interval midpoints; the projections sample the points themselves.
  std::vector<double> t;
  if (blend)
    for (std::size_t k = 0; k + 1 < ends.size(); ++k) t.push_back(0.5 * (ends[k] + ends[k + 1]));
  else
    t = ends;

  // Depth in [0, 1] over the bounding sphere, measured along this ray from its point nearest the centre.
  const double centre_t = -s.view.dot(s.world_origin);
  const double radius = summary_.bounding_radius;
  std::vector<double> intensity(t.size());
  double level_lines = 0;
  FrontToBack over;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const Eigen::Vector3d p = s.at(t[k]);
    if (s.samples) ++*s.samples;
    const Eigen::Vector3d grad = gradient(p);
    const double g = contour_surfaceness(c, grad.norm());
    if (g <= 0) continue;
    const double m = modulation(style, p);
    const Eigen::Vector3d normal = normal_from_gradient(grad);
    const double view_weight = contour_view_weight(normal, s.view, c.exponent);
    intensity[k] = g * view_weight * m;
    if (c.compositing == ContourCompositing::MipDepthCue)
      intensity[k] *= depth_cue_weight(c.depth_cue, (t[k] - centre_t + radius) / (2 * radius));
    level_lines = std::max(level_lines, level_line_weight(c.level_lines, p) * g * m);
    if (blend && !over.saturated())
      over.add(contour_blend_sample(c, style.colour, g, view_weight, m, (ends[k + 1] - ends[k]) / voxel_length_,
                                    normal, s.view, scene_.material));
  }
  if (blend) {
    r.value = over.sum[3];
    r.rgba = contour_blend_representative(style, over.sum, level_lines);
    return;
  }
  const std::size_t k = c.compositing == ContourCompositing::Lmip ? index_of_first_local_maximum(intensity, c.lmip_threshold)
                                                                  : index_of_maximum(intensity);
  r.value = intensity[k];
  r.t_hit = t[k];
  r.rgba = contour_representative(style, r.value, level_lines);
}

RayResult TwoLevelRayCaster::cast(const Ray& ray) const {
  RayResult result;
  result.segments = segments(ray);
  FrontToBack front;  // global DVR stops once the representatives in front are opaque
  for (const Segment& seg : result.segments) {
    if (seg.style < 0 || !scene_.styles[std::size_t(seg.style)].visible) continue;
    result.representatives.push_back(represent(seg, ray, &result.samples));
    front.add(result.representatives.back().rgba);
    if (scene_.global == GlobalMode::Dvr && front.saturated()) break;
  }
  result.pixel = composite_global(scene_.global, result.representatives);
  return result;
}

Image TwoLevelRayCaster::render(const Camera& camera, int threads, std::size_t* samples) const {
  Image image(camera.width(), camera.height());
  std::vector<std::size_t> row_samples(std::size_t(camera.height()), 0);
  parallel_for(0, std::size_t(camera.height()), threads, [&](std::size_t y) {
    for (int x = 0; x < camera.width(); ++x) {
      const RayResult r = cast(camera.ray(x + 0.5, double(y) + 0.5));
      image.set(x, int(y), r.pixel.cast<float>());
      row_samples[y] += r.samples;
    }
  });
  if (samples) {
    *samples = 0;
    for (std::size_t n : row_samples) *samples += n;
  }
  return image;
}

}  // namespace fcv
