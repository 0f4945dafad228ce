// Image error metrics (core/metrics.h: RMSE, PSNR, SSIM, max of two images) on w x w RGBA
// images, the harness's error step (bench/runner/error_metrics.h). Items = pixels.
//   metrics/<variant>/<w>
// One variant today (compare_images); a further metric kernel is one more type in the list.
#include "bench/kernels/test_volumes.h"
#include "bench/kernels/variants.h"
#include "core/metrics.h"

namespace fcv::bench {
namespace {

struct Images {
  Image a, b;
};

// Flops not stated (SSIM's windows dominate, their count depends on the window's border
// handling). Bytes: two float RGBA pixels read.
struct CompareImages {
  static constexpr const char* name = "compare-images";
  static constexpr ItemCost cost{2 * 4 * sizeof(float), 0};
  static double run(const Images& i) { return compare_images(i.a, i.b).ssim; }
};

template <class V>
void BM_Metrics(benchmark::State& state) {
  const int w = int(state.range(0));
  const Images& images = cached<Images>(w, [](int side) {
    return Images{gradient_image(side, side, 0.0f), gradient_image(side, side, 0.01f)};
  });
  for (auto _ : state) benchmark::DoNotOptimize(V::run(images));
  set_counters(state, double(w) * w, V::cost);
}

[[maybe_unused]] const bool registered = [] {
  for_each_variant(Variants<CompareImages>{}, [](auto variant) {
    using V = typename decltype(variant)::type;
    register_body(std::string("metrics/") + V::name, BM_Metrics<V>)->Arg(64)->Arg(512)->Unit(benchmark::kMillisecond);
  });
  return true;
}();

}  // namespace
}  // namespace fcv::bench
