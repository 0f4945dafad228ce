// Variant "accum8" of technique "sdof": an emulation of the 2001 hardware path (thesis §6.6,
// TECHNIQUES.md §5) — the layer's shifted copies weighted and accumulated in an 8-bit frame
// buffer — kept faithful, not fast, so that its error against b can be charted: the paper's
// known failure is that each weighted copy loses its fraction of a level, so small values
// vanish and grey levels merge as b grows (accum8_levels_kept).
//
// The rounding, as blending into an 8-bit buffer does it: the canvas is quantized once
// (level = round(255 v), v clamped to [0, 1]); a copy weighted by w adds floor(w * level) (the
// product truncated to a whole level); a sum saturates at 255. Weights are box_weights' (the
// same generalized box as the reference), exact. Rows, then columns (separable, as the
// hardware path drew a row pass and a column pass).
//   b <= kAccum8DirectMaxBlur: direct, every tap one weighted copy.
//   larger b: the taps in consecutive groups of kAccum8AuxiliaryTaps from the left; an
//     auxiliary buffer per group holds the sum of its copies weighted relative to the group
//     (interior groups: four copies at 1/4, one buffer shared by all of them, shifted), then
//     each group's buffer is added with the group's weight. Two truncations per tap path, but
//     with weights >= 1/4 at the first one.
// The blurred canvas is the 8-bit buffer read back as level / 255; the frame is composed in
// float (composite_over), so only the blur is quantized. Threads over rows, then over columns.
#include "accelerated/sdof/fast_blur.h"
#include "accelerated/sdof/sdof_variant.h"
#include "core/parallel.h"
#include "reference/sdof/box_filter.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <vector>

