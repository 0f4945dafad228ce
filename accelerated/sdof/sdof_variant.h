// The frame loop every accelerated sdof variant and peer shares: prepare() loads the scene
// (load_sdof_scene: the application's frame, blurs assigned; untimed), render() composes one
// frame (sdof_frame.h compose_frame: blurred context first, sharp objects over) with the
// variant's box filter. Counters: the reference's (add_frame_counters: objects, distinct_blurs,
// blurred_pixels, max_blur) and canvases_blurred (fewer than the blurred objects where canvases are shared).
#pragma once
#include "core/registry.h"
#include "reference/sdof/sdof_frame.h"
#include "reference/sdof/sdof_scene.h"


namespace fcv::sdof {

class SdofBlurVariant : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    threads_ = settings.threads;
    scene_ = load_sdof_scene(scene, threads_);
    prepare_blur(scene, settings);
  }

  RenderOutput render() override {
    RenderOutput out;
    double canvases = 0, blurred_pixels = 0;
    const BoxBlur blur = box_blur();
    out.image = compose(scene_.frame, [&](Image& canvas, double b) {
      canvases += 1;
      blurred_pixels += double(canvas.width) * double(canvas.height);
      blur(canvas, b);
    }, out);
    // The reference's counters (reference/sdof/sdof_reference.cpp), and the blurs run.
    add_frame_counters(scene_.frame, blurred_pixels, out.counters);
    out.counters["canvases_blurred"] = canvases;
    out.details = scene_.details;
    finish(out);
    return out;
  }

  std::size_t model_bytes() const override {
    std::size_t bytes = 0;
    for (const Object& o : scene_.frame.objects) bytes += o.layer.bytes();
    return bytes;
  }

 protected:
  // The variant's box filter, applied in place to each object's grown canvas.
  virtual BoxBlur box_blur() = 0;
  // Set-up beyond the scene (an OpenCL device, a library's thread count).
  virtual void prepare_blur(const Scene&, const RenderSettings&) {}
  // The frame from the objects; compose_frame unless the variant shares canvases.
  virtual Image compose(const Frame& frame, const BoxBlur& blur, RenderOutput&) { return compose_frame(frame, blur); }
  // Extra record fields (code_path, fallback, counters).
  virtual void finish(RenderOutput&) {}

  int threads_ = 0;
  SdofScene scene_;
};

}  // namespace fcv::sdof
