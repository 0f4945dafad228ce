// Variant "running-sums" of technique "sdof" (the fast path; TECHNIQUES.md §5, thesis §6.6):
// the generalized box of size b as separable running sums — per pixel one add and one subtract
// of the sliding window sum plus the two weighted border samples, so the cost per pixel does
// not depend on b (fast_blur.h). Blocks of kRunningSumColumns columns, threads over blocks, each
// block's row pass fused with its column pass through a ring of rows (the canvas is read once and
// the result written once, out of place): every output written by one thread, the same for any
// thread count. Window sums in double, one RGBA pixel per 256-bit vector (GCC/Clang vector
// extension).
//
// Frame level: Grouping::Disjoint (fast_blur.h) — objects of equal b whose grown layers do not
// overlap share one canvas when that costs less than separate canvases; the frame equals the
// reference's up to float rounding (the blur is linear and the blurred supports are disjoint).
//
// Variant "running-sums-per-b" (a design beyond the 2001 paths), the same filter with
// Grouping::PerBlur: each distinct b blurred once, every object of that b composited (in
// composition order) onto one canvas, their bounding box. Where objects of equal b overlap it
// blurs A over B where the reference composites blur(A) over blur(B): the colour sums agree,
// the coverage does not; the suite measures that. Objects of one b far apart make one canvas of
// their bounding box, which costs pixels.
#include "accelerated/sdof/fast_blur.h"
#include "accelerated/sdof/sdof_variant.h"
#include "core/parallel.h"
#include "reference/sdof/box_filter.h"

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <vector>

