// Trilinear sampling of core/sampling.h and core/gradient.h, the reconstruction every reference
// sample takes (reference/twolevel/ray_caster.cpp), per field variant and point pattern, on n^3
// volumes (n = 32: in L2; 128: 8 MiB; 256: 64 MiB of floats). Items = samples.
//   trilinear/<field>/<points>/<n>
// Fields: scalar (sample_trilinear, double arithmetic on float voxels) and gradient
// (sample_gradient, trilinear over the precomputed Vector3f gradients). Points: random (a
// gather per sample) and ray (4096 samples along 16 parallel rays at the reference's default
// step of 0.25 voxel, twolevel_scene.h: neighbouring samples share their cell).
#include "bench/kernels/test_volumes.h"
#include "bench/kernels/variants.h"
#include "core/gradient.h"
#include "core/sampling.h"

#include <random>
#include <vector>

namespace fcv::bench {
namespace {

constexpr int kPoints = 4096;

struct Fields {
  Volume volume;
  GradientField gradients;
};

const Fields& fields(int n) {
  return cached<Fields>(n, [](int size) {
    Fields f{smooth_volume(size), {}};
    f.gradients = compute_gradients(f.volume, GradientEstimator::CentralDifference, 0);
    return f;
  });
}

// ---- field variants

// Flops: 3 fractions c − i0, 3 weights 1 − f, 7 lerps a (1 − f) + b f of 2 mul + 1 add: 27.
// Bytes: the 8 float corners.
struct ScalarField {
  static constexpr const char* name = "scalar";
  static constexpr ItemCost cost{8 * sizeof(float), 27};
  static double sample(const Fields& f, const Eigen::Vector3d& p) { return sample_trilinear(f.volume, p); }
};

// Flops: 3 fractions, 3 weights 1 − w, per corner 2 mul (its weight) + 3 mul + 3 add: 6 + 8 · 8 = 70.
// Bytes: the 8 Vector3f corners.
struct GradientSample {
  static constexpr const char* name = "gradient";
  static constexpr ItemCost cost{8 * 3 * sizeof(float), 70};
  static double sample(const Fields& f, const Eigen::Vector3d& p) { return sample_gradient(f.gradients, p).sum(); }
};

// ---- point patterns (continuous index coordinates in [0, n − 1]^3)

struct RandomPoints {
  static constexpr const char* name = "random";
  static std::vector<Eigen::Vector3d> make(int n) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.0, double(n - 1));
    std::vector<Eigen::Vector3d> p(kPoints);
    for (auto& x : p) x = {u(rng), u(rng), u(rng)};
    return p;
  }
};

struct RayPoints {
  static constexpr const char* name = "ray";
  static std::vector<Eigen::Vector3d> make(int n) {
    constexpr int kRays = 16;
    const Eigen::Vector3d dir = Eigen::Vector3d(0.8, 0.5, 0.33).normalized() * 0.25;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0.0, double(n - 1));
    std::vector<Eigen::Vector3d> p;
    for (int r = 0; r < kRays; ++r) {
      Eigen::Vector3d x(u(rng), u(rng), u(rng));
      for (int k = 0; k < kPoints / kRays; ++k, x += dir) {
        for (int a = 0; a < 3; ++a)  // wrap around inside the grid, so every sample is interior
          if (x[a] > n - 1) x[a] -= n - 1;
        p.push_back(x);
      }
    }
    return p;
  }
};

// ---- the body

template <class Field, class Points>
void BM_Trilinear(benchmark::State& state) {
  const int n = int(state.range(0));
  const Fields& f = fields(n);
  const std::vector<Eigen::Vector3d> points = Points::make(n);
  for (auto _ : state) {
    double sum = 0;
    for (const auto& p : points) sum += Field::sample(f, p);
    benchmark::DoNotOptimize(sum);
  }
  set_counters(state, double(points.size()), Field::cost);
}

template <class Field>
void register_field() {
  for_each_variant(Variants<RandomPoints, RayPoints>{}, [](auto points) {
    using Points = typename decltype(points)::type;
    register_body(std::string("trilinear/") + Field::name + "/" + Points::name, BM_Trilinear<Field, Points>)
        ->Arg(32)->Arg(128)->Arg(256);
  });
}

[[maybe_unused]] const bool registered = [] {
  for_each_variant(Variants<ScalarField, GradientSample>{}, [](auto field) { register_field<typename decltype(field)::type>(); });
  return true;
}();

}  // namespace
}  // namespace fcv::bench
