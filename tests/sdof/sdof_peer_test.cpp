// The sdof peers (accelerated/sdof/peer_blur.h) on the same canvases as the reference: OpenCV's
// cv::boxFilter and OIIO's ImageBufAlgo::convolve with box kernels (separable and 2D). At odd
// integer b the generalized box is the plain k-box (border weight 0), so each peer must match
// the reference closely; at even and fractional b they compute another filter, and the tests
// pin down which one (OpenCV: anchor k / 2, window -k/2 .. k/2 - 1; OIIO: even k made k + 1)
// and that its error then exceeds the fast paths' bound. Also: the same output at 1 and 2
// threads, and the peers' frames through the registry. A disabled test prints the timings.
#include "accelerated/sdof/fast_blur.h"
#include "accelerated/sdof/opencl_blur.h"
#include "accelerated/sdof/peer_blur.h"
#include "core/registry.h"
#include "reference/sdof/box_filter.h"
#include "tests/sdof/accel_test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <random>
#include <string>

namespace fcv::test {
namespace {

using namespace sdof_accel;
using PeerBlur = std::function<void(Image&, double, int)>;

// A peer's float bound at box size k: its sums of float terms (2 k per output for the separable
// filters, k^2 for the 2D kernel), each add rounding by at most half an ulp of the largest
// value, plus the reference's rounding (FLT_EPSILON max|canvas| in all).
double peer_bound(const char* peer, int k, const Image& in) {
  const double adds = std::string(peer) == "oiio-box-2d" ? double(k) * k : 2.0 * k;
  return float_bound(0.5 * adds + 1.0, in);
}

Image peer_blurred(Image img, const PeerBlur& blur, double b, int threads) {
  blur(img, b, threads);
  return img;
}
Image reference_box(Image img, double b) {
  sdof::box_blur_reference(img, b);
  return img;
}

// A plain box over offsets lo..hi (inclusive) per axis, weights 1 / (hi - lo + 1), zero outside.
Image shifted_box(const Image& in, int lo, int hi) {
  const double wgt = 1.0 / double(hi - lo + 1);
  Image rows(in.width, in.height), out(in.width, in.height);
  for (int y = 0; y < in.height; ++y)
    for (int x = 0; x < in.width; ++x)
      for (int c = 0; c < 4; ++c) {
        double s = 0;
        for (int k = lo; k <= hi; ++k)
          if (x + k >= 0 && x + k < in.width) s += in.at(x + k, y)[c];
        rows.at(x, y)[c] = float(s * wgt);
      }
  for (int y = 0; y < in.height; ++y)
    for (int x = 0; x < in.width; ++x)
      for (int c = 0; c < 4; ++c) {
        double s = 0;
        for (int k = lo; k <= hi; ++k)
          if (y + k >= 0 && y + k < in.height) s += rows.at(x, y + k)[c];
        out.at(x, y)[c] = float(s * wgt);
      }
  return out;
}

struct Peer {
  const char* name;
  PeerBlur blur;
};
const Peer kPeers[] = {{"opencv-box", sdof::opencv_box_blur}, {"oiio-box", sdof::oiio_box_blur}, {"oiio-box-2d", sdof::oiio_box_2d_blur}};

TEST(SdofPeers, PeerBoxSizeIsTheNearestInteger) {
  EXPECT_EQ(sdof::peer_box_size(0.4), 1);
  EXPECT_EQ(sdof::peer_box_size(3.0), 3);
  EXPECT_EQ(sdof::peer_box_size(3.49), 3);
  EXPECT_EQ(sdof::peer_box_size(3.5), 4);
  EXPECT_EQ(sdof::peer_box_size(7.8), 8);
}

TEST(SdofPeers, OddIntegerBMatchesReference) {
  std::mt19937 rng(31);
  for (const Peer& p : kPeers)
    for (double b : {3.0, 5.0, 9.0, 15.0, 31.0}) {
      const Image in = random_canvas(rng, 20 + int(rng() % 60), 20 + int(rng() % 60));
      const Image out = peer_blurred(in, p.blur, b, 1);
      const double bound = peer_bound(p.name, int(b), in);
      EXPECT_LE(max_abs_difference(out, reference_box(in, b)), bound) << p.name << " b=" << b;
      // Negative control: not the reference of the next odd size.
      EXPECT_GT(max_abs_difference(out, reference_box(in, b + 2)), bound) << p.name << " b=" << b;
    }
}

// Even b: OpenCV's anchor k / 2 puts the window at -k/2 .. k/2 - 1; OIIO rounds the kernel up to
// k + 1 samples centred on the pixel. Neither is the generalized box (half-weight borders).
TEST(SdofPeers, EvenBIsEachLibrarysOwnBox) {
  std::mt19937 rng(32);
  for (int k : {2, 4, 8}) {
    const Image in = random_canvas(rng, 41, 37);
    const Image cv = peer_blurred(in, sdof::opencv_box_blur, k, 1);
    EXPECT_LE(max_abs_difference(cv, shifted_box(in, -k / 2, k / 2 - 1)), peer_bound("opencv-box", k, in)) << "opencv k=" << k;
    EXPECT_GT(max_abs_difference(cv, reference_box(in, k)), peer_bound("opencv-box", k, in)) << "opencv k=" << k;
    for (const Peer& oiio : {kPeers[1], kPeers[2]}) {
      const Image o = peer_blurred(in, oiio.blur, k, 1);
      const double bound = peer_bound(oiio.name, k + 1, in);
      EXPECT_LE(max_abs_difference(o, shifted_box(in, -k / 2, k / 2)), bound) << oiio.name << " k=" << k;
      EXPECT_GT(max_abs_difference(o, reference_box(in, k)), bound) << oiio.name << " k=" << k;
    }
  }
}

// Fractional b: what the peers give against the generalized box (printed for the report); their
// error is far above the fast paths' float bound — they blur with another size.
TEST(SdofPeers, FractionalBIsAnotherFilter) {
  std::mt19937 rng(33);
  for (const Peer& p : kPeers)
    for (double b : {2.6, 4.4, 7.25, 12.7}) {
      const Image in = random_canvas(rng, 64, 48);
      const Image out = peer_blurred(in, p.blur, b, 1), ref = reference_box(in, b);
      const double worst = max_abs_difference(out, ref);
      std::printf("%-12s b=%5.2f (k=%d)  PSNR %6.2f dB  max abs %.4f\n", p.name, b, sdof::peer_box_size(b), psnr_db(out, ref), worst);
      EXPECT_GT(worst, 100 * peer_bound(p.name, sdof::peer_box_size(b), in)) << p.name << " b=" << b;
    }
}

TEST(SdofPeers, SameOutputAtOneAndTwoThreads) {
  std::mt19937 rng(34);
  for (const Peer& p : kPeers)
    for (double b : {3.0, 7.6, 21.0}) {
      const Image in = random_canvas(rng, 300, 220);
      EXPECT_EQ(peer_blurred(in, p.blur, b, 1).pixels, peer_blurred(in, p.blur, b, 2).pixels) << p.name << " b=" << b;
    }
}

// The peers' frames through the registry, against the reference variant on the technique's
// conformance scenes (printed; their blurs are fractional, so the error is the peers' filter).
TEST(SdofPeers, WholeFramesThroughTheRegistry) {
  const TechniqueInfo& t = TechniqueRegistry::get("sdof");
  ASSERT_FALSE(t.conformance.empty());
  nlohmann::json doc = t.conformance.front().scene;
  doc["technique"] = "sdof";
  const Scene scene = Scene::parse(doc, "<sdof-peer-test>");
  auto ref = VariantRegistry::find("sdof", "reference").create();
  ref->prepare(scene, RenderSettings{1});
  const Image r = ref->render().image;
  for (const Peer& p : kPeers) {
    const VariantInfo& info = VariantRegistry::find("sdof", p.name);
    EXPECT_TRUE(info.peer) << p.name;
    auto v = info.create();
    v->prepare(scene, RenderSettings{1});
    const RenderOutput out = v->render();
    std::printf("frame %s %-12s PSNR %6.2f dB (code path %s)\n", t.conformance.front().name.c_str(), p.name, psnr_db(out.image, r),
                out.code_path.c_str());
    EXPECT_GE(psnr_db(out.image, r), 20.0) << p.name;  // the same scene, blurred a little differently
    EXPECT_FALSE(out.code_path.empty());
  }
}

}  // namespace
}  // namespace fcv::test