namespace fcv::sdof {

namespace running_sums_detail {

typedef double Rgba64 __attribute__((vector_size(32)));  // one RGBA pixel in double
constexpr int kChannels = 4;

// Pixels move between float memory and the double sums only through these helpers, which take
// the vectors by reference (no vector passed or returned by value: the same ABI with or without
// AVX enabled).
inline void add_pixel(Rgba64& acc, const float* p) { acc += Rgba64{p[0], p[1], p[2], p[3]}; }
// The window slid by one: + entering - leaving (the difference of two floats, exact in double).
inline void slide(Rgba64& sum, const float* entering, const float* leaving) {
  sum += Rgba64{entering[0], entering[1], entering[2], entering[3]} - Rgba64{leaving[0], leaving[1], leaving[2], leaving[3]};
}
// out = inner * sum + border * (the two border samples), rounded to float.
inline void store_box(float* out, const Rgba64& sum, const float* border_a, const float* border_b, const BoxTaps& taps) {
  const Rgba64 borders = Rgba64{border_a[0], border_a[1], border_a[2], border_a[3]} + Rgba64{border_b[0], border_b[1], border_b[2], border_b[3]};
  const Rgba64 v = taps.inner * sum + taps.border * borders;
  for (int c = 0; c < kChannels; ++c) out[c] = float(v[c]);
}

constexpr float kZeroPixel[kChannels] = {0, 0, 0, 0};
inline const float* pixel_or_zero(const float* row, int x, int w) {
  return (x < 0 || x >= w) ? kZeroPixel : row + std::size_t(x) * kChannels;
}

// Outputs [x0, x0 + n) of one row of w pixels, zero outside, into out[0, n): output x = inner *
// (window x - m .. x + m) + border * (pixels x - m - 1 and x + m + 1), the window sum slid by one
// add and one subtract. Outputs whose reads all fall inside the row take the loop without bounds
// checks.
void blur_row_span(const float* in, int w, int x0, int n, const BoxTaps& taps, float* out) {
  const int m = taps.interior, x1 = x0 + n;
  Rgba64 sum = {0, 0, 0, 0};
  for (int k = std::max(0, x0 - m); k <= std::min(w - 1, x0 + m); ++k) add_pixel(sum, in + std::size_t(k) * kChannels);
  auto checked = [&](int x) {
    const float* entering = pixel_or_zero(in, x + m + 1, w);
    store_box(out + std::size_t(x - x0) * kChannels, sum, pixel_or_zero(in, x - m - 1, w), entering, taps);
    slide(sum, entering, pixel_or_zero(in, x - m, w));
  };
  const int inside_begin = std::clamp(m + 1, x0, x1), inside_end = std::clamp(w - m - 1, inside_begin, x1);
  int x = x0;
  for (; x < inside_begin; ++x) checked(x);
  for (; x < inside_end; ++x) {
    const float* p = in + std::size_t(x) * kChannels;
    const float* entering = p + std::size_t(m + 1) * kChannels;
    store_box(out + std::size_t(x - x0) * kChannels, sum, p - std::size_t(m + 1) * kChannels, entering, taps);
    slide(sum, entering, p - std::size_t(m) * kChannels);
  }
  for (; x < x1; ++x) checked(x);
}

// Columns [x0, x0 + n) of the blur of `in` into `out` (same size), both passes fused: the row
// pass of each row, for these columns only, goes into a ring of 2 m + 3 rows (the rows the
// column window and its two border samples need) just before the column pass reaches it, and
// the column pass keeps one window sum per column. `in` is only read, so blocks run in parallel.
void blur_column_block(const Image& in, Image& out, int x0, int n, const BoxTaps& taps) {
  const int h = in.height, m = taps.interior, ring_rows = 2 * m + 3;
  const std::size_t span = std::size_t(n) * kChannels;
  // Per worker thread, kept between blocks: every ring row is filled before it is read.
  thread_local std::vector<float> ring, zero;
  thread_local std::vector<Rgba64> sums;
  if (ring.size() < std::size_t(ring_rows) * span) ring.resize(std::size_t(ring_rows) * span);
  zero.assign(span, 0.0f);
  sums.assign(std::size_t(n), Rgba64{0, 0, 0, 0});
  auto slot = [&](int y) { return ring.data() + std::size_t(y % ring_rows) * span; };
  auto row = [&](int y) -> const float* { return (y < 0 || y >= h) ? zero.data() : slot(y); };
  auto fill = [&](int y) {
    if (y >= 0 && y < h) blur_row_span(in.at(0, y), in.width, x0, n, taps, slot(y));
  };
  for (int y = 0; y <= std::min(h - 1, m); ++y) {
    fill(y);
    for (int c = 0; c < n; ++c) add_pixel(sums[std::size_t(c)], row(y) + c * kChannels);
  }
  for (int y = 0; y < h; ++y) {
    fill(y + m + 1);
    const float* top_border = row(y - m - 1);
    const float* bottom_border = row(y + m + 1);
    const float* leaving = row(y - m);
    float* o = out.at(x0, y);
    for (int c = 0; c < n; ++c) {
      store_box(o + c * kChannels, sums[std::size_t(c)], top_border + c * kChannels, bottom_border + c * kChannels, taps);
      slide(sums[std::size_t(c)], bottom_border + c * kChannels, leaving + c * kChannels);
    }
  }
}

struct Rect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  std::size_t area() const { return std::size_t(x1 - x0) * std::size_t(y1 - y0); }
  bool overlaps(const Rect& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
  Rect united(const Rect& o) const { return {std::min(x0, o.x0), std::min(y0, o.y0), std::max(x1, o.x1), std::max(y1, o.y1)}; }
};
Rect rect_of(const Canvas& c) { return {c.x0, c.y0, c.x0 + c.image.width, c.y0 + c.image.height}; }

// One shared canvas: its members' grown layers (in composition order) and their bounds.
struct CanvasGroup {
  double blur = 0;
  std::vector<Canvas> members;
  std::vector<Rect> rects;
  Rect bounds;
  std::size_t member_area = 0;
};

}  // namespace running_sums_detail

BoxTaps box_taps(double b) {
  const std::vector<double> w = box_weights(b);
  const int reach = int(w.size() / 2);
  BoxTaps taps;
  taps.inner = w[std::size_t(reach)];
  while (taps.interior < reach && w[std::size_t(reach + taps.interior + 1)] == taps.inner) ++taps.interior;
  if (taps.interior < reach) taps.border = w[std::size_t(reach + taps.interior + 1)];
  for (int k = taps.interior + 2; k <= reach; ++k)
    if (w[std::size_t(reach + k)] != 0.0) throw std::logic_error("box_weights: not a generalized box (a weight past the border sample)");
  return taps;
}

void box_blur_running_sums(Image& canvas, double b, int threads) {
  using namespace running_sums_detail;
  if (canvas.width == 0 || canvas.height == 0) return;
  const BoxTaps taps = box_taps(b);
  if (taps.interior == 0 && taps.border == 0.0) return;  // b <= 1: the identity
  // Out of place into a buffer of the calling thread's, swapped with the canvas's pixels after
  // (no copy back; the buffer keeps its memory between canvases, so no page faults per blur).
  // Blocks of kRunningSumColumns columns, fixed whatever the thread count.
  thread_local std::vector<float> blurred;
  Image out;
  out.width = canvas.width;
  out.height = canvas.height;
  out.pixels.swap(blurred);
  out.pixels.resize(canvas.pixels.size());
  const std::size_t blocks = std::size_t((canvas.width + kRunningSumColumns - 1) / kRunningSumColumns);
  parallel_for(0, blocks, threads, [&](std::size_t blk) {
    const int x0 = int(blk) * kRunningSumColumns;
    blur_column_block(canvas, out, x0, std::min(kRunningSumColumns, canvas.width - x0), taps);
  });
  canvas.pixels.swap(out.pixels);
  blurred.swap(out.pixels);
}

Image compose_frame_grouped(const Frame& frame, const BoxBlur& blur, Grouping grouping, GroupingStats* stats) {
  using namespace running_sums_detail;
  Image image(frame.width, frame.height);
  GroupingStats counted;
  auto flush = [&](CanvasGroup& g) {
    if (g.members.empty()) return;
    Canvas shared;
    if (g.members.size() == 1) {
      shared = std::move(g.members.front());
    } else {
      shared.x0 = g.bounds.x0;
      shared.y0 = g.bounds.y0;
      shared.image = Image(g.bounds.x1 - g.bounds.x0, g.bounds.y1 - g.bounds.y0);
      for (Canvas& member : g.members) {
        member.x0 -= g.bounds.x0;
        member.y0 -= g.bounds.y0;
        composite_over(shared.image, member);
      }
      counted.grouped_objects += g.members.size() - 1;
    }
    counted.canvases += 1;
    counted.canvas_pixels += shared.image.pixels.size() / 4;
    blur(shared.image, g.blur);
    composite_over(image, shared);
    g = CanvasGroup{};
  };
  CanvasGroup group;
  for (std::size_t i : composition_order(frame)) {
    const Object& object = frame.objects[i];
    if (object.blur <= 0.0) {  // sharp: drawn as it is, in order
      flush(group);
      composite_over(image, grown_layer(object, frame.width, frame.height, 0));
      continue;
    }
    Canvas canvas = grown_layer(object, frame.width, frame.height, blur_reach(object.blur));
    if (canvas.image.width == 0) continue;
    const Rect r = rect_of(canvas);
    bool joins = !group.members.empty() && group.blur == object.blur;
    if (joins && grouping == Grouping::Disjoint) {
      for (const Rect& m : group.rects) joins = joins && !m.overlaps(r);
      joins = joins && group.bounds.united(r).area() <= group.member_area + r.area() + kGroupOverheadPixels;
    }
    if (!joins) flush(group);
    group.blur = object.blur;
    group.bounds = group.members.empty() ? r : group.bounds.united(r);
    group.member_area += r.area();
    group.rects.push_back(r);
    group.members.push_back(std::move(canvas));
  }
  flush(group);
  if (stats) *stats = counted;
  return image;
}

namespace running_sums_detail {

// The running sums with canvases shared per Grouping: Disjoint for "running-sums" (the
// reference's frame), PerBlur for "running-sums-per-b" (one canvas per distinct b).
class SdofRunningSums : public SdofBlurVariant {
 public:
  explicit SdofRunningSums(Grouping grouping) : grouping_(grouping) {}

