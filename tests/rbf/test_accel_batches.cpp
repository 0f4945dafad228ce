// The octree variants' float paths (accelerated/rbf: octree_fragments.h, gaussian_batch.h, the
// OpenCL kernels) against the full double sum of rbf_model.h and against each other.
#include "accelerated/rbf/gaussian_batch.h"
#include "accelerated/rbf/octree.h"
#include "accelerated/rbf/octree_fragments.h"
#include "core/registry.h"
#include "core/scene.h"
#include "reference/rbf/rbf_model.h"
#include "reference/rbf/rbf_scene.h"
#include "reference/rbf/render_frame.h"
#include "tests/rbf/octree_probes.h"
#include "tests/rbf/synthetic.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <random>

namespace fcv::rbf {
namespace {

namespace fs = std::filesystem;

using test::probe_points;
using test::random_model;

double abs_weight_sum(const Model& m) {
  double s = 0;
  for (double w : m.weights) s += std::abs(w);
  return s;
}

// A scene of `model` written to this process's temp folder.
Scene model_scene(const Model& model, const nlohmann::json& octree, double azimuth = 35) {
  const fs::path dir = fs::path(FCV_TEST_TMP) / ("rbf_accel_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  write_model(dir / "random.json", model);
  nlohmann::json j = {{"technique", "rbf"},        {"dataset", "gaussian-blob"}, {"model", {{"path", "random.json"}}},
                      {"mode", "slices"},          {"slices", 24},               {"image", {56, 48}},
                      {"camera", {{"azimuth", azimuth}, {"elevation", 25}}}, {"octree", octree}};
  return Scene::parse(j, dir / "random.scene.json");
}

RenderOutput render(const Scene& scene, const std::string& variant, int threads) {
  auto v = VariantRegistry::find("rbf", variant).create();
  v->prepare(scene, RenderSettings{threads});
  return v->render();
}

// The float batch sum (gaussian_batch.h over the octree's cell-local SoA lists) at random points and
// at every leaf's corners and face centres equals the full double sum within the octree's bound
// (RBFs not listed in the cell) · ε plus float rounding (1e-6 of Σ|w|).
TEST(RbfAccel, FloatBatchesEqualTheFullSumWithinTheEpsilonBound) {
  const Model model = random_model(21);
  OctreeSettings s;
  s.epsilon = 1e-3;
  s.max_rbfs_per_cell = 24;
  const Octree octree(model, s);
  ASSERT_GT(octree.leaf_count(), 8);
  const std::vector<Eigen::Vector3d> pts = probe_points(octree, 4, 1000);
  const RbfArrays& r = octree.rbfs();
  const double rounding = 1e-6 * abs_weight_sum(model);
  for (const Eigen::Vector3d& x : pts) {
    const int leaf = octree.leaf_of(x);
    const OctreeCell& c = octree.cells()[std::size_t(leaf)];
    alignas(64) float xyz[3 * kBatch], acc[kBatch] = {};
    for (int p = 0; p < kBatch; ++p) {
      xyz[p] = float(x.x() - c.origin.x());
      xyz[kBatch + p] = float(x.y() - c.origin.y());
      xyz[2 * kBatch + p] = float(x.z() - c.origin.z());
    }
    accumulate_gaussians(&r.cx[c.offset], &r.cy[c.offset], &r.cz[c.offset], &r.a[c.offset], &r.w[c.offset], c.padded, xyz, acc);
    const double bound = double(model.size() - c.listed) * octree.epsilon() + rounding;
    ASSERT_LE(std::abs(double(acc[0]) + model.bias - model.evaluate(x)), bound) << x.transpose();
  }
}

// Every fragment of the frame is in exactly one batch, of the leaf leaf_of() gives, at its position.
TEST(RbfAccel, TraversalPutsEveryFragmentInItsLeafOnce) {
  const Model model = random_model(5);
  const Scene scene = model_scene(model, {{"epsilon", 1e-3}, {"max_rbfs_per_cell", 16}});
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
  const Scene scene = model_scene(random_model(8), {{"epsilon", 1e-3}, {"max_rbfs_per_cell", 20}, {"most_significant", 12}});
  const RenderOutput one = render(scene, "octree-cpu", 1), two = render(scene, "octree-cpu", 2);
  ASSERT_EQ(one.field.size(), two.field.size());
  for (std::size_t i = 0; i < one.field.size(); ++i) ASSERT_EQ(one.field[i], two.field[i]) << i;
  ASSERT_EQ(one.image.pixels, two.image.pixels);
}

// OpenCL (or, without it, the fallback) against the CPU octree on a many-cell model: the same float
// inputs, so they agree within float rounding (1e-6 of Σ|w|); half storage within its 11-bit mantissa.
TEST(RbfAccel, OpenClAgreesWithTheCpuOctreeOnManyCells) {
  const Model model = random_model(13);
  const Scene scene = model_scene(model, {{"epsilon", 1e-3}, {"max_rbfs_per_cell", 20}, {"most_significant", 16}});
  const RenderOutput cpu = render(scene, "octree-cpu", 2);
  ASSERT_GT(cpu.counters.at("cells"), 20);
  for (const std::string variant : {"octree-opencl", "octree-opencl-half"}) {
    const RenderOutput cl = render(scene, variant, 2);
    ASSERT_EQ(cl.field.size(), cpu.field.size());
    const bool fallback = cl.counters.count("opencl_fallback") > 0;
#if !FCV_RBF_OPENCL
    EXPECT_TRUE(fallback) << variant << ": a build without OpenCL renders with octree-cpu";
#endif
    const double tolerance = (variant == "octree-opencl" || fallback ? 1e-6 : 2e-3) * abs_weight_sum(model);
    double max_diff = 0;
    for (std::size_t i = 0; i < cl.field.size(); ++i) max_diff = std::max(max_diff, std::abs(cl.field[i] - cpu.field[i]));
    EXPECT_LE(max_diff, tolerance) << variant;
    EXPECT_EQ(cl.counters.at("gaussians_evaluated"), cpu.counters.at("gaussians_evaluated")) << variant;
  }
}

}  // namespace
}  // namespace fcv::rbf
