// The RBF Gaussian sum of the seed paper (§4, Eq. 1; the per-fragment sum of Fig. 5, §6.3) per
// variant, for one cell's list of L Gaussians (L = 20, 64, 100: the fragment-program sizes of
// §6.2) against 16384 points, one thread. Items = Gaussians (point × RBF terms).
//   rbf/<variant>/<L>
// Variants:
//   reference-double  reference/rbf Model::evaluate: every RBF, double precision, std::exp
//                     (scalar, one point at a time);
//   batch-float16     accelerated/rbf/gaussian_batch.h accumulate_gaussians: kBatch = 16
//                     fragments in one GCC vector of floats, base-2 polynomial exponential (the
//                     generic form, as the compiler lowers it for the build's -march);
//   batch-<isa>-<W>   the ISA paths of octree-cpu (gaussian_paths.cpp; scalar, avx2, avx512)
//                     at batch width W lanes: rbf/batch-avx2-16/100 is the inner loop octree-cpu
//                     runs on an AVX2 CPU. Paths the CPU cannot run are not registered.
// FLOP/s counts 25 flops per Gaussian and lane (gaussian_batch.h); divide by `fcv machine`'s
// FMA peak per core for the fraction of peak.
// Both evaluate the same model: the batch reads the float lists of an octree of that model
// built with max_depth 0 (one leaf listing every RBF), so the batch's a_j = log2(e)/(2σ_j²) and
// the cell-relative centres come from accelerated/rbf/octree.cpp as in the renderer.
#include "accelerated/rbf/gaussian_batch.h"
#include "accelerated/rbf/octree.h"
#include "bench/kernels/test_volumes.h"
#include "bench/kernels/variants.h"

#include <algorithm>
#include <memory>
#include <random>
#include <vector>

namespace fcv::bench {
namespace {

constexpr int kBatches = 1024;  // 16384 points

struct RbfFixture {
  std::unique_ptr<rbf::Model> model;    // the Octree keeps a pointer to it
  std::unique_ptr<rbf::Octree> octree;  // one leaf: every RBF
  std::vector<Eigen::Vector3d> points;  // world
  std::vector<float> xyz;               // the same points relative to the leaf's origin, kBatch x, y, z per batch
  std::vector<Eigen::Vector3f> local;   // the same, one per point
  unsigned rbfs = 0;
};

// L Gaussians with centres in [−6, 6]^3, σ in [0.5, 2.5], |w| in [0.1, 1] (all above the
// octree's ε, so the one leaf lists them all), and points in [−4, 4]^3.
RbfFixture make_fixture(unsigned rbfs) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0), magnitude(0.1, 1.0);
  RbfFixture f;
  f.model = std::make_unique<rbf::Model>();
  f.model->input.range = {-1, 1};
  f.model->input.bounds = {Eigen::Vector3d::Constant(-7), Eigen::Vector3d::Constant(7)};
  for (unsigned j = 0; j < rbfs; ++j) {
    const Eigen::Vector3d c(6 * u(rng), 6 * u(rng), 6 * u(rng));
    const double sigma = 1.5 + u(rng);
    f.model->add(c, sigma, (u(rng) < 0 ? -1 : 1) * magnitude(rng));
  }
  rbf::OctreeSettings settings;
  settings.max_depth = 0;
  f.octree = std::make_unique<rbf::Octree>(*f.model, settings);
  const rbf::OctreeCell& leaf = f.octree->cells().front();
  f.rbfs = leaf.count;
  f.xyz.resize(std::size_t(kBatches) * 3 * rbf::kBatch);
  for (int b = 0; b < kBatches; ++b)
    for (int p = 0; p < rbf::kBatch; ++p) {
      const Eigen::Vector3d x(4 * u(rng), 4 * u(rng), 4 * u(rng));
      f.points.push_back(x);
      f.local.push_back((x - leaf.origin).cast<float>());
      for (int a = 0; a < 3; ++a)
        f.xyz[(std::size_t(b) * 3 + std::size_t(a)) * rbf::kBatch + std::size_t(p)] = float(x[a] - leaf.origin[a]);
    }
  return f;
}

const RbfFixture& fixture(unsigned rbfs) { return cached<RbfFixture>(rbfs, make_fixture); }

