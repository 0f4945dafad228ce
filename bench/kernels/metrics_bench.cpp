// Image error metrics (core/metrics.h: RMSE, PSNR, SSIM, max) on w x w RGBA images, items = pixels.
#include "bench/kernels/test_volumes.h"
#include "core/metrics.h"

#include <benchmark/benchmark.h>

namespace fcv::bench {
namespace {

void BM_CompareImages(benchmark::State& state) {
  const int w = int(state.range(0));
  const Image a = gradient_image(w, w, 0.0f), b = gradient_image(w, w, 0.01f);
  for (auto _ : state) {
    ImageError e = compare_images(a, b);
    benchmark::DoNotOptimize(e.ssim);
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(w) * w);
}
BENCHMARK(BM_CompareImages)->Arg(64)->Arg(512)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fcv::bench
