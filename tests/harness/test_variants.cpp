// Test-only variants of technique "twolevel", registered in this test executable only, so the
// harness tests do not depend on any technique's code. They ignore the data set and draw a
// small image from the scene's fields:
//   test-reference  a horizontal ramp; counters voxels_processed = pixels
//   test-exact      the same image (error: identical)
//   test-noisy      the ramp plus a checkerboard of amplitude scene["test_noise"] (default 0.01)
//   test-throws     throws from render()
//   test-slow       the reference's image after sleeping scene["test_sleep_ms"] (default 2) ms
//   test-nan        the ramp with NaN at pixel (3, 2) channel G and +inf at (5, 4) channel B
//   test-fallback   the ramp, saying it fell back ("planted fallback") from its own path
//   test-bad-input  throws InputError from prepare() (a bad scene)
#include "core/error.h"
#include "core/registry.h"

#include <limits>

#include <chrono>
#include <stdexcept>
#include <thread>

namespace fcv::test {
namespace {

class RampVariant : public Variant {
 public:
  explicit RampVariant(double noise = 0, bool from_scene = false, bool sleeps = false)
      : noise_(noise), noise_from_scene_(from_scene), sleeps_(sleeps) {}

  void prepare(const Scene& scene, const RenderSettings&) override {
    width_ = scene.width;
    height_ = scene.height;
    if (noise_from_scene_) noise_ = scene.json.value("test_noise", 0.01);
    sleep_ms_ = scene.json.value("test_sleep_ms", 2.0);
  }

  RenderOutput render() override {
    if (sleeps_) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(sleep_ms_));
    RenderOutput out;
    out.image = Image(width_, height_);
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x) {
        const float v = float(x + 0.5) / float(width_) + float((x + y) % 2 ? noise_ : -noise_);
        out.image.set(x, y, {v, 0.5f * v, 0.25f, 1.0f});
      }
    out.counters["voxels_processed"] = double(width_) * double(height_);
    return out;
  }

  std::size_t model_bytes() const override { return std::size_t(width_) * std::size_t(height_) * 4; }

 private:
  double noise_;
  bool noise_from_scene_;
  bool sleeps_;
  double sleep_ms_ = 2;
  int width_ = 0, height_ = 0;
};

class NanVariant : public RampVariant {
 public:
  RenderOutput render() override {
    RenderOutput out = RampVariant::render();
    out.image.pixels[(std::size_t(2) * std::size_t(out.image.width) + 3) * 4 + 1] = std::numeric_limits<float>::quiet_NaN();
    out.image.pixels[(std::size_t(4) * std::size_t(out.image.width) + 5) * 4 + 2] = std::numeric_limits<float>::infinity();
    return out;
  }
};

class FallbackVariant : public RampVariant {
 public:
  RenderOutput render() override {
    RenderOutput out = RampVariant::render();
    out.code_path = "cpu";
    out.fallback = "planted fallback";
    return out;
  }
};

class BadInputVariant : public RampVariant {
 public:
  void prepare(const Scene& scene, const RenderSettings&) override { fail_input(scene.file.string() + ": test", "planted bad input"); }
};

class ThrowingVariant : public Variant {
 public:
  void prepare(const Scene&, const RenderSettings&) override {}
  RenderOutput render() override { throw std::runtime_error("test-throws: planted failure"); }
  std::size_t model_bytes() const override { return 0; }
};

}  // namespace

FCV_REGISTER_VARIANT(test_reference, "twolevel", "test-reference", "test only: a ramp image", false,
                     [] { return std::make_unique<RampVariant>(); });
FCV_REGISTER_VARIANT(test_exact, "twolevel", "test-exact", "test only: the reference's image", false,
                     [] { return std::make_unique<RampVariant>(); });
FCV_REGISTER_VARIANT(test_noisy, "twolevel", "test-noisy", "test only: the ramp plus scene.test_noise", false,
                     [] { return std::make_unique<RampVariant>(0.0, true); });
FCV_REGISTER_VARIANT(test_throws, "twolevel", "test-throws", "test only: throws", false,
                     [] { return std::make_unique<ThrowingVariant>(); });
FCV_REGISTER_VARIANT(test_nan, "twolevel", "test-nan", "test only: the ramp with a NaN and an inf", false,
                     [] { return std::make_unique<NanVariant>(); });
FCV_REGISTER_VARIANT(test_fallback, "twolevel", "test-fallback", "test only: the ramp, from a fallback path", false,
                     [] { return std::make_unique<FallbackVariant>(); });
FCV_REGISTER_VARIANT(test_bad_input, "twolevel", "test-bad-input", "test only: InputError from prepare()", false,
                     [] { return std::make_unique<BadInputVariant>(); });
FCV_REGISTER_VARIANT(test_slow, "twolevel", "test-slow", "test only: sleeps, then the ramp", true,
                     [] { return std::make_unique<RampVariant>(0.0, false, true); });

}  // namespace fcv::test
