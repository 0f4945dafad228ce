// Local modes of the two-level reference against analytic answers (issue: "Correctness tests").
#include "core/sampling.h"
#include "reference/twolevel/distance_field.h"
#include "tests/twolevel/twolevel_test_util.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fcv {
namespace {

using nlohmann::json;
using test::make_caster;
using test::make_labels;
using test::make_volume;
using test::ray_through;

constexpr double kPi = 3.14159265358979323846;

// Exact length of the part of `ray` inside each labelled voxel cell [c - 1/2, c + 1/2]^3 (the
// region nearest-label lookup assigns to the voxel), weighted by a linear density at the
// cell chord's midpoint: the exact integral of that density over the object.
double exact_integral_over_cells(const LabelVolume& labels, std::uint16_t label, const Ray& world_ray,
                                 const std::function<double(const Eigen::Vector3d&)>& density) {
  const Grid& g = labels.grid;
  const Eigen::Vector3d o = g.centred_to_index(world_ray.origin), d = world_ray.dir.cwiseQuotient(g.spacing);
  double sum = 0;
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i) {
        if (labels.at(i, j, k) != label) continue;
        const Eigen::Vector3d c(i, j, k);
        double t0, t1;
        if (!intersect_box(o, d, c.array() - 0.5, c.array() + 0.5, t0, t1)) continue;
        t0 = std::max(t0, 0.0);
        if (t1 <= t0) continue;
        sum += (t1 - t0) * density(world_ray.origin + 0.5 * (t0 + t1) * world_ray.dir);
      }
  return sum;
}

// X-ray of a sphere of labels over a density that is linear in space (trilinear interpolation
// and the trapezoidal rule are exact for it): each pixel is the chord integral; for constant
// density, chord length x density.
void check_xray_sphere(Projection projection, double slope) {
  const double radius = 14;
  auto density = [slope](const Eigen::Vector3d& p) { return 2.0 + slope * (p.x() + 0.5 * p.y() - 0.25 * p.z()); };
  auto volume = make_volume({41, 41, 41}, density);
  LabelVolume labels = make_labels(volume->grid, [&](const Eigen::Vector3d& p) { return std::uint16_t(p.norm() <= radius ? 1 : 0); });
  const LabelVolume labels_copy = labels;
  const auto caster = make_caster({{"objects", json::array({{{"label", 1}, {"mode", "xray"}, {"xray_scale", 1e-3}}})}},
                                  volume, std::move(labels));
  CameraSpec spec;
  spec.azimuth_deg = 27;
  spec.elevation_deg = 14;
  spec.projection = projection;
  spec.zoom = 1.6;
  const Camera camera(spec, volume->grid.bounding_radius(), 24, 20);
  int checked = 0;
  for (int y = 0; y < camera.height(); ++y)
    for (int x = 0; x < camera.width(); ++x) {
      const Ray ray = camera.ray(x + 0.5, y + 0.5);
      const double expected = exact_integral_over_cells(labels_copy, 1, ray, density);
      const RayResult r = caster.cast(ray);
      if (expected == 0) {
        EXPECT_TRUE(r.representatives.empty());
        continue;
      }
      // A grazing ray may leave and re-enter the voxelised sphere: one representative per crossing.
      ASSERT_GE(r.representatives.size(), 1u) << x << "," << y;
      double integral = 0;
      for (const auto& rep : r.representatives) integral += rep.value;
      EXPECT_NEAR(integral, expected, 1e-3 * expected) << x << "," << y;
      if (r.representatives.size() == 1) {
        EXPECT_NEAR(r.pixel[3], 1e-3 * expected, 1e-6 * expected) << "pixel = xray_scale * integral";
      }
      ++checked;
    }
  EXPECT_GT(checked, 100);
}

