// The octree variants' inner loop (accelerated/rbf/gaussian_batch.h): kBatch fragments against a
// cell's list of L Gaussians, one thread; items = Gaussians (fragment × RBF terms). Flops per
// Gaussian (gaussian_batch.h): 25 counting an FMA as 2, so GFLOP/s = 25 × items/s / 1e9.
// Header-only: fcv_bench links fcv_core alone.
#include "accelerated/rbf/gaussian_batch.h"

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

namespace fcv::bench {
namespace {

void BM_RbfGaussianBatch(benchmark::State& state) {
  using namespace fcv::rbf;
  const unsigned rbfs = unsigned(state.range(0));
  constexpr int kBatches = 1024;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> cx(rbfs), cy(rbfs), cz(rbfs), a(rbfs), w(rbfs), xyz(std::size_t(kBatches) * 3 * kBatch);
  for (unsigned j = 0; j < rbfs; ++j) {
    cx[j] = 6 * u(rng);
    cy[j] = 6 * u(rng);
    cz[j] = 6 * u(rng);
    const float sigma = 1.5f + u(rng);
    a[j] = 1.442695f / (2 * sigma * sigma);
    w[j] = u(rng);
  }
  for (float& v : xyz) v = 4 * u(rng);
  alignas(64) float acc[kBatch];
  for (auto _ : state) {
    for (int b = 0; b < kBatches; ++b) {
      for (float& v : acc) v = 0;
      accumulate_gaussians(cx.data(), cy.data(), cz.data(), a.data(), w.data(), rbfs, &xyz[std::size_t(b) * 3 * kBatch], acc);
      benchmark::DoNotOptimize(acc);
    }
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(kBatches) * kBatch * std::int64_t(rbfs));
}
BENCHMARK(BM_RbfGaussianBatch)->Arg(20)->Arg(64)->Arg(100);

}  // namespace
}  // namespace fcv::bench