// Flops: 3 sub, 3 mul + 2 add (‖x − μ‖²), 1 mul (σ²), 1 div, 1 mul (−t/2), 1 mul + 1 add (w φ):
// 13 plus one std::exp, whose cost is libm's, so no FLOP/s counter. Bytes: centre, σ and w in
// double per term.
struct ReferenceDouble {
  static constexpr const char* name = "reference-double";
  static constexpr ItemCost cost{5 * sizeof(double), 0};
  static double run(const RbfFixture& f) {
    double sum = 0;
    for (const auto& p : f.points) sum += f.model->evaluate(p);
    return sum;
  }
};

// Flops: 25 per Gaussian (counted in gaussian_batch.h). Bytes: the five floats of an RBF,
// shared by the kBatch lanes.
struct BatchFloat16 {
  static constexpr const char* name = "batch-float16";
  static constexpr ItemCost cost{5.0 * sizeof(float) / rbf::kBatch, 25};
  static double run(const RbfFixture& f) {
    const rbf::RbfArrays& r = f.octree->rbfs();
    double sum = 0;
    alignas(64) float acc[rbf::kBatch];
    for (int b = 0; b < kBatches; ++b) {
      for (float& v : acc) v = 0;
      rbf::accumulate_gaussians(r.cx.data(), r.cy.data(), r.cz.data(), r.a.data(), r.w.data(), f.rbfs,
                                &f.xyz[std::size_t(b) * 3 * rbf::kBatch], acc);
      benchmark::DoNotOptimize(acc);
      sum += acc[0];
    }
    return sum;
  }
};

template <class V>
void BM_RbfGaussians(benchmark::State& state) {
  const RbfFixture& f = fixture(unsigned(state.range(0)));
  if (f.rbfs != unsigned(state.range(0))) state.SkipWithError("the octree's leaf does not list every RBF");
  for (auto _ : state) benchmark::DoNotOptimize(V::run(f));
  set_counters(state, double(f.points.size()) * f.rbfs, V::cost);
}

// One ISA path at its width W: the fixture's points in batches of W (x[W], y[W], z[W]).
void BM_RbfPath(benchmark::State& state, rbf::GaussianPath path) {
  const RbfFixture& f = fixture(unsigned(state.range(0)));
  if (f.rbfs != unsigned(state.range(0))) state.SkipWithError("the octree's leaf does not list every RBF");
  const std::size_t W = std::size_t(path.lanes), batches = f.local.size() / W;
  std::vector<float> xyz(batches * 3 * W);
  for (std::size_t b = 0; b < batches; ++b)
    for (std::size_t p = 0; p < W; ++p)
      for (std::size_t a = 0; a < 3; ++a) xyz[(b * 3 + a) * W + p] = f.local[b * W + p][int(a)];
  const rbf::RbfArrays& r = f.octree->rbfs();
  alignas(64) float acc[rbf::kMaxLanes];
  for (auto _ : state) {
    for (std::size_t b = 0; b < batches; ++b) {
      std::fill(acc, acc + W, 0.0f);
      path.fn(r.cx.data(), r.cy.data(), r.cz.data(), r.a.data(), r.w.data(), f.rbfs, &xyz[b * 3 * W], acc);
      benchmark::DoNotOptimize(acc);
    }
  }
  set_counters(state, double(batches * W) * f.rbfs, ItemCost{5.0 * sizeof(float) / double(W), 25});
}

[[maybe_unused]] const bool registered = [] {
  for_each_variant(Variants<ReferenceDouble, BatchFloat16>{}, [](auto variant) {
    using V = typename decltype(variant)::type;
    register_body(std::string("rbf/") + V::name, BM_RbfGaussians<V>)->Arg(20)->Arg(64)->Arg(100);
  });
  for (const rbf::GaussianPath& path : rbf::gaussian_paths()) {
    if (!rbf::isa_supported(path.isa)) continue;
    const std::string name = std::string("rbf/batch-") + path.isa_name() + "-" + std::to_string(path.lanes);
    benchmark::RegisterBenchmark(name.c_str(), [path](benchmark::State& s) { BM_RbfPath(s, path); })
        ->Arg(20)->Arg(64)->Arg(100);
  }
  return true;
}();

}  // namespace
}  // namespace fcv::bench