TEST(TwoLevelXray, ConstantDensitySphereOrthographic) { check_xray_sphere(Projection::Orthographic, 0.0); }
TEST(TwoLevelXray, ConstantDensitySpherePerspective) { check_xray_sphere(Projection::Perspective, 0.0); }
TEST(TwoLevelXray, LinearDensitySphereOrthographic) { check_xray_sphere(Projection::Orthographic, 0.04); }
TEST(TwoLevelXray, LinearDensitySpherePerspective) { check_xray_sphere(Projection::Perspective, 0.04); }

// MIP of a Gaussian blob centred on a voxel: along axis-aligned rays through voxel rows the
// trilinear interpolant is the linear interpolant of the exact voxel values, whose maximum is
// the Gaussian at the ray's point nearest the centre; oblique rays through the centre pass its
// voxel, where the interpolant equals the peak.
TEST(TwoLevelMip, GaussianBlobPeakAlongAxisAlignedAndObliqueRays) {
  const double sigma = 6;
  auto gauss = [sigma](const Eigen::Vector3d& p) { return std::exp(-p.squaredNorm() / (2 * sigma * sigma)); };
  auto volume = make_volume({41, 41, 41}, gauss);
  const auto caster = make_caster({{"objects", json::array({{{"label", 1}, {"mode", "mip"}}})}}, volume,
                                  test::uniform_labels(volume->grid));
  for (int dy : {0, 2, 5})
    for (int dz : {0, 3, 7}) {
      const Ray ray = ray_through({-30, double(dy), double(dz)}, {1, 0, 0});
      const RayResult r = caster.cast(ray);
      ASSERT_EQ(r.representatives.size(), 1u);
      EXPECT_NEAR(r.representatives[0].value, gauss(Eigen::Vector3d(0, dy, dz)), 1e-4) << dy << "," << dz;
      const Ray along_z = ray_through({double(dy), double(dz), 40}, {0, 0, -1});
      EXPECT_NEAR(caster.cast(along_z).representatives.at(0).value, gauss(Eigen::Vector3d(dy, dz, 0)), 1e-4);
    }
  for (const Eigen::Vector3d& dir : {Eigen::Vector3d(1, 1, 0), Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(-0.3, 0.9, 0.4),
                                    Eigen::Vector3d(0.2, -0.1, 1)}) {
    const Ray ray = ray_through(-40 * dir.normalized(), dir);
    const RayResult r = caster.cast(ray);
    ASSERT_EQ(r.representatives.size(), 1u);
    EXPECT_NEAR(r.representatives[0].value, 1.0, 1e-4) << dir.transpose();
    EXPECT_NEAR(r.representatives[0].t_hit, 40.0, 0.05) << "maximum at the centre";
  }
}

// Surface of a sphere given as the field R - |x|: hit points on the analytic sphere, shading
// normals along the analytic normal.
void check_surface_sphere(Projection projection) {
  const double radius = 36;
  auto volume = make_volume({81, 81, 81}, [radius](const Eigen::Vector3d& p) { return radius - p.norm(); });
  const auto caster = make_caster({{"objects", json::array({{{"label", 1}, {"mode", "surface"}, {"iso", 0.0}}})}},
                                  volume, test::uniform_labels(volume->grid));
  CameraSpec spec;
  spec.azimuth_deg = 33;
  spec.elevation_deg = -21;
  spec.projection = projection;
  const Camera camera(spec, volume->grid.bounding_radius(), 31, 29);
  double worst_distance = 0, worst_angle = 0;
  int hits = 0;
  for (int y = 0; y < camera.height(); ++y)
    for (int x = 0; x < camera.width(); ++x) {
      const Ray ray = camera.ray(x + 0.5, y + 0.5);
      const double impact = (ray.origin - ray.origin.dot(ray.dir) * ray.dir).norm();
      if (impact > 0.97 * radius) continue;
      const RayResult r = caster.cast(ray);
      ASSERT_EQ(r.representatives.size(), 1u);
      const Representative& rep = r.representatives[0];
      ASSERT_FALSE(std::isnan(rep.t_hit));
      const Eigen::Vector3d hit = ray.origin + rep.t_hit * ray.dir;
      worst_distance = std::max(worst_distance, std::abs(hit.norm() - radius));
      const double cosine = std::min(1.0, std::abs(rep.normal.dot(hit.normalized())));
      worst_angle = std::max(worst_angle, std::acos(cosine) * 180 / kPi);
      ++hits;
    }
  EXPECT_GT(hits, 150);
  EXPECT_LT(worst_distance, 0.01) << "voxels";
  EXPECT_LT(worst_angle, 1.0) << "degrees";
}

