// Variant "reference" of technique "sdof" (TECHNIQUES.md §5, thesis §6.4.2 and §6.6): the scene's
// frame (sdof_scene.h) composed object by object in the order of decreasing blur, each object on
// its own canvas grown by its blur's reach and blurred by the exact generalized box filter in
// double (box_filter.h box_blur_reference: direct weighted sums, cost growing with b), then
// composited over the frame in float. It also measures where the blurred objects' alpha goes
// (sdof_frame.h blur_spill: the stability cases' "blurring needs space"). Each blur splits rows and columns over the threads, every
// output written by one thread, so the image does not depend on the thread count.
#include "core/registry.h"
#include "reference/sdof/box_filter.h"
#include "reference/sdof/sdof_scene.h"

#include <algorithm>

namespace fcv::sdof {

namespace reference_detail {

class SdofReference : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    threads_ = settings.threads;
    s_ = load_sdof_scene(scene, threads_);
    footprint_ = footprint_counts(s_.frame);
  }

  RenderOutput render() override {
    RenderOutput out;
    double blurred_pixels = 0;
    const BoxBlur blur = [&](Image& canvas, double b) {
      blurred_pixels += double(canvas.width) * double(canvas.height);
      box_blur_reference_parallel(canvas, b, threads_);
    };
    BlurSpill spill;
    const CanvasInspector measure = [&](std::size_t, const Canvas& sharp, const Canvas& blurred) {
      const BlurSpill one = blur_spill(sharp, blurred, footprint_, s_.frame.width);
      spill.own_mass += one.own_mass;
      spill.outside_mass += one.outside_mass;
      spill.neighbour_mass += one.neighbour_mass;
    };
    out.image = compose_frame(s_.frame, blur, measure);
    add_frame_counters(s_.frame, blurred_pixels, out.counters);
    // Blurring needs space (§6.4.2): the share of the blurred objects' alpha that lands outside
    // their own sharp footprint, and of it on other objects' footprints (over their neighbours).
    out.counters["spill_outside_fraction"] = spill.own_mass > 0 ? spill.outside_mass / spill.own_mass : 0.0;
    out.counters["spill_neighbour_fraction"] = spill.own_mass > 0 ? spill.neighbour_mass / spill.own_mass : 0.0;
    out.details = s_.details;
    return out;
  }

  std::size_t model_bytes() const override {
    std::size_t bytes = 0;
    for (const Object& o : s_.frame.objects) bytes += o.layer.bytes();
    return bytes;
  }

 private:
  int threads_ = 0;
  SdofScene s_;
  std::vector<int> footprint_;  // per frame pixel, the objects whose sharp layer covers it
};

}  // namespace reference_detail

FCV_REGISTER_VARIANT(sdof_reference, "sdof", "reference",
                     "exact generalized box filter per object in double (direct sums, cost ~ b), layered composition", false,
                     [] { return std::make_unique<reference_detail::SdofReference>(); });

}  // namespace fcv::sdof