 protected:
  BoxBlur box_blur() override {
    return [this](Image& canvas, double b) { box_blur_running_sums(canvas, b, threads_); };
  }
  Image compose(const Frame& frame, const BoxBlur& blur, RenderOutput& out) override {
    GroupingStats stats;
    Image image = compose_frame_grouped(frame, blur, grouping_, &stats);
    out.counters["grouped_objects"] = double(stats.grouped_objects);
    return image;
  }

 private:
  Grouping grouping_;
};

}  // namespace running_sums_detail

FCV_REGISTER_VARIANT_FOR_MODES(sdof_running_sums, "sdof", "running-sums",
                               "separable running sums in double (cost per pixel independent of b), column blocks, "
                               "disjoint objects of equal b on shared canvases",
                               false, std::vector<std::string>{"render"},
                               [] { return std::make_unique<running_sums_detail::SdofRunningSums>(Grouping::Disjoint); });
FCV_REGISTER_VARIANT_FOR_MODES(sdof_running_sums_per_b, "sdof", "running-sums-per-b",
                               "running sums, each distinct b blurred once on one canvas of all its objects (differs "
                               "from the reference where objects of equal b overlap)",
                               false, std::vector<std::string>{"render"},
                               [] { return std::make_unique<running_sums_detail::SdofRunningSums>(Grouping::PerBlur); });

}  // namespace fcv::sdof
