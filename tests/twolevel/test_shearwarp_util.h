// Random scenes and side-by-side rendering with the reference, for the shear-warp tests of
// tests/twolevel and tests/contour.
#pragma once
#include "accelerated/twolevel/shear_warp.h"
#include "core/metrics.h"
#include "tests/twolevel/twolevel_test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace fcv::test {

// A scene bound twice: to the reference ray caster and to the shear-warp lists.
struct ShearWarpPair {
  std::unique_ptr<TwoLevelRayCaster> reference;
  std::unique_ptr<BoundScene> bound;
  std::unique_ptr<shearwarp::VoxelLists> lists;

  ShearWarpPair(const nlohmann::json& fields, std::shared_ptr<const Volume> volume, const LabelVolume& labels,
                LocalMode default_mode = LocalMode::Dvr, int threads = 0,
                int gradient_bits = shearwarp::kDefaultGradientBits) {
    const Scene scene = inline_scene(fields, default_mode == LocalMode::Contour ? "contour" : "twolevel");
    reference = std::make_unique<TwoLevelRayCaster>(parse_twolevel_scene(scene, default_mode), volume, labels,
                                                    scene.file.string(), threads);
    bound = std::make_unique<BoundScene>(
        bind_scene(parse_twolevel_scene(scene, default_mode), volume, labels, scene.file.string(), threads));
    lists = std::make_unique<shearwarp::VoxelLists>(*bound, threads, gradient_bits);
  }
  Image shear_warp(const Camera& camera, int threads = 0, shearwarp::ShearWarpOptions options = {},
                   std::map<std::string, double>* counters = nullptr) const {
    shearwarp::ShearWarpRenderer renderer(*bound, *lists, options);
    return renderer.render(camera, threads, counters);
  }
};

// A smooth random field on dims: a sum of Gaussian blobs, values about in [0, 1].
inline std::shared_ptr<Volume> random_field(std::array<int, 3> dims, std::mt19937& rng, int blobs = 6) {
  std::uniform_real_distribution<double> u(-1, 1), w(0.3, 1.0);
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector2d>> b;
  const double r = 0.5 * std::min({dims[0], dims[1], dims[2]});
  for (int n = 0; n < blobs; ++n)
    b.push_back({Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.6 * r, Eigen::Vector2d(w(rng), (0.2 + 0.3 * w(rng)) * r)});
  return make_volume(dims, [b](const Eigen::Vector3d& p) {
    double v = 0;
    for (const auto& [c, aw] : b) v += aw[0] * std::exp(-(p - c).squaredNorm() / (2 * aw[1] * aw[1]));
    return v;
  });
}

// Up to `objects` random balls and boxes as labels 1.. (later ones over earlier ones).
inline LabelVolume random_labels(const Grid& grid, std::mt19937& rng, int objects) {
  std::uniform_real_distribution<double> u(-1, 1), s(0.25, 0.55);
  const double r = 0.5 * std::min({grid.dims[0], grid.dims[1], grid.dims[2]});
  struct Shape { Eigen::Vector3d c; double size; bool ball; };
  std::vector<Shape> shapes;
  for (int n = 0; n < objects; ++n)
    shapes.push_back({Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.4 * r, s(rng) * r, n % 2 == 0});
  return make_labels(grid, [shapes](const Eigen::Vector3d& p) {
    std::uint16_t label = 0;
    for (std::size_t n = 0; n < shapes.size(); ++n) {
      const auto& sh = shapes[n];
      const bool inside = sh.ball ? (p - sh.c).norm() <= sh.size : ((p - sh.c).cwiseAbs().maxCoeff() <= 0.8 * sh.size);
      if (inside) label = std::uint16_t(n + 1);
    }
    return label;
  });
}

// A view away from the 45-degree diagonals: within `max_off` degrees of a principal axis.
inline CameraSpec random_view(std::mt19937& rng, double max_off = 25, Projection projection = Projection::Orthographic) {
  std::uniform_real_distribution<double> off(-max_off, max_off);
  std::uniform_int_distribution<int> quadrant(0, 3), top(0, 3);
  CameraSpec spec;
  if (top(rng) == 0) {
    spec.elevation_deg = (quadrant(rng) % 2 ? 1 : -1) * (90 - std::abs(off(rng)));
    spec.azimuth_deg = off(rng);
  } else {
    spec.azimuth_deg = 90 * quadrant(rng) + off(rng);
    spec.elevation_deg = off(rng);
  }
  spec.projection = projection;
  return spec;
}

inline double psnr(const Image& a, const Image& b) { return compare_images(a, b).psnr_db; }

// Negative controls of an image bound (issue 11, "Tests with no negative control"): images of
// the reference that are wrong in ways a reader sees at once. A bound that one of them passes
// does not tell a correct image from a broken one.
//   blank: nothing drawn;
//   shifted: the reference moved `shift` pixels to the right (transparent columns on the left),
//     as a projection off by that much would draw it;
//   recoloured: every object in the complementary colour (premultiplied: alpha - c) with the
//     right shape and opacity.
struct NegativeControl {
  std::string name;
  Image image;
};
inline Image shifted(const Image& reference, int shift) {
  Image out(reference.width, reference.height);
  for (int y = 0; y < reference.height; ++y)
    for (int x = 0; x + shift < reference.width; ++x) out.set(x + shift, y, reference.rgba(x, y));
  return out;
}
inline std::vector<NegativeControl> negative_controls(const Image& reference, int shift) {
  Image recoloured = reference;
  for (int y = 0; y < reference.height; ++y)
    for (int x = 0; x < reference.width; ++x) {
      const Eigen::Vector4f c = reference.rgba(x, y);
      recoloured.set(x, y, {c[3] - c[0], c[3] - c[1], c[3] - c[2], c[3]});
    }
  return {{"blank", Image(reference.width, reference.height)},
          {"shifted " + std::to_string(shift) + " pixel(s)", shifted(reference, shift)},
          {"recoloured", std::move(recoloured)}};
}

// A fast variant's image against the reference's (PSNR, dB), with negative controls: it must
// score above the bound, the larger of `floor` and the PSNR of the reference moved `shift`
// pixels, and the blank and recoloured controls must not reach the bound.
// Why a shift bounds the error of a correct image: shear-warp (and VolPack) project every
// voxel onto its nearest base-plane pixel, which moves it by at most half a voxel (about 0.4
// pixel in the 96² shear-warp tests: 96 pixels across a bounding sphere of ~76 voxels; 0.6 in
// the 128² VolPack test of a 64³ volume), and warp bilinearly: a correct image is nearer the
// reference than the reference moved by a whole pixel; an image off by a pixel is not.
inline void expect_psnr_above_controls(const Image& reference, const Image& image, double floor,
                                       const std::string& what, int shift = 1) {
  const double moved = psnr(reference, shifted(reference, shift));
  const double bound = std::max(floor, moved);
  EXPECT_GT(psnr(reference, image), bound)
      << what << ": bound " << bound << " dB (floor " << floor << ", reference moved " << shift << " pixel(s) " << moved << ")";
  for (const auto& control : negative_controls(reference, shift))
    EXPECT_LE(psnr(reference, control.image), bound) << what << ": the negative control \"" << control.name
                                                      << "\" reaches the bound";
}

}  // namespace fcv::test