namespace fcv::sdof {

namespace accum8_detail {

constexpr int kAccum8Channels = 4;
constexpr int kMaxLevel = kAccum8Levels - 1;
constexpr double kQuarterWeight = 1.0 / kAccum8AuxiliaryTaps;

// One weighted copy added to an 8-bit sum: the product truncated, the sum saturated.
inline int add_copy(int sum, double weight, int level) { return std::min(kMaxLevel, sum + int(std::floor(weight * level))); }

struct TapGroup {
  int first = 0;                 // offset of the group's first tap
  double weight = 0;             // the sum of its taps' weights
  std::vector<double> relative;  // each tap's weight / the group's
  bool quarters = false;         // four taps of 1/4: the shared auxiliary buffer
};

struct Accum8Plan {
  int reach = 0;
  std::vector<double> weights;   // box_weights(b), offsets -reach..reach
  bool direct = true;
  std::vector<TapGroup> groups;  // the auxiliary sums (not direct)
};

Accum8Plan plan_for(double b) {
  Accum8Plan p;
  p.weights = box_weights(b);
  p.reach = int(p.weights.size() / 2);
  p.direct = b <= kAccum8DirectMaxBlur;
  if (p.direct) return p;
  for (int first = -p.reach; first <= p.reach; first += kAccum8AuxiliaryTaps) {
    TapGroup g;
    g.first = first;
    const int last = std::min(p.reach, first + kAccum8AuxiliaryTaps - 1);
    for (int k = first; k <= last; ++k) g.weight += p.weights[std::size_t(k + p.reach)];
    if (g.weight == 0.0) continue;  // border taps of weight 0
    for (int k = first; k <= last; ++k) g.relative.push_back(p.weights[std::size_t(k + p.reach)] / g.weight);
    g.quarters = g.relative.size() == std::size_t(kAccum8AuxiliaryTaps) &&
                 std::all_of(g.relative.begin(), g.relative.end(), [](double r) { return r == kQuarterWeight; });
    p.groups.push_back(std::move(g));
  }
  return p;
}

// One line of n levels, `padded` holding them at [reach, reach + n) with `reach` zeros (plus the
// group slack) on each side; writes n levels to out.
void accumulate_line(const Accum8Plan& p, const std::vector<int>& padded, int n, std::vector<int>& quarters,
                     int* out) {
  const int r = p.reach;
  auto at = [&](int x) { return padded[std::size_t(x + r)]; };  // x in [-reach, n + reach)
  if (p.direct) {
    for (int x = 0; x < n; ++x) {
      int sum = 0;
      for (int k = -r; k <= r; ++k) sum = add_copy(sum, p.weights[std::size_t(k + r)], at(x + k));
      out[x] = sum;
    }
    return;
  }
  // The shared auxiliary buffer: quarters[x + r] = four quarter-weighted copies starting at x.
  quarters.assign(std::size_t(n + 2 * r), 0);
  for (int x = -r; x + kAccum8AuxiliaryTaps - 1 < n + r; ++x) {
    int sum = 0;
    for (int j = 0; j < kAccum8AuxiliaryTaps; ++j) sum = add_copy(sum, kQuarterWeight, at(x + j));
    quarters[std::size_t(x + r)] = sum;
  }
  for (int x = 0; x < n; ++x) {
    int sum = 0;
    for (const TapGroup& g : p.groups) {
      int aux = 0;
      if (g.quarters) {
        aux = quarters[std::size_t(x + g.first + r)];
      } else {
        for (std::size_t j = 0; j < g.relative.size(); ++j) aux = add_copy(aux, g.relative[j], at(x + g.first + int(j)));
      }
      sum = add_copy(sum, g.weight, aux);
    }
    out[x] = sum;
  }
}

// A pass along lines of n levels; line l's level i at base(l) + i * step (in the level array).
template <typename Base>
void accumulate_pass(const Accum8Plan& p, std::vector<int>& levels, std::size_t lines, int n, std::size_t step,
                     Base base, int threads) {
  parallel_for(0, lines, threads, [&](std::size_t l) {
    std::vector<int> padded(std::size_t(n + 2 * p.reach), 0), quarters, out(n, 0);
    const std::size_t b0 = base(l);
    for (int i = 0; i < n; ++i) padded[std::size_t(i + p.reach)] = levels[b0 + std::size_t(i) * step];
    accumulate_line(p, padded, n, quarters, out.data());
    for (int i = 0; i < n; ++i) levels[b0 + std::size_t(i) * step] = out[std::size_t(i)];
  });
}

int accum8_line_centre(const Accum8Plan& p, int level) {
  const int n = 4 * p.reach + 3;  // the centre's taps (and its groups') all inside the line
  std::vector<int> padded(std::size_t(n + 2 * p.reach), 0), quarters, out(n, 0);
  for (int i = 0; i < n; ++i) padded[std::size_t(i + p.reach)] = level;
  accumulate_line(p, padded, n, quarters, out.data());
  return out[std::size_t(n / 2)];
}

}  // namespace accum8_detail

void box_blur_accum8(Image& canvas, double b, int threads) {
  using namespace accum8_detail;
  const int w = canvas.width, h = canvas.height;
  if (w == 0 || h == 0) return;
  const Accum8Plan p = plan_for(b);
  std::vector<int> levels(canvas.pixels.size());
  for (std::size_t i = 0; i < levels.size(); ++i)
    levels[i] = int(std::lround(std::clamp(double(canvas.pixels[i]), 0.0, 1.0) * kMaxLevel));
  if (p.reach > 0) {
    const std::size_t row = std::size_t(w) * kAccum8Channels;
    // Rows: line (y, c) at y * row + c, step one pixel.
    accumulate_pass(p, levels, std::size_t(h) * kAccum8Channels, w, kAccum8Channels,
                    [&](std::size_t l) { return (l / kAccum8Channels) * row + l % kAccum8Channels; }, threads);
    // Columns: line (x, c) at x * 4 + c, step one row.
    accumulate_pass(p, levels, row, h, row, [](std::size_t l) { return l; }, threads);
  }
  for (std::size_t i = 0; i < levels.size(); ++i) canvas.pixels[i] = float(levels[i]) / float(kMaxLevel);
}

int accum8_constant_level(int level, double b) {
  using namespace accum8_detail;
  const Accum8Plan p = plan_for(b);
  if (p.reach == 0) return level;
  return accum8_line_centre(p, accum8_line_centre(p, level));
}

double accum8_levels_kept(double b) {
  std::set<int> distinct;
  for (int level = 0; level < kAccum8Levels; ++level) distinct.insert(accum8_constant_level(level, b));
  return double(distinct.size()) / double(kAccum8Levels);
}

namespace accum8_detail {

class SdofAccum8 : public SdofBlurVariant {
 protected:
  BoxBlur box_blur() override {
    return [this](Image& canvas, double b) { box_blur_accum8(canvas, b, threads_); };
  }
  // The worst object's share of distinct grey levels left (the failure the suite charts),
  // computed untimed.
  void prepare_blur(const Scene&, const RenderSettings&) override {
    levels_kept_ = 1.0;
    for (const Object& o : scene_.frame.objects)
      if (o.blur > 0) levels_kept_ = std::min(levels_kept_, accum8_levels_kept(o.blur));
  }
  void finish(RenderOutput& out) override { out.counters["levels_kept_min"] = levels_kept_; }

 private:
  double levels_kept_ = 1.0;
};

}  // namespace accum8_detail

FCV_REGISTER_VARIANT_FOR_MODES(sdof_accum8, "sdof", "accum8",
                               "emulation of the 2001 8-bit accumulation path (truncated weighted copies; direct for b <= 4, "
                               "auxiliary sums of four above)",
                               false, std::vector<std::string>{"render"},
                               [] { return std::make_unique<accum8_detail::SdofAccum8>(); });

}  // namespace fcv::sdof
