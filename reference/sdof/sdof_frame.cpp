// The SDOF frame model (sdof_frame.h; TECHNIQUES.md §5, thesis §6.3-6.5): the blur function of
// Fig. 6.3, its per-image calibration (§6.5.1 b), the canvases a box filter writes, and the
// layered composition of §6.4.2 (the most blurred objects first, the sharp ones over them).
// Nothing is validated here: the scene loader (sdof_scene.cpp) checks every parameter.
#include "reference/sdof/sdof_frame.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

namespace fcv::sdof {

double BlurFunction::blur(double relevance) const {
  if (relevance >= threshold) return 0.0;
  return step + (threshold - relevance) / threshold * (max_blur - step);
}

// Two relevances r1 < r2 below t get blurs (r2 - r1) / t * (b_max - s) apart (the linear part
// of Fig. 6.3), so the closest pair of distinct relevances below t sets the slope needed:
// b_max = s + min_difference * t / (r2 - r1). The step from the most relevant blurred object to
// a sharp one is at least s, which the user chose as distinguishable (§6.5.1 a).
BlurFunction calibrate(const BlurFunction& user, double min_difference, double max_blur_limit,
                       const std::vector<double>& relevances) {
  std::vector<double> blurred;
  for (double r : relevances)
    if (r < user.threshold) blurred.push_back(r);
  std::sort(blurred.begin(), blurred.end());
  blurred.erase(std::unique(blurred.begin(), blurred.end()), blurred.end());
  if (blurred.size() < 2) return user;
  double closest = blurred[1] - blurred[0];
  for (std::size_t i = 2; i < blurred.size(); ++i) closest = std::min(closest, blurred[i] - blurred[i - 1]);
  const double needed = user.step + min_difference * user.threshold / closest;
  if (needed <= user.max_blur) return user;
  BlurFunction adapted = user;
  adapted.max_blur = std::max(user.max_blur, std::min(needed, max_blur_limit));
  return adapted;
}

// Sample k (offset from the centre) meets the box [-b/2, b/2] iff k - 1/2 < b/2, so the
// farthest touched sample is ceil((b - 1) / 2); b <= 1 touches the centre only.
int blur_reach(double b) { return b <= 1.0 ? 0 : int(std::ceil((b - 1.0) / 2.0)); }

Canvas grown_layer(const Object& object, int frame_width, int frame_height, int pad) {
  Canvas canvas;
  const int x0 = std::max(0, object.x0 - pad), y0 = std::max(0, object.y0 - pad);
  const int x1 = std::min(frame_width, object.x0 + object.layer.width + pad);
  const int y1 = std::min(frame_height, object.y0 + object.layer.height + pad);
  canvas.x0 = x0;
  canvas.y0 = y0;
  if (x1 <= x0 || y1 <= y0) return canvas;  // entirely outside the frame: an empty canvas
  canvas.image = Image(x1 - x0, y1 - y0);
  // The layer's pixels inside the canvas (which is inside the frame).
  const int lx0 = std::max(x0, object.x0), lx1 = std::min(x1, object.x0 + object.layer.width);
  const int ly0 = std::max(y0, object.y0), ly1 = std::min(y1, object.y0 + object.layer.height);
  for (int y = ly0; y < ly1; ++y)
    for (int x = lx0; x < lx1; ++x) {
      const float* src = object.layer.at(x - object.x0, y - object.y0);
      float* dst = canvas.image.at(x - x0, y - y0);
      std::copy(src, src + 4, dst);
    }
  return canvas;
}

void composite_over(Image& frame, const Canvas& canvas) {
  const int w = canvas.image.width, h = canvas.image.height;
  for (int y = 0; y < h; ++y) {
    const int fy = canvas.y0 + y;
    if (fy < 0 || fy >= frame.height) continue;
    for (int x = 0; x < w; ++x) {
      const int fx = canvas.x0 + x;
      if (fx < 0 || fx >= frame.width) continue;
      const float* src = canvas.image.at(x, y);
      float* dst = frame.at(fx, fy);
      const float keep = 1.0f - src[3];
      for (int c = 0; c < 4; ++c) dst[c] = src[c] + keep * dst[c];
    }
  }
}

std::vector<std::size_t> composition_order(const Frame& frame) {
  std::vector<std::size_t> order(frame.objects.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const Object& oa = frame.objects[a];
    const Object& ob = frame.objects[b];
    if (oa.background != ob.background) return oa.background;
    return !oa.background && oa.blur > ob.blur;
  });
  return order;
}

void add_frame_counters(const Frame& frame, double blurred_pixels, std::map<std::string, double>& counters) {
  std::set<double> distinct;
  double max_blur = 0;
  for (const Object& o : frame.objects) {
    distinct.insert(o.blur);
    max_blur = std::max(max_blur, o.blur);
  }
  counters["objects"] = double(frame.objects.size());
  counters["distinct_blurs"] = double(distinct.size());
  counters["blurred_pixels"] = blurred_pixels;
  counters["max_blur"] = max_blur;
}

Image compose_frame(const Frame& frame, const BoxBlur& blur) { return compose_frame(frame, blur, nullptr); }

Image compose_frame(const Frame& frame, const BoxBlur& blur, const CanvasInspector& inspect) {
  Image image(frame.width, frame.height);
  for (std::size_t i : composition_order(frame)) {
    const Object& object = frame.objects[i];
    const bool blurred = object.blur > 0.0;
    Canvas canvas = grown_layer(object, frame.width, frame.height, blurred ? blur_reach(object.blur) : 0);
    if (canvas.image.width == 0) continue;
    if (blurred) {
      if (inspect) {
        const Canvas sharp = canvas;
        blur(canvas.image, object.blur);
        inspect(i, sharp, canvas);
      } else {
        blur(canvas.image, object.blur);
      }
    }
    composite_over(image, canvas);
  }
  return image;
}

std::vector<int> footprint_counts(const Frame& frame) {
  std::vector<int> counts(std::size_t(frame.width) * std::size_t(frame.height), 0);
  for (const Object& o : frame.objects) {
    const Canvas c = grown_layer(o, frame.width, frame.height, 0);
    for (int y = 0; y < c.image.height; ++y)
      for (int x = 0; x < c.image.width; ++x)
        if (c.image.at(x, y)[3] > 0) ++counts[std::size_t(c.y0 + y) * std::size_t(frame.width) + std::size_t(c.x0 + x)];
  }
  return counts;
}

BlurSpill blur_spill(const Canvas& sharp, const Canvas& blurred, const std::vector<int>& footprint, int frame_width) {
  BlurSpill s;
  for (int y = 0; y < sharp.image.height; ++y)
    for (int x = 0; x < sharp.image.width; ++x) {
      const double own = sharp.image.at(x, y)[3], spread = blurred.image.at(x, y)[3];
      s.own_mass += own;
      if (own > 0) continue;
      s.outside_mass += spread;
      if (footprint[std::size_t(sharp.y0 + y) * std::size_t(frame_width) + std::size_t(sharp.x0 + x)] > 0) s.neighbour_mass += spread;
    }
  return s;
}

}  // namespace fcv::sdof
