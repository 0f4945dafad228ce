// Variant "running-sums-per-b" of technique "sdof" (a design beyond the 2001 paths): each
// distinct b blurred once — every object of that b composited (in composition order) onto one
// shared canvas, their bounding box, and that canvas blurred by the running sums
// (fast_blur.h Grouping::PerBlur). A frame of 20 objects on 8 levels costs 7 blurs instead of
// ~17. Where objects of equal b overlap it differs from the reference: it blurs A over B where
// the reference composites blur(A) over blur(B) — the colour sums agree, the coverage does not
// (the blurred B shows through A's blurred edge in the reference, not here); the suite measures
// that. Objects of one b far apart make one canvas of their bounding box, which costs pixels.
#include "accelerated/sdof/fast_blur.h"
#include "accelerated/sdof/sdof_variant.h"

#include <memory>

namespace fcv::sdof {

namespace per_blur_detail {

class SdofRunningSumsPerBlur : public SdofBlurVariant {
 protected:
  BoxBlur box_blur() override {
    return [this](Image& canvas, double b) { box_blur_running_sums(canvas, b, threads_); };
  }
  Image compose(const Frame& frame, const BoxBlur& blur, RenderOutput& out) override {
    GroupingStats stats;
    Image image = compose_frame_grouped(frame, blur, Grouping::PerBlur, &stats);
    out.counters["grouped_objects"] = double(stats.grouped_objects);
    return image;
  }
};

}  // namespace per_blur_detail

FCV_REGISTER_VARIANT_FOR_MODES(sdof_running_sums_per_b, "sdof", "running-sums-per-b",
                               "running sums, each distinct b blurred once on one canvas of all its objects (differs "
                               "from the reference where objects of equal b overlap)",
                               false, std::vector<std::string>{"render"},
                               [] { return std::make_unique<per_blur_detail::SdofRunningSumsPerBlur>(); });

}  // namespace fcv::sdof