TEST(TwoLevelSurface, SphereHitPointsAndNormalsOrthographic) { check_surface_sphere(Projection::Orthographic); }
TEST(TwoLevelSurface, SphereHitPointsAndNormalsPerspective) { check_surface_sphere(Projection::Perspective); }

// DVR of a homogeneous slab with constant opacity alpha per voxel (exact in float): transmittance
// exp(-kappa * length), kappa = -ln(1 - alpha), for any step.
TEST(TwoLevelDvr, HomogeneousSlabTransmittanceForSeveralSteps) {
  const double alpha = 0.0625, kappa = -std::log(1 - alpha);
  for (const Eigen::Vector3d& spacing : {Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(1, 1, 2)}) {
    auto volume = make_volume({24, 24, 32}, [](const Eigen::Vector3d&) { return 1.0; }, spacing);
    const Grid grid = volume->grid;
    // Slab: voxel layers k = 10..20, i.e. index z in [9.5, 20.5]: 11 layers thick.
    LabelVolume labels = make_labels(grid, [&](const Eigen::Vector3d& p) {
      const double k = grid.centred_to_index(p).z();
      return std::uint16_t(k >= 10 - 1e-9 && k <= 20 + 1e-9 ? 1 : 0);
    });
    for (double step : {0.25, 0.3, 0.5, 1.0, 1.7}) {
      const json tf = {{"points", {{0, 1, 1, 1, alpha}, {2, 1, 1, 1, alpha}}}};
      const auto caster = make_caster({{"step", step}, {"objects", json::array({{{"label", 1}, {"mode", "dvr"}, {"tf", tf}}})}},
                                      volume, labels);
      for (const Eigen::Vector3d& dir : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.3, -0.2, 1)}) {
        const Eigen::Vector3d unit = dir.normalized();
        const Ray ray = ray_through(Eigen::Vector3d(0.4, -0.3, 0) - 60 * unit, unit);
        const double length = 11 * spacing.z() / unit.z();  // world units; one voxel = smallest spacing = 1
        const RayResult r = caster.cast(ray);
        ASSERT_EQ(r.representatives.size(), 1u);
        EXPECT_NEAR(1 - r.representatives[0].value, std::exp(-kappa * length), 1e-9)
            << "step " << step << " spacing " << spacing.transpose() << " dir " << dir.transpose();
        EXPECT_NEAR(r.representatives[0].t_exit - r.representatives[0].t_enter, length, 1e-9);
      }
    }
  }
}

