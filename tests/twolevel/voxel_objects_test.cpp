// Pre-classified voxel objects (thesis §4.5; reference/twolevel/voxel_objects.h) in the
// two-level renderers: the reference ray caster against closed forms of the emission-absorption
// integral, the shear-warp variant against the reference on random scenes, determinism, and
// the validation of bad input.
#include "accelerated/twolevel/shearwarp_variant.h"
#include "accelerated/twolevel/voxel_objects_shear_warp.h"
#include "core/error.h"
#include "core/sampling.h"
#include "reference/twolevel/voxel_objects.h"
#include "tests/twolevel/test_shearwarp_util.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <functional>
#include <random>
#include <stdexcept>

namespace fcv {
namespace voxel_objects_test {  // named: the unity build joins this file with the other tests
namespace {

using Colour = Eigen::Vector4f;

// Voxel objects on `dims` (spacing `spacing`): label(i, j, k) and rgba(i, j, k) per voxel, one
// object per label in `labels` (visible, opacity 1).
VoxelObjects make_objects(std::array<int, 3> dims, const std::function<std::uint16_t(int, int, int)>& label,
                          const std::function<Colour(int, int, int)>& rgba, std::vector<std::uint16_t> labels,
                          double spacing = 1) {
  VoxelObjects o;
  o.grid.dims = dims;
  o.grid.spacing = Eigen::Vector3d::Constant(spacing);
  o.labels.resize(o.grid.voxel_count());
  o.rgba.resize(o.grid.voxel_count(), Colour::Zero());
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i) {
        const std::size_t v = o.grid.index(i, j, k);
        o.labels[v] = label(i, j, k);
        if (o.labels[v] != 0) o.rgba[v] = rgba(i, j, k);
      }
  for (std::uint16_t l : labels) {
    ObjectStyle s;
    s.name = "object " + std::to_string(l);
    s.label = l;
    o.objects.push_back(s);
  }
  return o;
}

Camera head_on(const VoxelObjects& o, double elevation = 90, int size = 48) {
  CameraSpec spec;
  spec.elevation_deg = elevation;  // +90: looking down -z; -90: up +z
  return Camera(spec, o.grid.bounding_radius(), size, size);
}

// The ray of pixel (x, y) in index coordinates, and its chord through [lo, hi] (index units; 0 when it misses).
struct IndexRay {
  Eigen::Vector3d origin, dir;
  double chord = 0;
};
IndexRay index_ray(const Camera& camera, const Grid& g, int x, int y, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const Ray r = camera.ray(x + 0.5, y + 0.5);
  IndexRay out{g.centred_to_index(r.origin), r.dir.cwiseQuotient(g.spacing)};
  double t0, t1;
  if (intersect_box(out.origin, out.dir, lo, hi, t0, t1) && t1 > std::max(t0, 0.0))
    out.chord = (t1 - std::max(t0, 0.0)) * out.dir.norm();
  return out;
}

bool same_pixels(const Image& a, const Image& b) {
  return a.width == b.width && a.height == b.height &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

// ---- the reference against closed forms ------------------------------------------------------

// One object filling the grid, constant colour c and opacity alpha per voxel length: the
// interpolated opacity is alpha everywhere in the box [0, dims - 1], so the emission-absorption
// integral along a chord of L voxels gives opacity 1 - (1 - alpha)^L and the straight colour c
// (the fine-step product of (1 - alpha)^length is exact). Head-on and oblique views, spacing
// 0.5 (L counts voxels, not world units); the shear-warp's slice-step correction is exact on
// this field as well (front and back slices stand for half a step each).
TEST(VoxelObjectsReference, UniformObjectOpacityIsOneMinusTransmittanceOfTheChord) {
  const double alpha = 0.08;
  const Colour c(0.8f, 0.3f, 0.2f, float(alpha));
  const VoxelObjects o = make_objects({20, 18, 16}, [](int, int, int) { return 1; }, [&](int, int, int) { return c; },
                                      {1}, 0.5);
  const shearwarp::VoxelObjectsShearWarp fast(o, 1);
  const Eigen::Vector3d lo(0, 0, 0), hi(19, 17, 15);
  for (const auto& [azimuth, elevation] : std::vector<std::pair<double, double>>{{0, 90}, {30, 62}, {-10, -75}}) {
    CameraSpec spec;
    spec.azimuth_deg = azimuth;
    spec.elevation_deg = elevation;
    const Camera camera(spec, o.grid.bounding_radius(), 40, 40);
    const Image image = render_voxel_objects_reference(o, camera, 1);
    const Image sw = fast.render(camera, 1);
    int hit = 0;
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 40; ++x) {
        const IndexRay r = index_ray(camera, o.grid, x, y, lo, hi);
        const Colour p = image.rgba(x, y);
        if (r.chord == 0) {
          EXPECT_EQ(p[3], 0.0f) << x << ", " << y;
          continue;
        }
        ++hit;
        const double expected = 1 - std::pow(1 - alpha, r.chord);
        ASSERT_NEAR(p[3], expected, 2e-6) << "elevation " << elevation << ", pixel " << x << ", " << y;
        for (int ch = 0; ch < 3; ++ch) ASSERT_NEAR(p[ch], c[ch] * expected, 2e-6);
        // Shear-warp, head-on only (oblique, its chords are whole slice steps in a sheared box).
        if (elevation == 90 && r.chord > 0 && x > 0 && y > 0 && x < 39 && y < 39 &&
            index_ray(camera, o.grid, x - 1, y - 1, lo, hi).chord > 0 && index_ray(camera, o.grid, x + 1, y + 1, lo, hi).chord > 0) {
          ASSERT_NEAR(sw.rgba(x, y)[3], expected, 1e-4) << "shear-warp, pixel " << x << ", " << y;
        }
      }
    EXPECT_GT(hit, 400);
  }
}

// 2 * the integral over s in [0, 1/2] of ln(1 - alpha (1 - s)): the log-transmittance of the two
// half-voxel borders of a slab, where the interpolated opacity falls linearly to 0 (the voxels
// outside count as transparent). With u = 1 - alpha (1 - s): (2 / alpha) [u ln u - u].
double border_log_transmittance(double alpha) {
  auto F = [](double u) { return u * std::log(u) - u; };
  return 2 / alpha * (F(1 - alpha / 2) - F(1 - alpha));
}
// The error bound of the midpoint rule with step h on those two borders: 2 * (h^2 / 24) * (1/2) *
// max |f''|, f''(s) = -alpha^2 / (1 - alpha (1 - s))^2 largest at s = 0.
double border_midpoint_error(double alpha, double h) { return h * h / 24 * alpha * alpha / ((1 - alpha) * (1 - alpha)); }

// A slab of voxels k0..k1 inside the grid, seen head-on through its interior (every x-y
// neighbour of the ray inside the slab): the object's segment is its cells, [k0 - 1/2, k1 + 1/2];
// the opacity is alpha on [k0, k1] and ramps to 0 over the half voxel at each face, so
// ln T = (k1 - k0) ln(1 - alpha) + border_log_transmittance(alpha), up to the midpoint rule's
// error on the ramps (the fine step, 1/4 voxel, has its ends on k0 and k1). The colour stays the
// voxels' colour. Negative controls: the chords of k1 - k0 and k1 - k0 + 1 voxels of full opacity.
TEST(VoxelObjectsReference, SlabInsideTheGridSeenHeadOn) {
  for (const double alpha : {0.1, 0.35, 0.7}) {
    const int k0 = 5, k1 = 10;
    const Colour c(0.2f, 0.9f, 0.5f, float(alpha));
    const VoxelObjects o = make_objects(
        {24, 22, 16}, [&](int i, int j, int k) { return i >= 3 && i <= 20 && j >= 3 && j <= 18 && k >= k0 && k <= k1 ? 1 : 0; },
        [&](int, int, int) { return c; }, {1});
    const Camera camera = head_on(o);
    const Image image = render_voxel_objects_reference(o, camera, 1);
    const double alpha_f = double(c[3]);
    const double log_t = (k1 - k0) * std::log(1 - alpha_f) + border_log_transmittance(alpha_f);
    const double tolerance = border_midpoint_error(alpha_f, 0.25) + 1e-5;
    int interior = 0;
    for (int y = 0; y < camera.height(); ++y)
      for (int x = 0; x < camera.width(); ++x) {
        const IndexRay r = index_ray(camera, o.grid, x, y, {0, 0, 0}, {23, 21, 15});
        const Eigen::Vector3d p = r.origin;  // head-on: x, y constant along the ray
        if (!(p.x() >= 4 && p.x() <= 19 && p.y() >= 4 && p.y() <= 17)) continue;
        ++interior;
        const Colour q = image.rgba(x, y);
        ASSERT_NEAR(std::log(1.0 - double(q[3])), log_t, tolerance) << "alpha " << alpha << ", pixel " << x << ", " << y;
        for (int ch = 0; ch < 3; ++ch) ASSERT_NEAR(q[ch] / q[3], c[ch], 1e-5);
      }
    EXPECT_GT(interior, 300);
    for (const int chord : {k1 - k0, k1 - k0 + 1}) EXPECT_GT(std::abs(log_t - chord * std::log(1 - alpha_f)), 10 * tolerance);
  }
}

// Two objects one behind the other (label 1 for k < 8, label 2 behind it): global DVR composites
// their representatives "over", front to back, in either viewing direction: the pixel is
// P_front + (1 - alpha_front) P_back with each P the image of that object alone. Global MIP
// keeps the more opaque representative (the opacity is what MIP of MIP compares for DVR
// objects, global_mip_key).
TEST(VoxelObjectsReference, TwoObjectsCompositeOverAndGlobalMipPicksTheMoreOpaque) {
  const Colour c1(1.0f, 0.2f, 0.1f, 0.06f), c2(0.1f, 0.4f, 1.0f, 0.25f);
  VoxelObjects both = make_objects(
      {16, 16, 16}, [](int, int, int k) { return k < 8 ? 1 : 2; }, [&](int, int, int k) { return k < 8 ? c1 : c2; }, {1, 2});
  VoxelObjects only1 = both, only2 = both;
  only1.objects[1].visible = false;
  only2.objects[0].visible = false;
  for (const double elevation : {90.0, -90.0}) {
    const Camera camera = head_on(both, elevation, 24);
    const Image p1 = render_voxel_objects_reference(only1, camera, 1);
    const Image p2 = render_voxel_objects_reference(only2, camera, 1);
    const Image over = render_voxel_objects_reference(both, camera, 1);
    both.global = GlobalMode::Mip;
    const Image mip = render_voxel_objects_reference(both, camera, 1);
    both.global = GlobalMode::Dvr;
    const bool one_in_front = elevation < 0;  // looking up +z meets k < 8 first
    int drawn = 0;
    for (int y = 0; y < 24; ++y)
      for (int x = 0; x < 24; ++x) {
        const Colour a = p1.rgba(x, y), b = p2.rgba(x, y);
        if (a[3] == 0) continue;
        ++drawn;
        const Colour front = one_in_front ? a : b, back = one_in_front ? b : a;
        const Colour expected = front + (1 - front[3]) * back;
        for (int ch = 0; ch < 4; ++ch) ASSERT_NEAR(over.rgba(x, y)[ch], expected[ch], 1e-6) << "elevation " << elevation;
        ASSERT_GT(b[3], a[3]);  // object 2 is the more opaque one on every ray
        for (int ch = 0; ch < 4; ++ch) ASSERT_EQ(mip.rgba(x, y)[ch], b[ch]);
        for (int ch = 0; ch < 3; ++ch) ASSERT_NEAR(a[ch] / a[3], c1[ch], 1e-5);  // each keeps its colour
      }
    EXPECT_GT(drawn, 150);  // 14 x 14 pixels
  }
}

// The object-wide opacity scales the representative; an invisible object draws nothing.
TEST(VoxelObjectsReference, ObjectOpacityScalesTheRepresentative) {
  VoxelObjects o = make_objects({12, 12, 12}, [](int, int, int) { return 3; },
                                [](int i, int, int) { return Colour(0.5f, 0.5f, 1.0f, 0.02f * float(i % 5)); }, {3});
  const Camera camera(CameraSpec{}, o.grid.bounding_radius(), 20, 20);
  const Image full = render_voxel_objects_reference(o, camera, 1);
  o.objects[0].opacity = 0.4;
  const Image scaled = render_voxel_objects_reference(o, camera, 1);
  double sum = 0;
  for (std::size_t n = 0; n < full.pixels.size(); ++n) {
    ASSERT_NEAR(scaled.pixels[n], 0.4f * full.pixels[n], 1e-6);
    sum += full.pixels[n];
  }
  EXPECT_GT(sum, 1.0);
}

// ---- shear-warp against the reference -------------------------------------------------------

// Random voxel objects: 2-4 balls and boxes (test_shearwarp_util.h), each with a random colour
// and peak opacity; per voxel the colour darkens and the opacity follows a smooth random field,
// 0 below a tenth of its peak (so objects have holes and soft borders).
VoxelObjects random_voxel_objects(std::array<int, 3> dims, std::mt19937& rng, int count) {
  const auto field = test::random_field(dims, rng);
  Grid grid;
  grid.dims = dims;
  const LabelVolume labels = test::random_labels(grid, rng, count);
  std::uniform_real_distribution<float> colour(0.1f, 1.0f), peak(0.05f, 0.6f);
  std::vector<Colour> object(std::size_t(count) + 1);
  for (auto& c : object) c = Colour(colour(rng), colour(rng), colour(rng), peak(rng));
  const double top = field->range[1];
  std::vector<std::uint16_t> present;
  for (const auto& [label, n] : labels.histogram())
    if (label != 0) present.push_back(label);
  VoxelObjects o = make_objects(
      dims, [&](int i, int j, int k) { return labels.at(i, j, k); },
      [&](int i, int j, int k) {
        const Colour& c = object[labels.at(i, j, k)];
        const float f = float(std::clamp(field->at(i, j, k) / top, 0.0, 1.0));
        const float a = f < 0.1f ? 0.0f : c[3] * f;
        return Colour(c[0] * (0.5f + 0.5f * f), c[1] * (0.5f + 0.5f * f), c[2] * (0.5f + 0.5f * f), a);
      },
      present);
  return o;
}

// PSNR of shear-warp against the reference (96² images of 48³-class scenes, views within 25° of
// a principal axis). Shear-warp projects each voxel onto its nearest base-plane pixel (at most
// half a voxel, ~0.4 pixel here) where the reference interpolates, and it gives a border voxel
// its full opacity over the slice step where the reference's interpolated opacity fades over
// the half voxel at an object's border: a correct image is nearer the reference than the
// reference moved by one pixel, the bound of expect_psnr_above_controls (which also checks that
// a blank, a shifted and a recoloured image fall below it); measured, every image beats it by
// 3.5 dB or more. The floor, 30 dB, is the lowest measured value (32.5 dB over the 24 images
// below, with and without early ray termination) less 2.5 dB; it matters where the one-pixel
// bound is lower (wide flat regions). On 128³ at 256² (DISABLED_Random128At256) it is ~50 dB.
constexpr double kVoxelObjectsPsnrFloor = 30;

TEST(VoxelObjectsShearWarp, AgainstTheReferenceOnRandomScenes) {
  std::mt19937 rng(31);
  double lowest = 1e9, margin = 1e9;
  for (int scene = 0; scene < 4; ++scene) {
    VoxelObjects o = random_voxel_objects({48, 44, 40}, rng, 2 + scene % 3);
    o.global = scene % 3 == 2 ? GlobalMode::Mip : GlobalMode::Dvr;
    const shearwarp::VoxelObjectsShearWarp fast(o, 0);
    shearwarp::ShearWarpOptions ert;  // early ray termination, as the shearwarp-ert variants
    ert.termination_opacity = shearwarp::kTerminationOpacity;
    const shearwarp::VoxelObjectsShearWarp fast_ert(o, 0, ert);
    for (int view = 0; view < 3; ++view) {
      const Projection projection = view == 2 ? Projection::Perspective : Projection::Orthographic;
      const Camera camera(test::random_view(rng, 25, projection), o.grid.bounding_radius(), 96, 96);
      const Image reference = render_voxel_objects_reference(o, camera, 0);
      const Image image = fast.render(camera, 0);
      lowest = std::min(lowest, test::psnr(reference, image));
      margin = std::min(margin, test::psnr(reference, image) - test::psnr(reference, test::shifted(reference, 1)));
      const std::string what = "scene " + std::to_string(scene) + ", view " + std::to_string(view) +
                               (o.global == GlobalMode::Mip ? ", global mip" : ", global dvr");
      test::expect_psnr_above_controls(reference, image, kVoxelObjectsPsnrFloor, what);
      const Image with_ert = fast_ert.render(camera, 0);
      test::expect_psnr_above_controls(reference, with_ert, kVoxelObjectsPsnrFloor, what + ", ert");
      lowest = std::min(lowest, test::psnr(reference, with_ert));
    }
  }
  std::printf("shear-warp against the reference: lowest PSNR %.2f dB, smallest margin over the 1-pixel shift %.2f dB\n",
              lowest, margin);
}

// Streamline-like objects (thesis §4.5: rasterized streamlines inside a DOI volume): random
// straight tubes of radius `radius` voxels, nearly opaque, in a faint volume object filling the
// grid. Thin objects are where nearest-pixel projection errs most.
VoxelObjects random_tubes(std::array<int, 3> dims, std::mt19937& rng, int tubes, double radius) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> segments;
  for (int n = 0; n < tubes; ++n) {
    Eigen::Vector3d a, b;
    for (int ax = 0; ax < 3; ++ax) a[ax] = u(rng) * (dims[ax] - 1), b[ax] = u(rng) * (dims[ax] - 1);
    segments.push_back({a, b});
  }
  auto on_tube = [&](int i, int j, int k) {
    const Eigen::Vector3d p(i, j, k);
    for (const auto& [a, b] : segments) {
      const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      if ((a + t * (b - a) - p).norm() <= radius) return true;
    }
    return false;
  };
  return make_objects(
      dims, [&](int i, int j, int k) { return on_tube(i, j, k) ? 2 : 1; },
      [&](int i, int j, int k) {
        return on_tube(i, j, k) ? Colour(1.0f, 0.8f, 0.2f, 0.9f)
                                : Colour(0.2f, 0.3f, 0.8f, 0.01f + 0.02f * float(i) / float(dims[0]));
      },
      {1, 2});
}

// Measured: 29.3 dB or more over the 3 images (radius 0.6, 1, 1.8 voxels), 1.8 dB or more above
// the reference moved one pixel; the floor is the lowest less 2.3 dB.
constexpr double kTubesPsnrFloor = 27;

TEST(VoxelObjectsShearWarp, ThinTubesAgainstTheReference) {
  std::mt19937 rng(47);
  double lowest = 1e9, margin = 1e9;
  for (const double radius : {0.6, 1.0, 1.8}) {
    const VoxelObjects o = random_tubes({48, 44, 40}, rng, 6, radius);
    const shearwarp::VoxelObjectsShearWarp fast(o, 0);
    const Camera camera(test::random_view(rng, 25), o.grid.bounding_radius(), 96, 96);
    const Image reference = render_voxel_objects_reference(o, camera, 0);
    const Image image = fast.render(camera, 0);
    lowest = std::min(lowest, test::psnr(reference, image));
    margin = std::min(margin, test::psnr(reference, image) - test::psnr(reference, test::shifted(reference, 1)));
    test::expect_psnr_above_controls(reference, image, kTubesPsnrFloor, "tubes of radius " + std::to_string(radius));
  }
  std::printf("tubes: lowest PSNR of shear-warp against the reference %.2f dB, smallest margin over the 1-pixel shift %.2f dB\n",
              lowest, margin);
}

// Only voxels of positive opacity are stored, once per principal axis.
TEST(VoxelObjectsShearWarp, StoresTheVoxelsOfPositiveOpacity) {
  std::mt19937 rng(37);
  const VoxelObjects o = random_voxel_objects({30, 28, 26}, rng, 3);
  std::size_t drawn = 0;
  for (std::size_t v = 0; v < o.labels.size(); ++v) drawn += o.labels[v] != 0 && o.rgba[v][3] > 0;
  const shearwarp::VoxelObjectsShearWarp fast(o, 1);
  EXPECT_GT(drawn, 500u);
  EXPECT_EQ(fast.stored(), drawn);
  // The list of a principal axis is built when a view first needs it: none before a frame,
  // all three after views along the three axes.
  EXPECT_EQ(fast.bytes(), 0u);
  std::vector<int> axes;
  for (const auto& [azimuth, elevation] : std::vector<std::pair<double, double>>{{0, 0}, {90, 0}, {0, 90}}) {
    CameraSpec spec;
    spec.azimuth_deg = azimuth;
    spec.elevation_deg = elevation;
    const Camera camera(spec, o.grid.bounding_radius(), 32, 32);
    axes.push_back(shearwarp::factorize(camera, o.grid).frame.axis);
    const std::size_t before = fast.bytes();
    fast.render(camera, 1);
    const std::size_t after = fast.bytes();
    EXPECT_GE(after, before + drawn * sizeof(shearwarp::ListVoxel));
    fast.render(camera, 1);
    EXPECT_EQ(fast.bytes(), after);  // built once
  }
  std::sort(axes.begin(), axes.end());
  EXPECT_EQ(axes, (std::vector<int>{0, 1, 2}));
}

// VoxelObjectsShearWarp draws what the generic lists draw, bit for bit.
TEST(VoxelObjectsShearWarp, ImagesEqualThoseOfTheGenericLists) {
  std::mt19937 rng(67);
  const VoxelObjects o = random_voxel_objects({26, 30, 22}, rng, 3);
  const shearwarp::VoxelObjectsShearWarp fast(o, 2);
  VoxelObjectScene s = voxel_object_scene(o);
  const BoundScene bound = bind_scene(std::move(s.scene), std::move(s.volume), std::move(s.labels), "test", 1, std::move(s.colours));
  const shearwarp::VoxelLists generic(bound, 1);
  for (int view = 0; view < 4; ++view) {
    const Camera camera(test::random_view(rng, 60, view % 2 ? Projection::Perspective : Projection::Orthographic),
                        o.grid.bounding_radius(), 48, 48);
    const Image expected = shearwarp::ShearWarpRenderer(bound, generic).render(camera, 1);
    EXPECT_FALSE(same_pixels(expected, Image(48, 48)));
    EXPECT_TRUE(same_pixels(expected, fast.render(camera, 2))) << "view " << view;
  }
}

// The direct list build for pre-classified voxels (VoxelLists::pre_classified) against the
// generic builder (VoxelLists' constructor): the same lists, field by field, and the same
// images, bit for bit, on random voxel-object scenes (odd sizes, an invisible object, voxels of
// opacity 0 inside objects, which the runs cross), with 1 and 2 threads.
void expect_same_lists(const shearwarp::VoxelLists& a, const shearwarp::VoxelLists& b, const std::string& what) {
  for (int axis = 0; axis < 3; ++axis) {
    const shearwarp::RenderList &x = a.list(axis), &y = b.list(axis);
    const std::string at = what + ", axis " + std::to_string(axis);
    EXPECT_EQ(x.frame.axis, y.frame.axis) << at;
    EXPECT_EQ(x.frame.column, y.frame.column) << at;
    EXPECT_EQ(x.frame.row, y.frame.row) << at;
    EXPECT_EQ(x.depth_count, y.depth_count) << at;
    EXPECT_EQ(x.keys, y.keys) << at;
    ASSERT_EQ(x.voxels.size(), y.voxels.size()) << at;
    EXPECT_EQ(0, std::memcmp(x.voxels.data(), y.voxels.data(), x.voxels.size() * sizeof(shearwarp::ListVoxel))) << at;
    ASSERT_EQ(x.entries.size(), y.entries.size()) << at;
    for (std::size_t n = 0; n < x.entries.size(); ++n) {
      const shearwarp::RenderListEntry &e = x.entries[n], &f = y.entries[n];
      EXPECT_TRUE(e.object == f.object && e.depth == f.depth && e.begin == f.begin && e.end == f.end && e.end_mark == f.end_mark)
          << at << ", entry " << n;
      ASSERT_EQ(e.runs.size(), f.runs.size()) << at << ", entry " << n;
      for (std::size_t r = 0; r < e.runs.size(); ++r)
        EXPECT_TRUE(e.runs[r].style == f.runs[r].style && e.runs[r].begin == f.runs[r].begin && e.runs[r].end == f.runs[r].end)
            << at << ", entry " << n << ", run " << r;
    }
  }
}

TEST(VoxelObjectsLists, PreClassifiedBuildEqualsTheGenericBuilder) {
  std::mt19937 rng(53);
  std::size_t runs_crossing_gaps = 0;
  for (int scene = 0; scene < 4; ++scene) {
    std::uniform_int_distribution<int> size(14, 31);
    VoxelObjects o = random_voxel_objects({size(rng), size(rng), size(rng)}, rng, 2 + scene % 3);
    if (scene == 1 && o.objects.size() > 1) o.objects[1].visible = false;
    VoxelObjectScene s = voxel_object_scene(o);
    const BoundScene bound = bind_scene(std::move(s.scene), std::move(s.volume), std::move(s.labels), "test", 1, std::move(s.colours));
    ASSERT_TRUE(shearwarp::VoxelLists::pre_classified_scene(bound));
    const shearwarp::VoxelLists generic(bound, 1);
    const shearwarp::VoxelLists one = shearwarp::VoxelLists::pre_classified(bound, 1);
    const shearwarp::VoxelLists two = shearwarp::VoxelLists::pre_classified(bound, 2);
    const std::string what = "scene " + std::to_string(scene);
    EXPECT_GT(generic.stored(), 50u) << what;
    expect_same_lists(generic, one, what + ", 1 thread");
    expect_same_lists(generic, two, what + ", 2 threads");
    // The scenes have runs that go on through voxels left out (opacity 0), which the runs count.
    const Grid& g = o.grid;
    for (int k = 0; k + 1 < g.dims[2]; ++k)
      for (int j = 0; j < g.dims[1]; ++j)
        for (int i = 0; i < g.dims[0]; ++i) {
          const std::size_t v = g.index(i, j, k), next = g.index(i, j, k + 1);
          runs_crossing_gaps += o.labels[v] != 0 && o.rgba[v][3] > 0 && o.labels[next] == o.labels[v] && o.rgba[next][3] == 0;
        }
    for (int view = 0; view < 2; ++view) {
      const Camera camera(test::random_view(rng, 40, view ? Projection::Perspective : Projection::Orthographic),
                          o.grid.bounding_radius(), 48, 48);
      const Image expected = shearwarp::ShearWarpRenderer(bound, generic).render(camera, 1);
      EXPECT_FALSE(same_pixels(expected, Image(48, 48))) << what;
      EXPECT_TRUE(same_pixels(expected, shearwarp::ShearWarpRenderer(bound, one).render(camera, 1))) << what << ", view " << view;
      EXPECT_TRUE(same_pixels(expected, shearwarp::ShearWarpRenderer(bound, two).render(camera, 2))) << what << ", view " << view;
    }
  }
  EXPECT_GT(runs_crossing_gaps, 0u);
}

TEST(VoxelObjectsLists, PreClassifiedBuildRefusesOtherScenes) {
  std::mt19937 rng(59);
  VoxelObjectScene s = voxel_object_scene(random_voxel_objects({10, 9, 8}, rng, 2));
  s.scene.styles[0].voxel_colours = false;  // a transfer-function DVR object
  const BoundScene bound = bind_scene(std::move(s.scene), std::move(s.volume), std::move(s.labels), "test", 1, std::move(s.colours));
  EXPECT_FALSE(shearwarp::VoxelLists::pre_classified_scene(bound));
  EXPECT_THROW(shearwarp::VoxelLists::pre_classified(bound, 1), std::invalid_argument);
}

// ---- determinism ------------------------------------------------------------------------------

TEST(VoxelObjectsDeterminism, ImagesDoNotDependOnTheThreadCount) {
  std::mt19937 rng(41);
  const VoxelObjects o = random_voxel_objects({36, 32, 30}, rng, 3);
  const shearwarp::VoxelObjectsShearWarp one(o, 1), two(o, 2);
  for (int view = 0; view < 2; ++view) {
    const Camera camera(test::random_view(rng, 40, view ? Projection::Perspective : Projection::Orthographic),
                        o.grid.bounding_radius(), 64, 64);
    const Image r1 = render_voxel_objects_reference(o, camera, 1);
    EXPECT_TRUE(same_pixels(r1, render_voxel_objects_reference(o, camera, 2))) << "reference, view " << view;
    const Image s1 = one.render(camera, 1);
    EXPECT_TRUE(same_pixels(s1, two.render(camera, 2))) << "shear-warp, view " << view;
    EXPECT_TRUE(same_pixels(s1, one.render(camera, 2))) << "shear-warp, view " << view;
    EXPECT_FALSE(same_pixels(r1, Image(64, 64)));  // something was drawn
  }
}

// ---- bad input --------------------------------------------------------------------------------

std::string validation_error(const VoxelObjects& o) {
  try {
    validate(o, "scene.json: render");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(VoxelObjectsValidate, ErrorsNameTheField) {
  const VoxelObjects good = make_objects({4, 3, 2}, [](int i, int, int) { return i < 2 ? 1 : 2; },
                                         [](int, int, int) { return Colour(0.5f, 0.5f, 0.5f, 0.5f); }, {1, 2});
  EXPECT_EQ(validation_error(good), "");
  auto expect_error = [&](const std::function<void(VoxelObjects&)>& spoil, const std::string& field, const std::string& what) {
    VoxelObjects o = good;
    spoil(o);
    const std::string message = validation_error(o);
    EXPECT_NE(message.find("scene.json: render: " + field), std::string::npos) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
    EXPECT_THROW(render_voxel_objects_reference(o, Camera(CameraSpec{}, 2.0, 4, 4), 1), InputError);
  };
  expect_error([](VoxelObjects& o) { o.labels.pop_back(); }, "labels", "expected one label per voxel (24), got 23");
  expect_error([](VoxelObjects& o) { o.rgba.push_back(Colour::Zero()); }, "rgba", "expected one colour per voxel (24), got 25");
  expect_error([](VoxelObjects& o) { o.labels[o.grid.index(3, 2, 1)] = 7; }, "labels[23] (voxel 3, 2, 1)",
               "label 7 has no object");
  expect_error([](VoxelObjects& o) { o.rgba[5][3] = 1.5f; }, "rgba[5] (voxel 1, 1, 0)", "expected an opacity in [0, 1], got 1.5");
  expect_error([](VoxelObjects& o) { o.rgba[6][1] = std::nanf(""); }, "rgba[6]", "expected a colour channel in [0, 1], got nan");
  expect_error([](VoxelObjects& o) { o.rgba[0][0] = -0.1f; }, "rgba[0] (voxel 0, 0, 0)", "colour channel");
  expect_error([](VoxelObjects& o) { o.objects[1].label = 1; }, "objects[1].label", "already drawn by objects[0]");
  expect_error([](VoxelObjects& o) { o.objects[0].label = 0; }, "objects[0].label", "expected a label > 0");
  expect_error([](VoxelObjects& o) { o.objects[1].opacity = std::nan(""); }, "objects[1].opacity", "expected a number in [0, 1]");
  expect_error([](VoxelObjects& o) { o.objects[0].mode = LocalMode::Mip; }, "objects[0].mode", "drawn in mode dvr");
  expect_error([](VoxelObjects& o) { o.grid.spacing.y() = 0; }, "grid.spacing", "expected a finite spacing > 0");
  expect_error([](VoxelObjects& o) { o.grid.dims[2] = 0; o.labels.clear(); o.rgba.clear(); }, "grid.dims",
               "expected every dimension in [1, 65535], got 0");
  EXPECT_THROW(shearwarp::VoxelObjectsShearWarp([&] { VoxelObjects o = good; o.rgba[2][3] = -1; return o; }(), 1), InputError);
}

// ---- measurement (run with --gtest_also_run_disabled_tests) ------------------------------------

// Both renderers on a 128³ random scene at 256², 3 views, one thread: times (the reference's
// ray casting apart from binding the scene), PSNR, and bytes per stored voxel.
TEST(VoxelObjectsMeasure, DISABLED_Random128At256) {
  std::mt19937 rng(43);
  const VoxelObjects o = random_voxel_objects({128, 128, 128}, rng, 4);
  using clock = std::chrono::steady_clock;
  auto seconds_since = [](clock::time_point t) { return std::chrono::duration<double>(clock::now() - t).count(); };
  auto t0 = clock::now();
  const shearwarp::VoxelObjectsShearWarp fast(o, 1);
  const double build = seconds_since(t0);
  t0 = clock::now();
  VoxelObjectScene s = voxel_object_scene(o);
  const TwoLevelRayCaster caster(std::move(s.scene), std::move(s.volume), std::move(s.labels), "voxel objects", 1,
                                 std::move(s.colours));
  const double bind = seconds_since(t0);
  std::printf("stored %zu voxels, %zu bytes (%.1f per stored voxel); lists built in %.3f s, reference bound in %.3f s\n",
              fast.stored(), fast.bytes(), double(fast.bytes()) / double(fast.stored()), build, bind);
  for (int view = 0; view < 3; ++view) {
    const Camera camera(test::random_view(rng, 25), o.grid.bounding_radius(), 256, 256);
    std::size_t samples = 0;
    t0 = clock::now();
    const Image reference = caster.render(camera, 1, &samples);
    const double t_ref = seconds_since(t0);
    std::map<std::string, double> counters;
    t0 = clock::now();
    const Image image = fast.render(camera, 1, &counters);
    const double t_sw = seconds_since(t0);
    const double db = test::psnr(reference, image);
    std::printf("view %d: reference %.3f s (%zu samples), shear-warp %.4f s (%.0f voxels processed), PSNR %.2f dB\n",
                view, t_ref, samples, t_sw, counters["voxels_processed"], db);
    EXPECT_TRUE(same_pixels(reference, render_voxel_objects_reference(o, camera, 2)));
    EXPECT_GT(db, kVoxelObjectsPsnrFloor);
  }
}

// The two list builds on a scene of the interaction loop's size (256 x 128 x 128, thesis §4.5;
// scenes/flowfc/render_flow_1m.json stores 3.1 M voxels): wall and process CPU time of each,
// 1 and 2 threads, and that they agree.
TEST(VoxelObjectsMeasure, DISABLED_ListBuilds256x128x128) {
  std::mt19937 rng(61);
  VoxelObjects o = make_objects(
      {256, 128, 128}, [](int i, int j, int k) { return std::uint16_t(1 + (i / 40 + j / 50 + k / 30) % 3); },
      [](int i, int j, int k) { return Colour(0.5f, 0.6f, 0.7f, (i * 7 + j * 3 + k) % 4 == 0 ? 0.0f : 0.05f); }, {1, 2, 3});
  VoxelObjectScene s = voxel_object_scene(o);
  const BoundScene bound = bind_scene(std::move(s.scene), std::move(s.volume), std::move(s.labels), "test", 2, std::move(s.colours));
  using clock = std::chrono::steady_clock;
  auto measure = [&](const char* what, int threads, const std::function<shearwarp::VoxelLists()>& build) {
    const auto t0 = clock::now();
    const std::clock_t c0 = std::clock();
    shearwarp::VoxelLists lists = build();
    std::printf("%s, %d thread(s): %.0f ms wall, %.0f ms CPU, %zu voxels stored\n", what, threads,
                std::chrono::duration<double, std::milli>(clock::now() - t0).count(),
                1000.0 * double(std::clock() - c0) / CLOCKS_PER_SEC, lists.stored());
    return lists;
  };
  for (int threads : {1, 2}) {
    const shearwarp::VoxelLists generic = measure("generic builder", threads, [&] { return shearwarp::VoxelLists(bound, threads); });
    const shearwarp::VoxelLists direct =
        measure("pre-classified build", threads, [&] { return shearwarp::VoxelLists::pre_classified(bound, threads); });
    expect_same_lists(generic, direct, std::to_string(threads) + " threads");
  }
}

}  // namespace
}  // namespace voxel_objects_test
}  // namespace fcv
