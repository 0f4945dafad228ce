// Trilinear sampling (core/sampling.h) at pseudo-random positions inside an n^3 volume.
#include "bench/kernels/test_volumes.h"
#include "core/sampling.h"

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

namespace fcv::bench {
namespace {

void BM_TrilinearSample(benchmark::State& state) {
  const int n = int(state.range(0));
  const Volume v = smooth_volume(n);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, double(n - 1));
  std::vector<Eigen::Vector3d> points(4096);
  for (auto& p : points) p = {u(rng), u(rng), u(rng)};
  for (auto _ : state) {
    double sum = 0;
    for (const auto& p : points) sum += sample_trilinear(v, p);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(points.size()));
}
BENCHMARK(BM_TrilinearSample)->Arg(32)->Arg(128)->Arg(256);

}  // namespace
}  // namespace fcv::bench