// LMIP (data values): the first local maximum above the threshold, not the global one.
TEST(TwoLevelLmip, FirstLocalMaximumAboveThreshold) {
  auto bumps = [](const Eigen::Vector3d& p) {
    return 0.6 * std::exp(-std::pow(p.x() + 8, 2) / 8) + 1.0 * std::exp(-std::pow(p.x() - 8, 2) / 8);
  };
  auto volume = make_volume({41, 9, 9}, bumps);
  const Ray ray = ray_through({-30, 0, 0}, {1, 0, 0});
  const auto lmip = make_caster({{"objects", json::array({{{"label", 1}, {"mode", "lmip"}, {"lmip_threshold", 0.4}}})}},
                                volume, test::uniform_labels(volume->grid));
  const auto mip = make_caster({{"objects", json::array({{{"label", 1}, {"mode", "mip"}}})}}, volume,
                               test::uniform_labels(volume->grid));
  const Representative first = lmip.cast(ray).representatives.at(0), global = mip.cast(ray).representatives.at(0);
  EXPECT_NEAR(first.value, bumps(Eigen::Vector3d(-8, 0, 0)), 1e-4);
  EXPECT_NEAR(ray.origin.x() + first.t_hit, -8, 0.05);
  EXPECT_NEAR(global.value, bumps(Eigen::Vector3d(8, 0, 0)), 1e-4);
  // Threshold above the first bump: LMIP finds the second.
  const auto high = make_caster({{"objects", json::array({{{"label", 1}, {"mode", "lmip"}, {"lmip_threshold", 0.8}}})}},
                                volume, test::uniform_labels(volume->grid));
  EXPECT_NEAR(high.cast(ray).representatives.at(0).value, global.value, 1e-12);
}

}  // namespace
}  // namespace fcv


namespace fcv {
namespace {

// The distance field of the distance modulation equals the brute-force distance to the
// nearest voxel of the object, anisotropic spacing included.
TEST(TwoLevelModulation, DistanceFieldMatchesBruteForce) {
  Grid grid;
  grid.dims = {13, 9, 7};
  grid.spacing = {1.0, 1.5, 2.5};
  LabelVolume labels = test::make_labels(grid, [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d i = grid.centred_to_index(p);
    const bool a = std::lround(i.x()) == 3 && std::lround(i.y()) == 2 && std::lround(i.z()) == 1;
    const bool b = std::lround(i.x()) == 10 && std::lround(i.y()) >= 5 && std::lround(i.z()) == 5;
    return std::uint16_t(a || b ? 4 : 1);
  });
  const Volume d = distance_to_label(labels, 4, 2);
  for (int k = 0; k < 7; ++k)
    for (int j = 0; j < 9; ++j)
      for (int i = 0; i < 13; ++i) {
        double best = INFINITY;
        for (int kk = 0; kk < 7; ++kk)
          for (int jj = 0; jj < 9; ++jj)
            for (int ii = 0; ii < 13; ++ii)
              if (labels.at(ii, jj, kk) == 4)
                best = std::min(best, Eigen::Vector3d(i - ii, j - jj, k - kk).cwiseProduct(grid.spacing).norm());
        ASSERT_NEAR(d.at(i, j, k), best, 1e-5) << i << "," << j << "," << k;
      }
}

// A MIP object's representative opacity is multiplied by the modulation factor at its
// maximum: a ramp of the distance to another object, opaque near it.
TEST(TwoLevelModulation, DistanceModulatesMipOpacity) {
  auto volume = make_volume({41, 9, 9}, [](const Eigen::Vector3d& p) { return 1.0 - 0.001 * std::abs(p.x()); });
  LabelVolume labels = make_labels(volume->grid, [](const Eigen::Vector3d& p) { return std::uint16_t(p.x() > 15 ? 2 : 1); });
  const json tf = {{"points", {{0, 1, 1, 1, 1}, {1, 1, 1, 1, 1}}}};
  const auto caster = make_caster(
      {{"objects", json::array({{{"label", 1}, {"mode", "mip"}, {"tf", tf},
                                 {"modulate", {{"by", "distance"}, {"to", 2}, {"range", {0, 40}}}}}})}},
      volume, std::move(labels));
  // The maximum lies at x = 0 (a voxel centre); the nearest voxel centre of label 2 is at x = 16.
  const Ray ray = ray_through({-30, 0.1, 0.2}, {1, 0, 0});
  const Representative r = caster.cast(ray).representatives.at(0);
  EXPECT_NEAR(ray.origin.x() + r.t_hit, 0.0, 1e-3);
  EXPECT_NEAR(r.rgba[3], 1 - 16.0 / 40, 1e-3);
}

}  // namespace
}  // namespace fcv
