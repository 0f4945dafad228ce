// Gradient estimation over a whole n^3 volume (core/gradient.h), per estimator, one thread.
// Items = voxels.
//   gradient/<estimator>/<n>
// Estimators: central (central differences) and regression
// (the linear-regression estimator of Neumann et al. 2000 over the 3x3x3 neighbourhood).
#include "bench/kernels/test_volumes.h"
#include "bench/kernels/variants.h"
#include "core/gradient.h"

namespace fcv::bench {
namespace {

// Flops: per axis 1 mul (the step h), 1 sub, 1 div: 9. Bytes: the float voxel read, the
// Vector3f written (neighbours come from cache).
struct Central {
  static constexpr const char* name = "central";
  static constexpr GradientEstimator estimator = GradientEstimator::CentralDifference;
  static constexpr ItemCost cost{sizeof(float) + 3 * sizeof(float), 9};
};

// Flops not stated: the per-neighbour weights are the same for every voxel, and how many of
// them the compiler hoists out of the voxel loop decides the count.
struct Regression {
  static constexpr const char* name = "regression";
  static constexpr GradientEstimator estimator = GradientEstimator::LinearRegression;
  static constexpr ItemCost cost{sizeof(float) + 3 * sizeof(float), 0};
};

template <class V>
void BM_Gradients(benchmark::State& state) {
  const Volume& v = cached<Volume>(int(state.range(0)), [](int n) { return smooth_volume(n); });
  for (auto _ : state) {
    GradientField f = compute_gradients(v, V::estimator, 1);
    benchmark::DoNotOptimize(f.max_magnitude);
  }
  set_counters(state, double(v.grid.voxel_count()), V::cost);
}

[[maybe_unused]] const bool registered = [] {
  for_each_variant(Variants<Central, Regression>{}, [](auto variant) {
    using V = typename decltype(variant)::type;
    register_body(std::string("gradient/") + V::name, BM_Gradients<V>)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond);
  });
  return true;
}();

}  // namespace
}  // namespace fcv::bench
