// The bilinear-resampling shear-warp (accelerated/twolevel/bilinear_shear_warp.h) against the
// reference ray caster and against the nearest-pixel shear-warp it refines (issue 13, second
// bullet): on fresh random scenes it beats a PSNR bound that the nearest variant misses on the
// same images; an x-ray of a linear field, whose exact image is known, is closer with
// resampling; 1 and 2 threads give the same image bit for bit.
//
// Scenes: random smooth fields (test_shearwarp_util.h) of 20 x 22 x 18 voxels seen at 96²,
// about 2.5 pixels per voxel, so that where a voxel is sampled shows. Where objects cover the
// whole volume (uniform labels), the sample position is the main error of the nearest variant;
// where random objects meet, both variants share the errors of the object boundaries (one
// sample per slice against the reference's cell-exact segments), and resampling must not lose.
#include "accelerated/twolevel/bilinear_shear_warp.h"
#include "accelerated/twolevel/voxel_objects_shear_warp.h"
#include "core/sampling.h"
#include "tests/twolevel/test_shearwarp_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>

// Names in a namespace of their own: the test sources are one unity build.
namespace fcv::bilinear_test {
namespace {

using nlohmann::json;
using test::ShearWarpPair;

constexpr int kImageSize = 96;
constexpr std::array<int, 3> kDims = {20, 22, 18};
constexpr int kBlobs = 10;

Image bilinear(const ShearWarpPair& p, const Camera& camera, int threads = 0, shearwarp::ShearWarpOptions options = {},
               std::map<std::string, double>* counters = nullptr) {
  shearwarp::BilinearShearWarpRenderer renderer(*p.bound, threads, shearwarp::kDefaultGradientBits, options);
  return renderer.render(camera, threads, counters);
}

bool same_pixels(const Image& a, const Image& b) {
  return a.width == b.width && a.height == b.height &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

// PSNR (dB, peak 1) over several images of one size together: of their mean squared error.
struct PooledPsnr {
  double squared = 0;
  int images = 0;
  void add(const Image& reference, const Image& image) {
    const double rmse = compare_images(reference, image).rmse;
    squared += rmse * rmse;
    ++images;
  }
  double db() const { return -10 * std::log10(squared / images); }
};

struct ModeResult {
  PooledPsnr nearest, bilinear;
  std::string worst;  // the image where bilinear lost most against nearest, for messages
  double worst_loss = -1e9;
};

const std::vector<Projection> kBothProjections = {Projection::Orthographic, Projection::Perspective};

// Per local mode, over `scenes` random scenes, each seen from one random view per projection.
ModeResult measure_mode(const std::string& mode, bool uniform, std::uint32_t seed, int scenes = 3,
                        const std::vector<Projection>& projections = kBothProjections) {
  std::mt19937 rng(seed);
  ModeResult out;
  for (int scene = 0; scene < scenes; ++scene) {
    auto volume = test::random_field(kDims, rng, kBlobs);
    const LabelVolume labels = uniform ? test::uniform_labels(volume->grid) : test::random_labels(volume->grid, rng, 3);
    json objects = json::array();
    for (int l = 1; l <= (uniform ? 1 : 3); ++l) objects.push_back({{"label", l}, {"mode", mode}});
    const bool global_mip = mode == "mip" || mode == "lmip";
    ShearWarpPair p({{"objects", objects}, {"global", global_mip ? "mip" : "dvr"}}, volume, labels);
    for (const Projection projection : projections) {
      const Camera camera(test::random_view(rng, 25, projection), volume->grid.bounding_radius(), kImageSize, kImageSize);
      const Image reference = p.reference->render(camera, 0);
      const Image nearest = p.shear_warp(camera), resampled = bilinear(p, camera);
      out.nearest.add(reference, nearest);
      out.bilinear.add(reference, resampled);
      const double loss = test::psnr(reference, nearest) - test::psnr(reference, resampled);
      if (loss > out.worst_loss) {
        out.worst_loss = loss;
        out.worst = mode + " scene " + std::to_string(scene) + (projection == Projection::Perspective ? " perspective" : " parallel") +
                    ", azimuth " + std::to_string(camera.spec().azimuth_deg) + ", elevation " +
                    std::to_string(camera.spec().elevation_deg);
      }
    }
  }
  return out;
}

// Pooled PSNR bounds (dB) on objects that fill the volume, 3 scenes x 2 views (parallel and
// perspective) per mode. Measured (seed 2024), nearest / bilinear: mip 37.7 / 47.4, lmip 37.1 /
// 47.3, xray 46.3 / 49.0, surface 29.5 / 31.6; dvr, parallel views only, 6 scenes: 44.2 / 46.5.
// Each bound lies between, so that the nearest variant misses it: the test fails unless
// resampling gains. Perspective DVR gains nothing measurable (the opacity of every ray is
// corrected for the central ray's slice step, an error both variants share that dominates
// there), contours neither (thin lines of the view weight, sampled once per slice in both):
// there the bilinear images must only not lose (ResampledObjectBoundariesDoNotLose).
struct GainBound {
  std::string mode;
  double psnr_db;
  std::vector<Projection> projections;
  int scenes;
};
const GainBound kGainBounds[] = {{"mip", 43, kBothProjections, 3},
                                 {"lmip", 43, kBothProjections, 3},
                                 {"xray", 47.7, kBothProjections, 3},
                                 {"surface", 30.5, kBothProjections, 3},
                                 {"dvr", 45.5, {Projection::Orthographic}, 6}};

TEST(BilinearShearWarp, BeatsABoundTheNearestVariantMissesOnFilledVolumes) {
  for (const GainBound& b : kGainBounds) {
    const ModeResult r = measure_mode(b.mode, true, 2024, b.scenes, b.projections);
    EXPECT_GT(r.bilinear.db(), b.psnr_db) << b.mode << ": bilinear, pooled over " << r.bilinear.images << " images";
    EXPECT_LT(r.nearest.db(), b.psnr_db) << b.mode << ": nearest, pooled over " << r.nearest.images << " images";
    // No image much worse than with the nearest voxel (measured: at most 0.25 dB).
    EXPECT_LT(r.worst_loss, 0.5) << r.worst;
  }
}

// Random objects in one mode each time: resampling must not lose where objects meet (pooled
// PSNR at most 0.5 dB below the nearest variant's; measured: -0.2 ... +0.6 dB with gcc 12, and
// -0.32 dB for surface with clang 14, whose rounding moves a few surface hits), and contours
// (filled or not) must not lose either.
TEST(BilinearShearWarp, ResampledObjectBoundariesDoNotLose) {
  for (const std::string mode : {"dvr", "mip", "lmip", "surface", "xray", "contour"}) {
    const ModeResult r = measure_mode(mode, false, 77, 2);
    EXPECT_GT(r.bilinear.db(), r.nearest.db() - 0.5) << mode << ": bilinear " << r.bilinear.db() << " dB, nearest "
                                                     << r.nearest.db() << " dB; worst image " << r.worst;
  }
  for (const std::string mode : {"contour", "dvr"}) {
    const ModeResult r = measure_mode(mode, true, 2024, 3, {Projection::Perspective});
    EXPECT_GT(r.bilinear.db(), r.nearest.db() - 0.3) << mode << ", filled, perspective: bilinear " << r.bilinear.db()
                                                     << " dB, nearest " << r.nearest.db() << " dB; worst image " << r.worst;
  }
}

// An x-ray of a linear field f = a + g . x over one object filling the volume: the exact
// integral along a ray is the chord length times f at the chord's midpoint. Bilinear
// resampling is exact on a linear field, the nearest voxel is off by g . (voxel - p): resampled,
// the interior pixels (rays entering and leaving through the front and back slices) must be
// closer to the exact image, and within a bound of it.
TEST(BilinearShearWarp, XrayOfALinearFieldIsCloserToTheExactIntegral) {
  const Eigen::Vector3d slope(0.04, 0.07, -0.05);
  constexpr double kOffset = 1.5;
  auto volume = test::make_volume(kDims, [&](const Eigen::Vector3d& p) { return kOffset + slope.dot(p); });
  const LabelVolume labels = test::uniform_labels(volume->grid);
  constexpr double kXrayScale = 0.01;  // keeps the intensity below the clamp at 1
  ShearWarpPair p({{"objects", json::array({{{"label", 1}, {"mode", "xray"}, {"xray_scale", kXrayScale}}})}}, volume,
                  labels);
  const Grid& grid = volume->grid;
  const ObjectStyle& style = p.bound->scene.styles[0];
  std::mt19937 rng(31);
  for (int view = 0; view < 3; ++view) {
    CameraSpec spec = test::random_view(rng, 20);
    const Camera camera(spec, grid.bounding_radius(), kImageSize, kImageSize);
    const Image nearest = p.shear_warp(camera), resampled = bilinear(p, camera);
    const int axis = shearwarp::factorize(camera, grid).frame.axis;
    double error_nearest = 0, error_bilinear = 0;
    int pixels = 0;
    for (int y = 0; y < kImageSize; ++y)
      for (int x = 0; x < kImageSize; ++x) {
        const Ray ray = camera.ray(x + 0.5, y + 0.5);
        const Eigen::Vector3d o = grid.centred_to_index(ray.origin), d = ray.dir.cwiseQuotient(grid.spacing);
        const Eigen::Vector3d hi(grid.dims[0] - 1, grid.dims[1] - 1, grid.dims[2] - 1);
        double t0, t1;
        if (!intersect_box(o, d, Eigen::Vector3d::Zero(), hi, t0, t1)) continue;
        // Interior rays only: both ends on the faces across the principal axis, one voxel
        // inside the other faces (the silhouettes differ for other reasons).
        const Eigen::Vector3d in = o + t0 * d, out = o + t1 * d;
        bool interior = true;
        for (int a = 0; a < 3; ++a)
          if (a != axis)
            interior = interior && std::min(in[a], out[a]) > 1 && std::max(in[a], out[a]) < hi[a] - 1;
        if (!interior) continue;
        const double integral = (t1 - t0) * (kOffset + slope.dot(grid.index_to_centred(0.5 * (in + out))));
        const double exact = xray_representative(style, integral)[3];
        error_nearest += std::abs(nearest.rgba(x, y)[3] - exact);
        error_bilinear += std::abs(resampled.rgba(x, y)[3] - exact);
        ++pixels;
      }
    ASSERT_GT(pixels, kImageSize * kImageSize / 20) << "view " << view;
    error_nearest /= pixels;
    error_bilinear /= pixels;
    // Measured: mean absolute error 3e-4 ... 2e-3 nearest, 1e-8 ... 2e-8 bilinear (exact up to the
    // float sums along the ray: intensities ~0.3).
    EXPECT_LT(error_bilinear, 0.01 * error_nearest) << "view " << view << ": nearest " << error_nearest;
    EXPECT_LT(error_bilinear, 1e-6) << "view " << view;
  }
}

// Pre-classified voxel colours (reference/twolevel/voxel_objects.h) of one object filling the
// grid, smooth colours and opacities: resampling the premultiplied colours, as the reference
// interpolates them, must not lose against the nearest-voxel projection and must stay near the
// reference (measured, 3 parallel views pooled: nearest 38.7 dB, bilinear 38.9 dB: the gain is
// small here, the error of one opacity sample per slice dominates both).
TEST(BilinearShearWarp, VoxelColoursAreResampledPremultiplied) {
  VoxelObjects o;
  o.grid.dims = kDims;
  o.grid.spacing = Eigen::Vector3d::Ones();
  o.labels.assign(o.grid.voxel_count(), 1);
  o.rgba.resize(o.grid.voxel_count());
  for (int k = 0; k < kDims[2]; ++k)
    for (int j = 0; j < kDims[1]; ++j)
      for (int i = 0; i < kDims[0]; ++i)
        o.rgba[o.grid.index(i, j, k)] = Eigen::Vector4f(0.5f + 0.5f * std::sin(0.5f * i), 0.5f + 0.5f * std::cos(0.4f * j),
                                                        0.5f, 0.08f + 0.07f * std::sin(0.3f * k + 0.4f * i));
  ObjectStyle style;
  style.label = 1;
  o.objects = {style};
  const VoxelObjectScene bound_objects = voxel_object_scene(o);
  const BoundScene bound = bind_scene(bound_objects.scene, bound_objects.volume, bound_objects.labels, "voxel objects", 0,
                                      bound_objects.colours);
  shearwarp::BilinearShearWarpRenderer resampling(bound, 0);
  const shearwarp::VoxelObjectsShearWarp nearest(o, 0);
  std::mt19937 rng(13);
  PooledPsnr with_nearest, with_bilinear;
  for (int view = 0; view < 3; ++view) {
    const Camera camera(test::random_view(rng), o.grid.bounding_radius(), kImageSize, kImageSize);
    const Image reference = render_voxel_objects_reference(o, camera, 0);
    with_nearest.add(reference, nearest.render(camera, 0));
    with_bilinear.add(reference, resampling.render(camera, 0));
  }
  EXPECT_GT(with_bilinear.db(), with_nearest.db());
  EXPECT_GT(with_bilinear.db(), 37.5);
}

// The same image for 1 and 2 threads, bit for bit: mixed modes (contours are in the tests above),
// modulation by gradient and by distance, clipping, both projections,
// with and without early ray termination; and a renderer's frames do not depend on the frames
// before (every frame resamples from the volume).
TEST(BilinearShearWarp, ThreadCountsAndRepeatedFramesGiveIdenticalImages) {
  std::mt19937 rng(5);
  auto volume = test::random_field(kDims, rng, kBlobs);
  const LabelVolume labels = test::random_labels(volume->grid, rng, 3);
  const json objects = json::array({{{"label", 1}, {"mode", "dvr"}, {"modulate", {{"by", "gradient"}, {"range", {0.0, 0.2}}}}},
                                    {{"label", 2}, {"mode", "dvr"}, {"modulate", {{"by", "distance"}, {"to", 1}}}},
                                    {{"label", 3}, {"mode", "surface"}, {"opacity", 0.7}}});
  const json clip = json::array({{{"normal", {0, 0, 1}}, {"objects", {1}}, {"clipped", "drop"}}});
  ShearWarpPair p({{"objects", objects}, {"clip_planes", clip}}, volume, labels);
  for (const double termination : {2.0, 0.9})
    for (const Projection projection : {Projection::Orthographic, Projection::Perspective}) {
      shearwarp::ShearWarpOptions options;
      options.termination_opacity = termination;
      const Camera first(test::random_view(rng, 25, projection), volume->grid.bounding_radius(), kImageSize, kImageSize);
      const Camera second(test::random_view(rng, 25, projection), volume->grid.bounding_radius(), kImageSize, kImageSize);
      const Image one = bilinear(p, first, 1, options);
      EXPECT_TRUE(same_pixels(one, bilinear(p, first, 2, options))) << "termination " << termination;
      shearwarp::BilinearShearWarpRenderer renderer(*p.bound, 2, shearwarp::kDefaultGradientBits, options);
      renderer.render(second, 2);  // another view first: it rewrites another principal axis, or the same one
      EXPECT_TRUE(same_pixels(one, renderer.render(first, 2))) << "termination " << termination;
      EXPECT_GT(test::psnr(p.reference->render(first, 0), one), 20) << "termination " << termination;
    }
}

// The table lookup of gradient codes against DirectionCode::encode: the same code for most
// directions, a neighbouring one (at most one step away) for the rest, the zero gradient kept.
TEST(BilinearShearWarp, DirectionLookupMatchesTheCode) {
  const shearwarp::DirectionCode code(shearwarp::kDefaultGradientBits);
  const shearwarp::DirectionLookup lookup(code);
  EXPECT_EQ(lookup.encode(Eigen::Vector3f::Zero()), code.zero());
  std::mt19937 rng(9);
  std::normal_distribution<float> n(0, 1);
  int same = 0;
  constexpr int kDirections = 20000;
  for (int i = 0; i < kDirections; ++i) {
    const Eigen::Vector3f g(n(rng), n(rng), n(rng));
    const std::uint16_t fast = lookup.encode(3.0f * g), exact = code.encode(g);
    same += fast == exact;
    const Eigen::Vector3d a = code.decode(fast), b = code.decode(exact);
    const double angle = std::acos(std::min(1.0, std::abs(a.dot(b))));  // two-sided codes
    EXPECT_LE(angle, 1.5 * code.step_radians()) << g.transpose();
  }
  EXPECT_GT(same, kDirections * 8 / 10);
}

}  // namespace
}  // namespace fcv::bilinear_test
