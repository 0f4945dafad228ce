// The contour orderings of the shear-warp variants (thesis §3.3) against the depth-ordered
// projection and the reference: the MIP ordering gives the image of the unordered projection
// (exactly for epsilon = 0, within epsilon otherwise) while projecting a fraction of the voxels;
// the per-slice lists store only voxels with g > 0; images do not depend on the thread count.
#include "accelerated/contour/mip_ordering.h"
#include "core/error.h"
#include "tests/twolevel/test_shearwarp_util.h"

#include <gtest/gtest.h>

#include <cstring>
#include <iostream>

namespace fcv {
namespace {

using nlohmann::json;
using test::ShearWarpPair;

constexpr int kImage = 96;

// Random balls with soft edges (gradients at their boundaries only, like segmented CT),
// rendered as one contour object (label 1 everywhere, the contour default).
struct ContourCase {
  std::shared_ptr<Volume> volume;
  LabelVolume labels;
};
ContourCase contour_case(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1), r(5, 11), w(0.4, 1.0);
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector2d>> balls;
  for (int n = 0; n < 6; ++n) balls.push_back({Eigen::Vector3d(u(rng), u(rng), u(rng)) * 12, {r(rng), w(rng)}});
  ContourCase c;
  c.volume = test::make_volume({48, 48, 44}, [balls](const Eigen::Vector3d& p) {
    double v = 0;
    for (const auto& [centre, rw] : balls) v = std::max(v, rw[1] / (1 + std::exp(((p - centre).norm() - rw[0]) / 0.7)));
    return v;
  });
  c.labels = test::uniform_labels(c.volume->grid);
  return c;
}

bool identical(const Image& a, const Image& b) {
  return std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

TEST(ContourMipOrdering, SameImageAsTheUnorderedProjection) {
  std::mt19937 rng(41);
  for (const char* compositing : {"mip", "mip-depth"}) {
    const ContourCase c = contour_case(rng);
    const json fields = {{"contour", {{"compositing", compositing}, {"exponent", 4}}}};
    ShearWarpPair p(fields, c.volume, c.labels, LocalMode::Contour);
    const shearwarp::MipOrderedLists ordered(*p.bound, "test", 0);
    for (int view = 0; view < 3; ++view) {
      const Camera camera(test::random_view(rng), c.volume->grid.bounding_radius(), kImage, kImage);
      const Image unordered = p.shear_warp(camera);
      shearwarp::MipOrderedRenderer exact(*p.bound, ordered, 0.0);
      EXPECT_TRUE(identical(unordered, exact.render(camera, 0))) << compositing << " view " << view;
      std::map<std::string, double> counters;
      shearwarp::MipOrderedRenderer skipping(*p.bound, ordered);
      const Image fast = skipping.render(camera, 0, &counters);
      EXPECT_LE(compare_images(unordered, fast).max_abs, shearwarp::kContourEpsilon) << compositing << " view " << view;
      EXPECT_GT(counters.at("voxels_skipped_fraction"), 0.2);  // exponent 4, epsilon 1/255: about 30% measured
      std::cout << compositing << ": skipped " << counters.at("voxels_skipped_fraction") << " of "
                << counters.at("voxels_stored") << " stored voxels\n";
      EXPECT_GT(counters.at("groups_skipped"), 0);
    }
  }
}

// Several objects under global MIP: any number of crossings reduce to one maximum.
TEST(ContourMipOrdering, SeveralObjectsUnderGlobalMip) {
  std::mt19937 rng(43);
  auto volume = test::random_field({44, 44, 44}, rng, 8);
  const LabelVolume labels = test::random_labels(volume->grid, rng, 3);
  const json objects = json::array({{{"label", 1}, {"opacity", 0.9}}, {{"label", 2}, {"contour", {{"exponent", 2}}}},
                                    {{"label", 3}, {"opacity", 0.6}}});
  ShearWarpPair p({{"objects", objects}, {"global", "mip"}}, volume, labels, LocalMode::Contour);
  const shearwarp::MipOrderedLists ordered(*p.bound, "test", 0);
  const Camera camera(test::random_view(rng), volume->grid.bounding_radius(), kImage, kImage);
  shearwarp::MipOrderedRenderer exact(*p.bound, ordered, 0.0);
  EXPECT_TRUE(identical(p.shear_warp(camera), exact.render(camera, 0)));
}

TEST(ContourMipOrdering, RejectsScenesThatNeedDepthOrder) {
  std::mt19937 rng(47);
  auto volume = test::random_field({24, 24, 24}, rng);
  const LabelVolume labels = test::random_labels(volume->grid, rng, 2);
  ShearWarpPair lmip({{"contour", {{"compositing", "lmip"}}}}, volume, labels, LocalMode::Contour);
  EXPECT_THROW(shearwarp::MipOrderedLists(*lmip.bound, "test", 0), InputError);
  ShearWarpPair two({{"objects", json::array({{{"label", 1}}, {{"label", 2}}})}}, volume, labels, LocalMode::Contour);
  EXPECT_THROW(shearwarp::MipOrderedLists(*two.bound, "test", 0), InputError);
}

TEST(ContourMipOrdering, SameImageForOneAndTwoThreads) {
  std::mt19937 rng(53);
  const ContourCase c = contour_case(rng);
  ShearWarpPair p({}, c.volume, c.labels, LocalMode::Contour);
  const shearwarp::MipOrderedLists ordered(*p.bound, "test", 0);
  const Camera camera(test::random_view(rng), c.volume->grid.bounding_radius(), kImage, kImage);
  shearwarp::MipOrderedRenderer r(*p.bound, ordered);
  std::map<std::string, double> one, two;
  EXPECT_TRUE(identical(r.render(camera, 1, &one), r.render(camera, 2, &two)));
  EXPECT_EQ(one.at("voxels_processed"), two.at("voxels_processed"));
}

// Per-slice lists for LMIP and blending (thesis §3.3): only voxels with g > 0 are stored and
// projected; the images stay within the contour bound of tests/twolevel against the reference.
TEST(ContourSliceOrdering, StoresOnlySurfaceVoxelsAndMatchesTheReference) {
  std::mt19937 rng(59);
  const ContourCase c = contour_case(rng);
  for (const char* compositing : {"lmip", "blend", "mip"}) {
    ShearWarpPair p({{"contour", {{"compositing", compositing}, {"surfaceness", {0.1, 0.4}}}}}, c.volume, c.labels,
                    LocalMode::Contour);
    std::size_t surface_voxels = 0;
    const Grid& g = c.volume->grid;
    for (int k = 0; k < g.dims[2]; ++k)
      for (int j = 0; j < g.dims[1]; ++j)
        for (int i = 0; i < g.dims[0]; ++i)
          surface_voxels += contour_surfaceness(p.bound->scene.styles[0].contour, p.bound->gradient_magnitude(i, j, k)) > 0;
    EXPECT_EQ(p.lists->stored(), surface_voxels);
    EXPECT_LT(double(surface_voxels), 0.5 * double(g.voxel_count()));
    const Camera camera(test::random_view(rng), g.bounding_radius(), kImage, kImage);
    std::map<std::string, double> counters;
    const Image fast = p.shear_warp(camera, 0, {}, &counters);
    EXPECT_LE(counters.at("voxels_processed"), double(surface_voxels));
    EXPECT_GT(test::psnr(p.reference->render(camera, 0), fast), 22) << compositing;
  }
}

}  // namespace
}  // namespace fcv
