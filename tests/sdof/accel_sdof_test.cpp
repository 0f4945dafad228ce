// The fast sdof box filters (accelerated/sdof/fast_blur.h) against the reference generalized box
// (reference/sdof/box_filter.h) on fresh random canvases — random sizes, random b including
// non-integer b, b < 1 and b larger than the canvas — with the bounds fast_blur.h states:
// running sums within kRunningSumsErrorUlps and the summed-area table within kSatErrorUlps
// (units of FLT_EPSILON times the canvas's largest value), and a blur one pixel off as the
// negative control; bit-identical results at 1 and 2 threads; the quarter method's and the
// 8-bit emulation's errors (the bounds they meet, per b range); the shared-canvas composition;
// and whole "shapes" frames of every fast variant against the reference variant.
#include "accelerated/sdof/fast_blur.h"
#include "accelerated/sdof/opencl_blur.h"
#include "core/registry.h"
#include "reference/sdof/box_filter.h"
#include "tests/sdof/accel_test_util.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <random>
#include <string>

namespace fcv::test {
namespace {

using namespace sdof_accel;
using sdof::BoxTaps;

using FastBlur = std::function<void(Image&, double, int)>;

Image blurred(Image img, const FastBlur& blur, double b, int threads) {
  blur(img, b, threads);
  return img;
}
Image reference_blurred(Image img, double b) {
  sdof::box_blur_reference(img, b);
  return img;
}

// Random cases: sizes 1..72, b from the interesting values, uniform in (1, 40), and past the canvas.
struct BlurCase {
  int w, h;
  double b;
};
std::vector<BlurCase> random_cases(std::mt19937& rng, int count) {
  const double fixed[] = {0.3, 1.0, 1.2, 2.0, 2.5, 3.0, 4.0, 4.4, 7.75};
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<BlurCase> cases;
  for (int i = 0; i < count; ++i) {
    BlurCase c{1 + int(rng() % 72), 1 + int(rng() % 72), 0};
    const int pick = i % 12;
    if (pick < 9) c.b = fixed[pick];
    else if (pick < 11) c.b = 1 + 39 * u(rng);
    else c.b = 2.0 * std::max(c.w, c.h) + 3.7 * u(rng);  // larger than the canvas
    cases.push_back(c);
  }
  return cases;
}

TEST(SdofAccel, BoxTapsReadOffBoxWeights) {
  // b = 4: centre and +-1 whole (1/4), +-2 half covered (1/8).
  BoxTaps t = sdof::box_taps(4.0);
  EXPECT_EQ(t.interior, 1);
  EXPECT_DOUBLE_EQ(t.inner, 0.25);
  EXPECT_DOUBLE_EQ(t.border, 0.125);
  // b = 3: +-1 whole, the border sample's coverage 0.
  t = sdof::box_taps(3.0);
  EXPECT_EQ(t.interior, 1);
  EXPECT_DOUBLE_EQ(t.inner, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(t.border, 0.0);
  // b = 5.5: +-2 whole (1/5.5), +-3 covers 2.75 - 2.5 = 0.25 of its pixel.
  t = sdof::box_taps(5.5);
  EXPECT_EQ(t.interior, 2);
  EXPECT_DOUBLE_EQ(t.border, 0.25 / 5.5);
  // b <= 1: the identity.
  t = sdof::box_taps(0.6);
  EXPECT_EQ(t.interior, 0);
  EXPECT_DOUBLE_EQ(t.inner, 1.0);
  EXPECT_DOUBLE_EQ(t.border, 0.0);
}

// The two exact fast paths within their float bounds of the reference, and not within them of
// the reference one pixel larger (the negative control: the bound can fail).
void expect_exact_path(const FastBlur& blur, double ulps, const char* name) {
  std::mt19937 rng(1601);
  int controls = 0;
  for (const BlurCase& c : random_cases(rng, 96)) {
    SCOPED_TRACE(std::string(name) + " " + std::to_string(c.w) + "x" + std::to_string(c.h) + " b=" + std::to_string(c.b));
    const Image in = random_canvas(rng, c.w, c.h);
    const Image fast = blurred(in, blur, c.b, 1);
    const double bound = float_bound(ulps, in);
    EXPECT_LE(max_abs_difference(fast, reference_blurred(in, c.b)), bound);
    EXPECT_GE(psnr_db(fast, reference_blurred(in, c.b)), 45.0);
    if (c.b >= 2 && c.b < 20 && c.w >= 8 && c.h >= 8) {
      EXPECT_GT(max_abs_difference(fast, reference_blurred(in, c.b + 1)), bound);
      ++controls;
    }
  }
  EXPECT_GE(controls, 10);
}

TEST(SdofAccel, RunningSumsMatchReferenceWithinTwoFloatUlps) {
  expect_exact_path(sdof::box_blur_running_sums, sdof::kRunningSumsErrorUlps, "running-sums");
}

TEST(SdofAccel, SummedAreaTableMatchesReferenceWithinOneFloatUlp) {
  expect_exact_path(sdof::box_blur_sat, sdof::kSatErrorUlps, "sat");
}

// The OpenCL kernel (Kahan-compensated float running sums) within kOpenClErrorUlps; without a
// device (or in a build without OpenCL) the fallback is the CPU running sums, and says so.
TEST(SdofAccel, OpenClMatchesReferenceWithinFourFloatUlps) {
  sdof::OpenClBoxBlur cl(1);
  if (!cl.fallback().empty()) GTEST_SKIP() << "no OpenCL here: " << cl.fallback();
  EXPECT_EQ(cl.code_path().rfind("opencl: ", 0), 0u) << cl.code_path();
  expect_exact_path([&](Image& img, double b, int) { cl.blur(img, b); }, sdof::kOpenClErrorUlps, "opencl");
}

TEST(SdofAccel, OpenClWithoutPlatformFallsBackToRunningSums) {
  sdof::sdof_opencl_test_hooks().hide_platforms = true;
  sdof::OpenClBoxBlur cl(1);
  sdof::sdof_opencl_test_hooks().hide_platforms = false;
  EXPECT_NE(cl.fallback().find("no OpenCL platform"), std::string::npos) << cl.fallback();
  EXPECT_EQ(cl.code_path(), "cpu");
  std::mt19937 rng(5);
  const Image in = random_canvas(rng, 40, 30);
  Image a = in;
  cl.blur(a, 6.5);
  EXPECT_EQ(a.pixels, blurred(in, sdof::box_blur_running_sums, 6.5, 1).pixels);
}

// The window sums do not drift along a long row: the bound holds at the far end of 20000 pixels
// as at its start (float window sums updated 20000 times would drift by ~1e-4 here).
TEST(SdofAccel, RunningSumsDoNotDriftAlongLongRows) {
  std::mt19937 rng(7);
  const Image in = random_canvas(rng, 20000, 3);
  for (double b : {7.3, 64.0}) {
    const Image fast = blurred(in, sdof::box_blur_running_sums, b, 1);
    const Image ref = reference_blurred(in, b);
    double tail = 0;
    for (int y = 0; y < in.height; ++y)
      for (int x = in.width - 200; x < in.width; ++x)
        for (int c = 0; c < 4; ++c) tail = std::max(tail, std::abs(double(fast.at(x, y)[c]) - double(ref.at(x, y)[c])));
    EXPECT_LE(tail, float_bound(sdof::kRunningSumsErrorUlps, in)) << "b=" << b;
  }
}

TEST(SdofAccel, EveryFastPathIsBitIdenticalAtOneAndTwoThreads) {
  const std::pair<const char*, FastBlur> paths[] = {{"running-sums", sdof::box_blur_running_sums},
                                                    {"sat", sdof::box_blur_sat},
                                                    {"quarter", sdof::box_blur_quarter},
                                                    {"accum8", sdof::box_blur_accum8}};
  std::mt19937 rng(99);
  for (const auto& [name, blur] : paths)
    for (double b : {0.5, 3.3, 8.0, 26.5, 64.0}) {
      // One large canvas per path, so that the second thread surely takes part.
      const bool large = b == 8.0;
      const Image in = random_canvas(rng, large ? 1100 : 150 + int(rng() % 60), large ? 700 : 90 + int(rng() % 60));
      EXPECT_EQ(blurred(in, blur, b, 1).pixels, blurred(in, blur, b, 2).pixels) << name << " b=" << b;
    }
}

// The quarter method: the running sums bit for bit up to b = 20; above, a smoothed and
// block-shifted box whose error depends on the content's scale against b. On random canvases of
// 8-pixel blocks, measured: PSNR 50.4 dB, max abs 0.024 at b = 21, falling with b (72 dB,
// 0.0028 at b = 128: the extra smoothing of the 2 x 2 average and the bilinear tent matters
// less next to a wider box); asserted: PSNR >= 48 dB and max abs <= 0.03 over b in (20, 128],
// and the error far above the exact paths' (it is not the same filter).
TEST(SdofAccel, QuarterMethodErrorAgainstBlur) {
  std::mt19937 rng(2001);
  for (double b : {6.5, 20.0}) {
    const Image in = random_canvas(rng, 70, 50);
    EXPECT_EQ(blurred(in, sdof::box_blur_quarter, b, 1).pixels, blurred(in, sdof::box_blur_running_sums, b, 1).pixels);
  }
  constexpr int kBlock = 8;
  for (double b : {21.0, 24.5, 32.0, 48.0, 64.0, 96.0, 128.0}) {
    const int w = 160 + int(rng() % 40), h = 120 + int(rng() % 40);
    const Image noise = random_canvas(rng, w / kBlock + 1, h / kBlock + 1);
    Image in(w, h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) std::copy(noise.at(x / kBlock, y / kBlock), noise.at(x / kBlock, y / kBlock) + 4, in.at(x, y));
    const Image q = blurred(in, sdof::box_blur_quarter, b, 1), ref = reference_blurred(in, b);
    const double psnr = psnr_db(q, ref), worst = max_abs_difference(q, ref);
    std::printf("quarter b=%6.1f  PSNR %6.2f dB  max abs %.5f\n", b, psnr, worst);
    EXPECT_GE(psnr, 48.0) << "b=" << b;
    EXPECT_LE(worst, 0.03) << "b=" << b;
    EXPECT_GT(worst, float_bound(sdof::kRunningSumsErrorUlps, in) * 100) << "b=" << b;
  }
}

// Hand-computed 8-bit accumulation: b = 2 has weights 1/4, 1/2, 1/4. Level 255: a pass gives
// floor(63.75) + floor(127.5) + floor(63.75) = 253, the second floor(63.25) + floor(126.5) +
// floor(63.25) = 252. Level 3: floor(0.75) + floor(1.5) + floor(0.75) = 1, then 0 — lost.
TEST(SdofAccel, Accum8HandComputedLevels) {
  EXPECT_EQ(sdof::accum8_constant_level(255, 2.0), 252);
  EXPECT_EQ(sdof::accum8_constant_level(3, 2.0), 0);
  EXPECT_EQ(sdof::accum8_constant_level(200, 1.0), 200);  // b <= 1: no copies, no loss
  EXPECT_DOUBLE_EQ(sdof::accum8_levels_kept(1.0), 1.0);
  // Auxiliary sums (b = 8): weights 1/16, 1/8 x 7, 1/16 in groups [1/16 1/8 1/8 1/8],
  // [1/8 1/8 1/8 1/8] (quarters), [1/16]. Level 255, rows: group 1 relative weights 1/7, 2/7 x 3:
  // floor(36.43) + 3 floor(72.86) = 252, weight 7/16: floor(110.25) = 110; group 2: 4 floor(63.75)
  // = 252, weight 1/2: 126; group 3: 255 at weight 1/16: 15. Sum 251. Columns from 251: group 1
  // floor(35.86) + 3 floor(71.71) = 248 -> floor(108.5) = 108; group 2: 4 floor(62.75) = 248 ->
  // 124; group 3: floor(15.69) = 15. Sum 247.
  EXPECT_EQ(sdof::accum8_constant_level(255, 8.0), 247);
  for (double b : {2.0, 4.0, 8.0, 16.0, 32.0, 64.0}) std::printf("accum8 b=%5.1f  grey levels kept %.3f\n", b, sdof::accum8_levels_kept(b));
  EXPECT_LT(sdof::accum8_levels_kept(16.0), 0.9);  // the known failure: levels merge
}

// The 8-bit path only loses: against the reference on the 8-bit-quantized canvas, its error is
// one-sided (never brighter by more than float rounding) and at most the truncations' sum (per
// pass <= one level per weighted copy: 2 reach + 1 direct, 4 + groups with auxiliary sums).
TEST(SdofAccel, Accum8ErrorIsOneSidedAndBounded) {
  std::mt19937 rng(8);
  for (double b : {1.5, 2.0, 3.0, 4.0, 5.0, 8.5, 16.0, 33.0}) {
    Image in = random_canvas(rng, 60, 44);
    for (float& v : in.pixels) v = std::round(v * 255.0f) / 255.0f;
    const Image a = blurred(in, sdof::box_blur_accum8, b, 1), ref = reference_blurred(in, b);
    const int taps = 2 * sdof::blur_reach(b) + 1;
    const int per_pass = b <= sdof::kAccum8DirectMaxBlur ? taps : sdof::kAccum8AuxiliaryTaps + (taps + 3) / 4;
    double below = 0, above = 0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) {
      below = std::max(below, double(ref.pixels[i]) - double(a.pixels[i]));
      above = std::max(above, double(a.pixels[i]) - double(ref.pixels[i]));
    }
    std::printf("accum8 b=%5.1f  max loss %.4f (%.1f levels), PSNR %.2f dB\n", b, below, below * 255, psnr_db(a, ref));
    EXPECT_LE(above, 1e-6) << "b=" << b;
    EXPECT_LE(below * 255, 2.0 * per_pass + 1e-3) << "b=" << b;
    EXPECT_GT(below * 255, 0.5) << "b=" << b;  // it does lose: not the reference
  }
}

// A frame of objects on a grid (disjoint grown layers) plus overlapping pairs of equal b.
sdof::Frame grid_frame(std::mt19937& rng, bool overlapping) {
  sdof::Frame f;
  f.width = 180;
  f.height = 140;
  const double blurs[] = {3.5, 3.5, 3.5, 6.0, 6.0, 0.0};
  int k = 0;
  for (int gy = 0; gy < 3; ++gy)
    for (int gx = 0; gx < 4; ++gx, ++k) {
      sdof::Object o;
      o.name = "o" + std::to_string(k);
      o.blur = blurs[k % 6];
      o.x0 = gx * 45 + (overlapping && gx % 2 ? -30 : 8);
      o.y0 = gy * 46 + 8;
      o.layer = random_canvas(rng, 24, 24);
      f.objects.push_back(std::move(o));
    }
  return f;
}

TEST(SdofAccel, SharedCanvasesDisjointEqualReferencePerBlurDiffersWhereObjectsOverlap) {
  std::mt19937 rng(12);
  const sdof::BoxBlur reference = [](Image& c, double b) { sdof::box_blur_reference(c, b); };
  const sdof::BoxBlur fast = [](Image& c, double b) { sdof::box_blur_running_sums(c, b, 1); };
  for (bool overlapping : {false, true}) {
    const sdof::Frame f = grid_frame(rng, overlapping);
    const Image ref = sdof::compose_frame(f, reference);
    const double bound = 4 * float_bound(sdof::kRunningSumsErrorUlps, ref);  // a few layers composited
    sdof::GroupingStats disjoint, per_blur;
    const Image d = sdof::compose_frame_grouped(f, fast, sdof::Grouping::Disjoint, &disjoint);
    const Image p = sdof::compose_frame_grouped(f, fast, sdof::Grouping::PerBlur, &per_blur);
    EXPECT_LE(max_abs_difference(d, ref), bound) << "overlapping=" << overlapping;
    EXPECT_EQ(per_blur.canvases, 2u);  // b = 3.5 and b = 6
    std::printf("grouping overlapping=%d: disjoint %zu canvases (%zu grouped), per-b %zu canvases; per-b PSNR %.2f dB, max abs %.4f\n",
                int(overlapping), disjoint.canvases, disjoint.grouped_objects, per_blur.canvases, psnr_db(p, ref),
                max_abs_difference(p, ref));
    if (overlapping) {
      EXPECT_GT(max_abs_difference(p, ref), 1e-3);  // blur(A over B) is not blur(A) over blur(B)
    } else {
      EXPECT_GT(disjoint.grouped_objects, 0u);
      EXPECT_LE(max_abs_difference(p, ref), bound);
    }
  }
}

// Whole frames through the registry: the technique's conformance scenes ("shapes" frames with
// non-integer blurs, a border object, b larger than the frame) for each fast variant against
// the reference variant, at 1 and 2 threads.
Image render_variant(const std::string& name, const nlohmann::json& doc, int threads) {
  const Scene scene = Scene::parse(doc, "<sdof-accel-test>");
  auto v = VariantRegistry::find("sdof", name).create();
  v->prepare(scene, RenderSettings{threads});
  return v->render().image;
}

TEST(SdofAccel, WholeShapesFramesAgainstReferenceVariant) {
  const TechniqueInfo& t = TechniqueRegistry::get("sdof");
  ASSERT_FALSE(t.conformance.empty());
  struct Expect {
    const char* variant;
    double psnr_min;
  };
  // quarter: b > 20 objects (the b = 120 disc) at half resolution; accum8: 8-bit.
  const Expect expects[] = {{"running-sums", 45}, {"sat", 45}, {"opencl", 45}, {"running-sums-per-b", 30}, {"quarter", 30}, {"accum8", 30}};
  for (const ConformanceCase& c : t.conformance) {
    nlohmann::json doc = c.scene;
    doc["technique"] = "sdof";
    const Image ref = render_variant("reference", doc, 1);
    for (const Expect& e : expects) {
      if (!VariantRegistry::find("sdof", e.variant).create) continue;
      const Image one = render_variant(e.variant, doc, 1);
      const double psnr = psnr_db(one, ref);
      std::printf("frame %-18s %-20s PSNR %7.2f dB  max abs %.2e\n", c.name.c_str(), e.variant, psnr, max_abs_difference(one, ref));
      EXPECT_GE(psnr, e.psnr_min) << c.name << " " << e.variant;
      EXPECT_EQ(one.pixels, render_variant(e.variant, doc, 2).pixels) << c.name << " " << e.variant;
    }
  }
}

}  // namespace
}  // namespace fcv::test