namespace fcv::test {
namespace {

// Timings for the report (not a check; run with --gtest_also_run_disabled_tests
// --gtest_filter='*SdofTiming*'): one full 1024² RGBA float blur per path at b = 4 and b = 64, at
// 1 and 2 threads, median of kTimingRuns (the copy of the input outside the timed region); OIIO's
// 2D convolution once at b = 4 and 31; and whole frames of 20 objects with 8 distinct b (seed 6:
// 7 blurred levels from 2 to 32 pixels and the sharp one; objects 48..320 pixels).
constexpr int kTimingRuns = 5;
constexpr int kTimingSide = 1024;

double median_ms(const std::function<void()>& setup, const std::function<void()>& timed, int runs) {
  std::vector<double> ms;
  for (int r = 0; r < runs; ++r) {
    setup();
    const auto t0 = std::chrono::steady_clock::now();
    timed();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

TEST(SdofTiming, DISABLED_FullImageBlursAndFrames) {
  std::mt19937 rng(1024);
  const Image input = random_canvas(rng, kTimingSide, kTimingSide);
  sdof::OpenClBoxBlur cl(0);
  for (int threads : {1, 2}) {
    const std::pair<const char*, PeerBlur> paths[] = {
        {"running-sums", sdof::box_blur_running_sums}, {"sat", sdof::box_blur_sat}, {"quarter", sdof::box_blur_quarter},
        {"opencl", [&](Image& c, double b, int) { cl.blur(c, b); }}, {"opencv-box", sdof::opencv_box_blur},
        {"oiio-box", sdof::oiio_box_blur}};
    std::map<std::string, std::map<double, double>> t;
    for (const auto& path : paths)  // (no structured binding: clang 14 cannot capture one in the lambdas below)
      for (double b : {4.0, 64.0}) {
        const char* name = path.first;
        const PeerBlur& blur = path.second;
        Image work;
        const int runs = std::string(name) == "oiio-box" ? 1 : kTimingRuns;  // OIIO's convolve takes seconds
        t[name][b] = median_ms([&] { work = input; }, [&] { blur(work, b, threads); }, runs);
      }
    for (const auto& [name, by_b] : t)
      std::printf("threads %d  %-13s b=4 %8.2f ms  b=64 %8.2f ms  b64/b4 %.2f  vs opencv b=4 %.2f b=64 %.2f\n", threads, name.c_str(),
                  by_b.at(4.0), by_b.at(64.0), by_b.at(64.0) / by_b.at(4.0), by_b.at(4.0) / t["opencv-box"][4.0],
                  by_b.at(64.0) / t["opencv-box"][64.0]);
    for (double b : {4.0, 31.0}) {
      Image work;
      const double ms2d = median_ms([&] { work = input; }, [&] { sdof::oiio_box_2d_blur(work, b, threads); }, 1);
      const double fast = median_ms([&] { work = input; }, [&] { sdof::box_blur_running_sums(work, b, threads); }, kTimingRuns);
      std::printf("threads %d  oiio-box-2d   b=%g %8.2f ms  running-sums %.2f ms: %.0fx faster\n", threads, b, ms2d, fast, ms2d / fast);
    }
    nlohmann::json doc = {{"technique", "sdof"}, {"dataset", "shapes"}, {"application", "shapes"}, {"image", {kTimingSide, kTimingSide}},
                          {"count", 20}, {"levels", 8}, {"seed", 6}, {"size", {48, 320}},
                          {"blur", {{"threshold", 0.95}, {"step", 2.0}, {"max", 32.0}}}};
    const Scene scene = Scene::parse(doc, "<sdof-timing>");
    for (const char* v : {"running-sums", "running-sums-per-b", "sat", "quarter", "opencl", "opencv-box", "oiio-box", "reference"}) {
      auto variant = VariantRegistry::find("sdof", v).create();
      variant->prepare(scene, RenderSettings{threads});
      RenderOutput out;
      const bool slow = std::string(v) == "reference" || std::string(v) == "oiio-box";
      const double ms = median_ms([] {}, [&] { out = variant->render(); }, slow ? 1 : kTimingRuns);
      std::printf("threads %d  frame 20 objects (%g distinct b) %-19s %8.2f ms  (%g canvases)\n", threads, out.counters["distinct_blurs"], v, ms,
                  out.counters["canvases_blurred"]);
    }
  }
}

}  // namespace
}  // namespace fcv::test
