// The rbf renderers: compositing order, and the octree variants against the reference.
#include "accelerated/rbf/octree.h"
#include "core/registry.h"
#include "core/scene.h"
#include "reference/rbf/rbf_model.h"
#include "reference/rbf/rbf_scene.h"
#include "tests/rbf/float_bound.h"
#include "tests/rbf/opencl_platforms.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace fcv::rbf {
namespace {

namespace fs = std::filesystem;

// A red blob (w = +1) at x = +4 and a blue one (w = −1) at x = −4, in the box [−6, 6]^3.
// The table is opaque near both ends of the range and transparent in between.
Scene two_blob_scene(double azimuth, const std::string& mode = "slices") {
  Model m;
  m.add({4, 0, 0}, 1.0, 1.0);
  m.add({-4, 0, 0}, 1.0, -1.0);
  m.input.bounds = {Eigen::Vector3d::Constant(-6), Eigen::Vector3d::Constant(6)};
  m.input.range = {-1, 1};
  const fs::path dir = fs::path(FCV_TEST_TMP) / "rbf_render";
  fs::create_directories(dir);
  write_model(dir / "two_blobs.json", m);
  nlohmann::json j = {{"technique", "rbf"},
                      {"dataset", "gaussian-blob"},
                      {"model", {{"path", "two_blobs.json"}}},
                      {"mode", mode},
                      {"slices", 48},
                      {"camera", {{"azimuth", azimuth}, {"elevation", 0}}},
                      {"image", {48, 40}},
                      {"isovalue", 0.5},
                      {"plane", {{"normal", {1, 0.3, 0.2}}, {"offset", 3.5}}},
                      {"table", {{"points", {{0.0, 0, 0, 1, 1}, {0.3, 0, 0, 1, 1}, {0.35, 0, 0, 0, 0},
                                             {0.65, 0, 0, 0, 0}, {0.7, 1, 0, 0, 1}, {1.0, 1, 0, 0, 1}}}}},
                      {"octree", {{"epsilon", 1e-3}, {"max_rbfs_per_cell", 1}}}};
  return Scene::parse(j, dir / "two_blobs.scene.json");
}

RenderOutput render(const Scene& scene, const std::string& variant) {
  auto v = VariantRegistry::find("rbf", variant).create();
  v->prepare(scene, RenderSettings{2});
  return v->render();
}

TEST(RbfRender, FrontBlobCoversTheBackOneAndTheOrderFlipsWithTheView) {
  for (const std::string variant : {"reference", "octree-cpu"}) {
    // Azimuth 0 looks down −x: the red blob at x = +4 is in front. Azimuth 180: the blue one.
    // (The table ramps from black to the colour at each end, so the front blob's colour is not pure.)
    const Image from_plus_x = render(two_blob_scene(0), variant).image;
    const Image from_minus_x = render(two_blob_scene(180), variant).image;
    const Eigen::Vector4f a = from_plus_x.rgba(24, 20), b = from_minus_x.rgba(24, 20);
    EXPECT_GT(a[3], 0.99f) << variant;
    EXPECT_GT(a[0], 0.6f) << variant;
    EXPECT_LT(a[2], 0.02f) << variant;
    EXPECT_GT(b[3], 0.99f) << variant;
    EXPECT_GT(b[2], 0.6f) << variant;
    EXPECT_LT(b[0], 0.02f) << variant;
  }
}

TEST(RbfRender, OctreeFieldMatchesTheReferenceInEveryMode) {
  for (const std::string mode : {"slices", "plane", "iso"}) {
    const Scene scene = two_blob_scene(30, mode);
    const RenderOutput ref = render(scene, "reference");
    const RenderOutput oct = render(scene, "octree-cpu");
    ASSERT_EQ(ref.field.size(), oct.field.size()) << mode;
    ASSERT_GT(ref.field.size(), 0u);
    double max_diff = 0;
    for (std::size_t i = 0; i < ref.field.size(); ++i) max_diff = std::max(max_diff, std::abs(ref.field[i] - oct.field[i]));
    // ε = 1e-3 of the range 2, at most one RBF left out of a cell; plus float rounding.
    EXPECT_LT(max_diff, 2e-3 + 1e-5) << mode;
    EXPECT_GT(oct.counters.at("cells"), 1) << mode;
    EXPECT_LT(oct.counters.at("gaussians_evaluated"), ref.counters.at("gaussians_evaluated")) << mode;
  }
}

TEST(RbfRender, FixedProgramsPadAndSplitPassesWithoutChangingValues) {
  const Scene plain = two_blob_scene(30);
  nlohmann::json j = plain.json;
  j["octree"] = {{"epsilon", 1e-3}, {"max_rbfs_per_cell", 100}, {"programs", {1, 4}}};  // one cell, 2 RBFs: 1 pass, padded to 4
  const RenderOutput padded = render(Scene::parse(j, plain.file), "octree-cpu");
  j["octree"]["programs"] = {1};  // 2 passes of 1 RBF
  const RenderOutput multipass = render(Scene::parse(j, plain.file), "octree-cpu");
  j["octree"].erase("programs");
  const RenderOutput unlimited = render(Scene::parse(j, plain.file), "octree-cpu");
  ASSERT_EQ(unlimited.field.size(), padded.field.size());
  for (std::size_t i = 0; i < unlimited.field.size(); ++i) {
    ASSERT_NEAR(padded.field[i], unlimited.field[i], 1e-6);
    ASSERT_NEAR(multipass.field[i], unlimited.field[i], 1e-6);
  }
  const double fragments = unlimited.counters.at("fragments");
  EXPECT_EQ(padded.counters.at("gaussians_evaluated"), 4 * fragments);
  EXPECT_EQ(padded.counters.at("gaussians_padding"), 2 * fragments);
  EXPECT_EQ(multipass.counters.at("fragment_passes"), 2 * fragments);
  EXPECT_EQ(unlimited.counters.at("gaussians_evaluated"), 2 * fragments);
}

TEST(RbfRender, IsosurfaceIsLitFromTheGradient) {
  const RenderOutput out = render(two_blob_scene(0, "iso"), "reference");
  const Eigen::Vector4f centre = out.image.rgba(24, 20), edge = out.image.rgba(24 + 4, 20);
  EXPECT_EQ(centre[3], 1.0f);
  EXPECT_GT(centre[0], edge[0]);  // the normal faces the viewer at the centre of the red blob's isosurface
  EXPECT_EQ(out.image.rgba(0, 0)[3], 0.0f);
}

// Every mode (slices, plane, iso) through the OpenCL kernels and the CPU batches, fragment by
// fragment against the octree's double sum within the rounding bound of float_bound.h (before: CL
// within 1e-5 and half within 2e-2 of the CPU, on a range of 2, and skipped on any fallback).
TEST(RbfRender, OpenClAndCpuMatchTheOctreeSumInEveryMode) {
  const bool kernels_run = test::opencl_platforms() > 0;  // 0 in a build without OpenCL
  for (const std::string mode : {"slices", "plane", "iso"}) {
    const Scene scene = two_blob_scene(30, mode);
    const LoadedRbfScene loaded = load_rbf_scene(scene, 2);
    const Octree octree(*loaded.model, loaded.rbf.octree);
    const std::vector<Eigen::Vector3d> where = test::fragment_positions(*loaded.frame);
    for (const std::string variant : {"octree-cpu", "octree-opencl", "octree-opencl-half"}) {
      const RenderOutput out = render(scene, variant);
      if (variant != "octree-cpu") {
        EXPECT_EQ(out.fallback.empty(), kernels_run) << variant << ": " << out.fallback;
      }
      const bool half = variant == "octree-opencl-half" && kernels_run;
      const test::FragmentCheck c = test::check_fragments(out.field, octree, where, half ? test::kHalfStorage : test::kFloatStorage);
      EXPECT_LE(c.worst_ratio, 1.0) << variant << " " << mode << ": " << c.describe();
    }
  }
}

}  // namespace
}  // namespace fcv::rbf
