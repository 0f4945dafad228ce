// Gradient estimation over a whole volume (core/gradient.h): central differences and the
// linear-regression estimator, single-threaded, items = voxels.
#include "bench/kernels/test_volumes.h"
#include "core/gradient.h"

#include <benchmark/benchmark.h>

namespace fcv::bench {
namespace {

void run_gradients(benchmark::State& state, GradientEstimator e) {
  const Volume v = smooth_volume(int(state.range(0)));
  for (auto _ : state) {
    GradientField f = compute_gradients(v, e, 1);
    benchmark::DoNotOptimize(f.max_magnitude);
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(v.grid.voxel_count()));
}

void BM_GradientCentralDifference(benchmark::State& state) { run_gradients(state, GradientEstimator::CentralDifference); }
void BM_GradientLinearRegression(benchmark::State& state) { run_gradients(state, GradientEstimator::LinearRegression); }
BENCHMARK(BM_GradientCentralDifference)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GradientLinearRegression)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fcv::bench
