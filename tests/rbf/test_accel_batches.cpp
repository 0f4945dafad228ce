// The octree variants' float paths (accelerated/rbf: octree_fragments.h, gaussian_batch.h, the
// OpenCL kernels) against the full double sum of rbf_model.h and against each other.
#include "accelerated/rbf/gaussian_batch.h"
#include "accelerated/rbf/octree.h"
#include "accelerated/rbf/octree_fragments.h"
#include "accelerated/rbf/octree_opencl.h"
#include "core/registry.h"
#include "core/scene.h"
#include "reference/rbf/rbf_model.h"
#include "reference/rbf/rbf_scene.h"
#include "reference/rbf/render_frame.h"
#include "tests/rbf/float_bound.h"
#include "tests/rbf/octree_probes.h"
#include "tests/rbf/opencl_platforms.h"
#include "tests/rbf/synthetic.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <random>
#include <stdexcept>

namespace fcv::rbf {
namespace {

namespace fs = std::filesystem;

using test::probe_points;
using test::random_model;

// A scene of `model` written to this process's temp folder as `name`.json (one name per model: the
// scene loader caches models by path).
Scene model_scene(const Model& model, const std::string& name, const nlohmann::json& octree, double azimuth = 35,
                  double elevation = 25) {
  const fs::path dir = fs::path(FCV_TEST_TMP) / ("rbf_accel_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  write_model(dir / (name + ".json"), model);
  nlohmann::json j = {{"technique", "rbf"},        {"dataset", "gaussian-blob"}, {"model", {{"path", name + ".json"}}},
                      {"mode", "slices"},          {"slices", 24},               {"image", {56, 48}},
                      {"camera", {{"azimuth", azimuth}, {"elevation", elevation}}}, {"octree", octree}};
  return Scene::parse(j, dir / "random.scene.json");
}

RenderOutput render(const Scene& scene, const std::string& variant, int threads) {
  auto v = VariantRegistry::find("rbf", variant).create();
  v->prepare(scene, RenderSettings{threads});
  return v->render();
}

// What the float batches are compared with: the full double sum of the model, or the octree's
// double sum over the same lists (Octree::evaluate).
enum class Against { FullSum, OctreeSum };

// The float batch sum (gaussian_batch.h over the octree's cell-local SoA lists) at `x` plus the bias,
// minus the double sum: with the octree's arrays, or with a test's altered copy of them.
double batch_error(const Octree& octree, const RbfArrays& r, const Eigen::Vector3d& x, Against against) {
  const OctreeCell& c = octree.cells()[std::size_t(octree.leaf_of(x))];
  alignas(64) float xyz[3 * kBatch], acc[kBatch] = {};
  for (int p = 0; p < kBatch; ++p)
    for (int k = 0; k < 3; ++k) xyz[k * kBatch + p] = float(x[k] - c.origin[k]);
  accumulate_gaussians(&r.cx[c.offset], &r.cy[c.offset], &r.cz[c.offset], &r.a[c.offset], &r.w[c.offset], c.padded, xyz, acc);
  const double exact = against == Against::FullSum ? octree.model().evaluate(x) : octree.evaluate(x);
  return double(acc[0]) + octree.model().bias - exact;
}

// What the batch at x may differ by: the float rounding of the batch (float_bound.h), the double
// roundings of the sum it is compared with and, against the full sum, the RBFs left out of the
// leaf (octree.h: at most the sum of their sup |w φ| over the cell).
double batch_bound(const Octree& octree, const Eigen::Vector3d& x, Against against) {
  const OctreeCell& c = octree.cells()[std::size_t(octree.leaf_of(x))];
  double sum_abs = 0;
  const double rounding = test::batch_sum_bound(octree, c, x, test::kFloatStorage, &sum_abs);
  const double omitted =
      against == Against::FullSum ? test::omitted_bound(octree.model(), c, test::evaluated_in_leaf(octree, c)).sum : 0.0;
  return rounding + omitted + test::gamma(double(octree.model().size()) + 2, test::kDoubleU) * (sum_abs + omitted + std::abs(octree.model().bias));
}

// The largest |batch_error| / batch_bound over the points (≤ 1: within the bound).
double worst_batch_ratio(const Octree& octree, const RbfArrays& r, const std::vector<Eigen::Vector3d>& pts, Against against) {
  double worst = 0;
  for (const Eigen::Vector3d& x : pts)
    worst = std::max(worst, std::abs(batch_error(octree, r, x, against)) / batch_bound(octree, x, against));
  return worst;
}

// At random points and at every leaf's corners and face centres the float batches equal the full
// double sum within batch_bound (before: (RBFs not listed) · ε + 1e-6 Σ|w|, up to 1.1 on this
// model's range of 4), and the octree's own double sum within the rounding part alone. Negative
// controls, probed at the leaf point nearest the RBF's centre: one RBF dropped from its leaf
// (weight 0) must break the bound against the full sum, one weight perturbed by 1e-4 (relative)
// the rounding bound.
TEST(RbfAccel, FloatBatchesEqualTheFullSumWithinTheDerivedBound) {
  const Model model = random_model(21);
  OctreeSettings s;
  s.epsilon = 1e-3;
  s.max_rbfs_per_cell = 24;
  const Octree octree(model, s);
  ASSERT_GT(octree.leaf_count(), 8);
  std::vector<Eigen::Vector3d> pts = probe_points(octree, 4, 1000);
  for (const Against against : {Against::FullSum, Against::OctreeSum}) {
    double max_bound = 0, max_error = 0;
    for (const Eigen::Vector3d& x : pts) {
      max_bound = std::max(max_bound, batch_bound(octree, x, against));
      max_error = std::max(max_error, std::abs(batch_error(octree, octree.rbfs(), x, against)));
    }
    const double worst = worst_batch_ratio(octree, octree.rbfs(), pts, against);
    const char* what = against == Against::FullSum ? "full sum" : "octree sum";
    EXPECT_LE(worst, 1.0) << what << ": max |error| " << max_error << ", max bound " << max_bound;
    std::cout << "[ measured ] float batches vs the " << what << ": max |error| " << max_error << ", max bound " << max_bound
              << ", worst error/bound " << worst << "\n";
    if (against == Against::FullSum) {
      EXPECT_LT(max_bound, 0.05);  // the old bound allowed ~1.1
    }
  }

  // The most significant RBF of the fullest leaf, and the leaf point nearest its centre.
  std::size_t fullest = 0;
  for (std::size_t c = 0; c < octree.cells().size(); ++c)
    if (octree.cells()[c].leaf() && octree.cells()[c].count > octree.cells()[fullest].count) fullest = c;
  const OctreeCell& leaf = octree.cells()[fullest];
  std::uint32_t strongest = leaf.offset;
  for (std::uint32_t j = leaf.offset; j < leaf.offset + leaf.count; ++j)
    if (test::sup_in_leaf(model, octree.rbfs().index[j], leaf) > test::sup_in_leaf(model, octree.rbfs().index[strongest], leaf))
      strongest = j;
  const Eigen::Vector3d& mu = model.centers[octree.rbfs().index[strongest]];
  const Eigen::Vector3d near = leaf.origin + 0.999 * (mu.cwiseMax(leaf.lo).cwiseMin(leaf.hi) - leaf.origin);  // inside the leaf
  ASSERT_EQ(octree.leaf_of(near), int(fullest));
  RbfArrays perturbed = octree.rbfs(), dropped = octree.rbfs();
  perturbed.w[strongest] *= 1 + 1e-4f;
  dropped.w[strongest] = 0;
  EXPECT_GT(worst_batch_ratio(octree, dropped, {near}, Against::FullSum), 1.0) << "an RBF dropped from its leaf must break the bound";
  EXPECT_GT(worst_batch_ratio(octree, perturbed, {near}, Against::OctreeSum), 1.0) << "a weight off by 1e-4 must break the rounding bound";
}

// Every fragment of the frame is in exactly one batch, of the leaf leaf_of() gives, at its position.
TEST(RbfAccel, TraversalPutsEveryFragmentInItsLeafOnce) {
  const Model model = random_model(5);
  const Scene scene = model_scene(model, "random5", {{"epsilon", 1e-3}, {"max_rbfs_per_cell", 16}});
  const RbfScene rbf = parse_rbf_scene(scene, model);
  const RenderFrame frame(scene, model, rbf);
  const Octree octree(model, rbf.octree);
  ASSERT_GT(octree.leaf_count(), 20);
  const CellTraversal traversal(octree, frame);
  std::vector<int> seen(frame.fragment_count(), 0);
  std::vector<Eigen::Vector3d> where(frame.fragment_count());
  for (int y = 0; y < frame.height(); ++y)
    for (int x = 0; x < frame.width(); ++x)
      for (int k = frame.span(x, y).begin; k < frame.span(x, y).end; ++k)
        where[frame.field_offset(x, y) + std::size_t(k - frame.span(x, y).begin)] = frame.fragment(x, y, k);
  for (std::size_t t = 0; t < traversal.tiles(); ++t) {
    const FragmentBatches b = traversal.tile(t);
    for (std::size_t i = 0; i < b.size(); ++i) {
      const OctreeCell& cell = octree.cells()[std::size_t(b.leaf[i])];
      ASSERT_TRUE(cell.leaf());
      for (int p = 0; p < b.lanes[i]; ++p) {
        const std::size_t f = b.field_index[i * kBatch + std::size_t(p)];
        ++seen[f];
        ASSERT_EQ(octree.leaf_of(where[f]), b.leaf[i]);
        const float* xyz = &b.xyz[i * 3 * kBatch];
        const Eigen::Vector3d local(xyz[p], xyz[kBatch + p], xyz[2 * kBatch + p]);
        ASSERT_LT((cell.origin + local - where[f]).norm(), 1e-5);
      }
    }
  }
  for (std::size_t f = 0; f < seen.size(); ++f) ASSERT_EQ(seen[f], 1) << f;
}

// CPU results do not depend on the thread count (bit-identical fields and images).
TEST(RbfAccel, CpuOctreeIsBitIdenticalForOneAndTwoThreads) {
  const Scene scene = model_scene(random_model(8), "random8", {{"epsilon", 1e-3}, {"max_rbfs_per_cell", 20}, {"most_significant", 12}});
  const RenderOutput one = render(scene, "octree-cpu", 1), two = render(scene, "octree-cpu", 2);
  ASSERT_EQ(one.field.size(), two.field.size());
  for (std::size_t i = 0; i < one.field.size(); ++i) ASSERT_EQ(one.field[i], two.field[i]) << i;
  ASSERT_EQ(one.image.pixels, two.image.pixels);
}

// Restores the OpenCL test hooks (octree_opencl.h) when a test ends, however it ends.
struct HookGuard {
  ~HookGuard() { opencl_test_hooks() = {}; }
};

// With an OpenCL platform the variants run their own kernels and say so; only where
// clGetPlatformIDs finds no platform may this be skipped. A build without OpenCL must say that
// it fell back.
TEST(RbfAccel, OpenClVariantsRunTheirKernelsOrSayTheyFellBack) {
  const Scene scene = model_scene(random_model(31), "random31", {{"epsilon", 1e-3}, {"max_rbfs_per_cell", 20}});
  for (const std::string variant : {"octree-opencl", "octree-opencl-half"}) {
    const RenderOutput out = render(scene, variant, 2);
#if FCV_RBF_OPENCL
    if (test::opencl_platforms() == 0) GTEST_SKIP() << "clGetPlatformIDs found no OpenCL platform on this machine";
    EXPECT_EQ(out.code_path.rfind("opencl: ", 0), 0u) << variant << ": code_path \"" << out.code_path << "\"";
    EXPECT_EQ(out.fallback, "") << variant;
    EXPECT_EQ(out.counters.count("opencl_fallback"), 0u) << variant;
    std::cout << "[ measured ] " << variant << " ran on " << out.code_path << "\n";
#else
    EXPECT_EQ(out.code_path.rfind("cpu: ", 0), 0u) << variant << ": code_path \"" << out.code_path << "\"";
    EXPECT_NE(out.fallback.find("FCV_WITH_OPENCL=OFF"), std::string::npos) << variant << ": fallback \"" << out.fallback << "\"";
#endif
  }
}

// No platform (the test hook hides them): the variants render with octree-cpu, bit for bit, and
// the frame says so. (In a build without OpenCL this is the normal path.)
TEST(RbfAccel, WithoutAPlatformTheFallbackIsVisibleAndEqualsTheCpu) {
  HookGuard restore;
  opencl_test_hooks().hide_platforms = true;
  const Scene scene = model_scene(random_model(32), "random32", {{"epsilon", 1e-3}, {"max_rbfs_per_cell", 20}});
  const RenderOutput cpu = render(scene, "octree-cpu", 2);
  for (const std::string variant : {"octree-opencl", "octree-opencl-half"}) {
    const RenderOutput out = render(scene, variant, 2);
    EXPECT_EQ(out.code_path.rfind("cpu: ", 0), 0u) << variant << ": code_path \"" << out.code_path << "\"";
#if FCV_RBF_OPENCL
    EXPECT_NE(out.fallback.find("no OpenCL platform"), std::string::npos) << variant << ": fallback \"" << out.fallback << "\"";
#else
    EXPECT_NE(out.fallback.find("FCV_WITH_OPENCL=OFF"), std::string::npos) << variant << ": fallback \"" << out.fallback << "\"";
#endif
    EXPECT_EQ(out.code_path, cpu.code_path) << variant;
    EXPECT_EQ(out.field, cpu.field) << variant;
  }
}

#if FCV_RBF_OPENCL
// A variant that renders in prepare() already throws; this returns its message, or "" when none.
std::string prepare_error(const Scene& scene, const std::string& variant) {
  try {
    render(scene, variant, 2);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// A kernel that does not build, or lacks an entry point, is an error with the build log, never a
// silent CPU frame.
TEST(RbfAccel, AKernelThatDoesNotBuildIsAnErrorNotAFallback) {
  if (test::opencl_platforms() == 0) GTEST_SKIP() << "clGetPlatformIDs found no OpenCL platform on this machine";
  HookGuard restore;
  const Scene scene = model_scene(random_model(33), "random33", {{"epsilon", 1e-3}, {"max_rbfs_per_cell", 20}});
  opencl_test_hooks().kernel_source = "kernel void reconstruct(global float* out) { out[0] = undeclared_on_purpose; }\n";
  for (const std::string variant : {"octree-opencl", "octree-opencl-half"}) {
    const std::string message = prepare_error(scene, variant);
    EXPECT_NE(message.find("kernel build failed"), std::string::npos) << variant << ": " << message;
    EXPECT_NE(message.find("undeclared_on_purpose"), std::string::npos) << variant << ": the build log: " << message;
  }
  // Builds, but has no "gradient" kernel.
  opencl_test_hooks().kernel_source = opencl_kernel_source().substr(0, opencl_kernel_source().find("kernel void gradient"));
  EXPECT_NE(prepare_error(scene, "octree-opencl").find("clCreateKernel(gradient)"), std::string::npos);
  // Negative control: the real source builds.
  opencl_test_hooks().kernel_source.reset();
  EXPECT_EQ(prepare_error(scene, "octree-opencl"), "");
}
#endif

// The OpenCL kernels (float and half storage) and the CPU batches against the octree's double sum
// on fresh random models, octree settings and views, fragment by fragment, within the rounding
// bound derived in float_bound.h (before: CPU vs OpenCL within 1e-6 Σ|w|, half within 2e-3 Σ|w| ≈
// 0.3 on a range of 4, and without a platform the CPU was compared with itself). Negative control:
// a kernel whose weights are scaled by 1 + 1e-4 must break the same bound.
TEST(RbfAccel, OpenClKernelsMatchTheOctreeSumWithinTheRoundingBound) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> angle(0, 360), tilt(-60, 60);
  std::uniform_int_distribution<int> per_cell(12, 40), significant(0, 2);
  const bool kernels_run = test::opencl_platforms() > 0;  // 0 in a build without OpenCL
  double worst_float = 0, worst_half = 0, max_half_bound = 0, max_half_error = 0;
  for (unsigned seed : {101u, 202u, 303u}) {
    const Model model = random_model(seed);
    const int n = significant(rng) == 0 ? 12 + per_cell(rng) / 2 : 0;  // a third with n-truncation and corner errors
    const nlohmann::json settings = {{"epsilon", seed == 202u ? 3e-3 : 1e-3}, {"max_rbfs_per_cell", per_cell(rng)}, {"most_significant", n}};
    const Scene scene = model_scene(model, "fresh" + std::to_string(seed), settings, angle(rng), tilt(rng));
    const LoadedRbfScene loaded = load_rbf_scene(scene, 2);  // the very model, settings and frame the variants load
    const Octree octree(*loaded.model, loaded.rbf.octree);
    const std::vector<Eigen::Vector3d> where = test::fragment_positions(*loaded.frame);
    const RenderOutput cpu = render(scene, "octree-cpu", 2);
    const test::FragmentCheck c = test::check_fragments(cpu.field, octree, where, test::kFloatStorage);
    EXPECT_LE(c.worst_ratio, 1.0) << "octree-cpu, seed " << seed << ": " << c.describe();
    worst_float = std::max(worst_float, c.worst_ratio);
    for (const std::string variant : {"octree-opencl", "octree-opencl-half"}) {
      const RenderOutput cl = render(scene, variant, 2);
      ASSERT_EQ(cl.field.size(), cpu.field.size());
      EXPECT_EQ(cl.fallback.empty(), kernels_run) << variant << ": " << cl.fallback;
      const bool half = variant == "octree-opencl-half" && kernels_run;
      const test::FragmentCheck k = test::check_fragments(cl.field, octree, where, half ? test::kHalfStorage : test::kFloatStorage);
      EXPECT_LE(k.worst_ratio, 1.0) << variant << ", seed " << seed << ": " << k.describe();
      if (half) {
        worst_half = std::max(worst_half, k.worst_ratio);
        max_half_bound = std::max(max_half_bound, k.max_bound);
        max_half_error = std::max(max_half_error, k.max_error);
      } else {
        worst_float = std::max(worst_float, k.worst_ratio);
      }
      EXPECT_EQ(cl.counters.at("gaussians_evaluated"), cpu.counters.at("gaussians_evaluated")) << variant;
    }
#if FCV_RBF_OPENCL
    if (kernels_run) {
      HookGuard restore;
      std::string source = opencl_kernel_source();
      const std::string term = "acc = fma((float16)w[j],";
      ASSERT_NE(source.find(term), std::string::npos);
      source.replace(source.find(term), term.size(), "acc = fma((float16)(w[j] * 1.0001f),");
      opencl_test_hooks().kernel_source = source;
      const test::FragmentCheck wrong = test::check_fragments(render(scene, "octree-opencl", 2).field, octree, where, test::kFloatStorage);
      EXPECT_GT(wrong.worst_ratio, 1.0) << "a kernel with weights off by 1e-4 must break the bound: " << wrong.describe();
    }
#endif
  }
  std::cout << "[ measured ] worst |error| / bound: float " << worst_float << ", half " << worst_half << " (half: max |error| "
            << max_half_error << ", max bound " << max_half_bound << ")\n";
}

}  // namespace
}  // namespace fcv::rbf
