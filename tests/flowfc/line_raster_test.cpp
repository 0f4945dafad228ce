// Thick lines rasterized into voxels and illuminated lines (reference/flowfc/line_raster.h;
// thesis §4.4.3): the covered volume of straight tubes against pi r^2 L plus the caps' ball, the
// per-voxel coverage of a tube along an axis against the analytic circle-square overlap, the
// 4x4x4 sub-voxel rule against the exact one on random polylines, the nearest segment's tangent,
// DOI and line, determinism at 1 and 2 threads, clipping at the grid's border, bad widths, and
// the illuminated-lines terms of Zöckler, Stalling & Hege 1996 against their closed form.
#include "reference/flowfc/line_raster.h"

#include "core/error.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace fcv::flowfc {
namespace {
namespace line_raster_test {

constexpr double kPi = 3.14159265358979323846;

// Error bounds (fractions of a voxel's volume), derived in line_raster.h and measured here:
// the exact rule converges to the analytic overlap within kExactVoxelBound per voxel; the
// sub-voxel rule counts 64 samples, and a locally planar surface crossing the voxel makes it
// err by at most half a layer of 16 samples, 1/8 (a plane normal to an axis, halfway between
// two sample layers; tilted planes err less), so a voxel that the tube's surface crosses twice
// (a thin tube passing through) errs by at most 1/4.
constexpr double kExactVoxelBound = 2e-3;
constexpr double kSubvoxelPerCrossing = 1.0 / 8;

VoxelGrid cube_grid(std::array<int, 3> dims, double h, std::array<double, 3> origin = {0, 0, 0}) {
  VoxelGrid g;
  g.dims = dims;
  g.origin = origin;
  g.spacing = {h, h, h};
  return g;
}

Polyline straight_line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, int points) {
  Polyline l;
  for (int i = 0; i < points; ++i) {
    const Eigen::Vector3d p = a + (b - a) * (double(i) / (points - 1));
    l.points.push_back({p[0], p[1], p[2]});
  }
  return l;
}

double covered_volume(const LineVoxels& v, double h) {
  double sum = 0;
  for (float c : v.coverage) sum += c;
  return sum * h * h * h;
}

// The area of the disc of radius r around the origin inside the rectangle [x0, x1] x [y0, y1],
// in closed form: Q(x, y) is the area of the disc in [0, x] x [0, y] for x, y >= 0 (the
// rectangle's part under the circle: a box up to x* = sqrt(r^2 - y^2), then the integral of
// sqrt(r^2 - t^2), (t sqrt(r^2 - t^2) + r^2 asin(t / r)) / 2), extended oddly to negative x, y,
// and the rectangle is four corners by inclusion-exclusion.
double quadrant_area(double x, double y, double r) {
  const double sx = x < 0 ? -1 : 1, sy = y < 0 ? -1 : 1;
  x = std::min(std::abs(x), r), y = std::min(std::abs(y), r);
  if (x * x + y * y <= r * r) return sx * sy * x * y;
  auto under_circle = [r](double t) { return 0.5 * (t * std::sqrt(std::max(0.0, r * r - t * t)) + r * r * std::asin(t / r)); };
  const double x_star = std::sqrt(std::max(0.0, r * r - y * y));  // (r*r - y*y may round below 0 at y = r, e.g. fused into an FMA)
  return sx * sy * (y * x_star + under_circle(x) - under_circle(x_star));
}
double disc_rectangle_area(double x0, double x1, double y0, double y1, double r) {
  return quadrant_area(x1, y1, r) - quadrant_area(x0, y1, r) - quadrant_area(x1, y0, r) + quadrant_area(x0, y0, r);
}

// Smooth random walks inside [margin, n - margin]^3 voxels (h = 1), steps of `step` voxels.
std::vector<Polyline> random_walks(std::mt19937& rng, int lines, int points, double n, double step, double margin) {
  std::uniform_real_distribution<double> u(margin, n - margin), turn(-0.6, 0.6), d01(0, 1);
  std::vector<Polyline> out;
  for (int l = 0; l < lines; ++l) {
    Polyline line;
    Eigen::Vector3d p(u(rng), u(rng), u(rng)), dir = Eigen::Vector3d(turn(rng), turn(rng), turn(rng)).normalized();
    for (int i = 0; i < points; ++i) {
      line.points.push_back({p[0], p[1], p[2]});
      line.attributes["doi"].push_back(d01(rng));
      dir = (dir + Eigen::Vector3d(turn(rng), turn(rng), turn(rng))).normalized();
      Eigen::Vector3d next = p + step * dir;
      for (int a = 0; a < 3; ++a)
        if (next[a] < margin || next[a] > n - margin) dir[a] = -dir[a], next[a] = p[a] + step * dir[a];
      p = next;
    }
    out.push_back(std::move(line));
  }
  return out;
}

void expect_identical(const LineVoxels& a, const LineVoxels& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.voxel[i], b.voxel[i]);
    ASSERT_EQ(a.coverage[i], b.coverage[i]);
    ASSERT_EQ(a.tangent[i], b.tangent[i]);
    ASSERT_EQ(a.doi[i], b.doi[i]);
    ASSERT_EQ(a.line[i], b.line[i]);
  }
}


TEST(LineRaster, StraightTubesCoverPiR2LPlusTheCapsBall) {
  const double h = 0.5, r = 1.0 * h;  // width 2 voxels
  const VoxelGrid g = cube_grid({48, 48, 48}, h);
  struct Case {
    const char* name;
    Eigen::Vector3d a, b;
  };
  // Along x through voxel centres, along x off the centres, and along the main diagonal.
  const Case cases[] = {{"axis", Eigen::Vector3d(8, 24, 24) * h, Eigen::Vector3d(40, 24, 24) * h},
                        {"axis-offset", Eigen::Vector3d(8, 24.3, 23.8) * h, Eigen::Vector3d(40, 24.3, 23.8) * h},
                        {"diagonal", Eigen::Vector3d(8, 8, 8) * h, Eigen::Vector3d(40, 40, 40) * h}};
  for (const auto& c : cases) {
    const double expected = kPi * r * r * (c.b - c.a).norm() + 4.0 / 3.0 * kPi * r * r * r;
    const std::vector<Polyline> lines{straight_line(c.a, c.b, 2)};
    const double exact = covered_volume(rasterize_lines(lines, g, 2.0, CoverageRule::Exact, 1), h);
    const double fast = covered_volume(rasterize_lines(lines, g, 2.0, CoverageRule::Subvoxels4, 1), h);
    // Exact: well within the per-voxel bound summed over the ~12 partial voxels per voxel length.
    EXPECT_NEAR(exact / expected, 1.0, 1.5e-3) << c.name;  // measured 1e-4 .. 9.6e-4
    // Sub-voxels: the cross-section counts lattice points of spacing 1/4 voxel in a disc of
    // radius 4 of them (through the centres: 52 half-integer points against 16 pi = 50.3,
    // +3.4%); off the lattice and along the diagonal the errors average out.
    EXPECT_NEAR(fast / expected, 1.0, 0.05) << c.name;  // measured +3.5%, -0.5%, -2.2%
    // The same line as 33 collinear segments: the union per point counts the joints once.
    const std::vector<Polyline> pieces{straight_line(c.a, c.b, 33)};
    EXPECT_NEAR(covered_volume(rasterize_lines(pieces, g, 2.0, CoverageRule::Exact, 1), h), exact, 1e-6 * expected) << c.name;
    EXPECT_NEAR(covered_volume(rasterize_lines(pieces, g, 2.0, CoverageRule::Subvoxels4, 1), h), fast, 1e-3 * expected) << c.name;
  }
}

TEST(LineRaster, TubeAlongAnAxisMatchesTheCircleSquareOverlapPerVoxel) {
  const VoxelGrid g = cube_grid({40, 16, 16}, 1.0);
  for (double width : {2.0, 3.0, 1.3}) {
    for (const Eigen::Vector2d& axis : {Eigen::Vector2d(8, 8), Eigen::Vector2d(8.3, 7.6)}) {
      const std::vector<Polyline> lines{straight_line({4, axis[0], axis[1]}, {36, axis[0], axis[1]}, 2)};
      const double r = width / 2;
      for (auto rule : {CoverageRule::Exact, CoverageRule::Subvoxels4}) {
        const LineVoxels v = rasterize_lines(lines, g, width, rule, 1);
        // Every voxel of the slab x = 20 (far from the caps), covered or not.
        std::map<std::uint32_t, float> covered;
        for (std::size_t n = 0; n < v.size(); ++n) covered[v.voxel[n]] = v.coverage[n];
        double worst = 0;
        int partial = 0;
        for (int k = 0; k < 16; ++k)
          for (int j = 0; j < 16; ++j) {
            const double expected = disc_rectangle_area(j - 0.5 - axis[0], j + 0.5 - axis[0], k - 0.5 - axis[1], k + 0.5 - axis[1], r);
            const auto it = covered.find(std::uint32_t(g.index(20, j, k)));
            const double got = it == covered.end() ? 0.0 : it->second;
            worst = std::max(worst, std::abs(got - expected));
            partial += expected > 0 && expected < 1;
          }
        EXPECT_GE(partial, 4);
        EXPECT_LE(worst, rule == CoverageRule::Exact ? kExactVoxelBound : kSubvoxelPerCrossing)
            << "width " << width << " axis " << axis.transpose() << (rule == CoverageRule::Exact ? " exact" : " sub-voxels");
      }
    }
  }
}

TEST(LineRaster, SubvoxelRuleStaysWithinItsBoundOfTheExactOnRandomPolylines) {
  std::mt19937 rng(1806);
  const VoxelGrid g = cube_grid({32, 32, 32}, 1.0);
  double worst = 0, sum = 0;
  std::size_t voxels = 0;
  for (int trial = 0; trial < 3; ++trial) {
    const double width = std::uniform_real_distribution<double>(1.0, 3.0)(rng);
    const auto lines = random_walks(rng, 5, 30, 32, 0.7, 3);
    const LineVoxels exact = rasterize_lines(lines, g, width, CoverageRule::Exact, 2);
    const LineVoxels fast = rasterize_lines(lines, g, width, CoverageRule::Subvoxels4, 2);
    std::map<std::uint32_t, float> e, f;
    for (std::size_t n = 0; n < exact.size(); ++n) e[exact.voxel[n]] = exact.coverage[n];
    for (std::size_t n = 0; n < fast.size(); ++n) f[fast.voxel[n]] = fast.coverage[n];
    for (auto& [voxel, c] : e) {
      const double d = std::abs(c - (f.count(voxel) ? f[voxel] : 0.0f));
      worst = std::max(worst, d), sum += d, ++voxels;
    }
    for (auto& [voxel, c] : f)
      if (!e.count(voxel)) worst = std::max(worst, double(c)), sum += c, ++voxels;
  }
  ASSERT_GT(voxels, 1000u);
  // Two crossings of the surface (a thin tube through the voxel) plus the exact rule's error.
  EXPECT_LE(worst, 2 * kSubvoxelPerCrossing + kExactVoxelBound);
  EXPECT_LE(sum / double(voxels), 0.02);  // typically the errors of the 64 samples cancel
}

TEST(LineRaster, TangentDoiAndLineComeFromTheNearestSegment) {
  const VoxelGrid g = cube_grid({32, 32, 32}, 1.0);
  Polyline bend;  // along x, then along y, DOI 0 -> 0.5 -> 1
  bend.points = {{4, 10, 10}, {20, 10, 10}, {20, 26, 10}};
  bend.attributes["doi"] = {0.0, 0.5, 1.0};
  const Polyline far = straight_line({4, 10, 24}, {28, 10, 24}, 5);  // no "doi": full interest
  for (auto rule : {CoverageRule::Exact, CoverageRule::Subvoxels4}) {
    const LineVoxels v = rasterize_lines({bend, far}, g, 2.0, rule, 1);
    auto at = [&](int i, int j, int k) {
      const auto it = std::lower_bound(v.voxel.begin(), v.voxel.end(), std::uint32_t(g.index(i, j, k)));
      EXPECT_TRUE(it != v.voxel.end() && *it == g.index(i, j, k)) << i << " " << j << " " << k;
      return std::size_t(it - v.voxel.begin());
    };
    std::size_t n = at(12, 11, 10);  // beside the first leg, halfway: t = 1/2
    EXPECT_EQ(v.line[n], 0u);
    EXPECT_NEAR((v.tangent[n] - Eigen::Vector3f::UnitX()).norm(), 0, 1e-6);
    EXPECT_NEAR(v.doi[n], 0.25, 1e-6);
    n = at(21, 14, 10);  // beside the second leg, a quarter along it
    EXPECT_NEAR((v.tangent[n] - Eigen::Vector3f::UnitY()).norm(), 0, 1e-6);
    EXPECT_NEAR(v.doi[n], 0.625, 1e-6);
    n = at(10, 10, 23);
    EXPECT_EQ(v.line[n], 1u);
    EXPECT_EQ(v.doi[n], 1.0f);
    EXPECT_EQ(v.coverage[at(10, 10, 24)], 1.0f);  // on the axis: inside for both rules
    // Sorted, fractions in (0, 1], unit tangents.
    EXPECT_TRUE(std::is_sorted(v.voxel.begin(), v.voxel.end()));
    for (std::size_t m = 0; m < v.size(); ++m) {
      EXPECT_GT(v.coverage[m], 0.0f);
      EXPECT_LE(v.coverage[m], 1.0f);
      EXPECT_NEAR(v.tangent[m].norm(), 1.0f, 1e-6f);
    }
  }
  // A voxel centre equidistant from two lines goes to the lower line index.
  const Polyline below = straight_line({4, 16, 15}, {28, 16, 15}, 2), above = straight_line({4, 16, 17}, {28, 16, 17}, 2);
  for (auto order : {std::vector<Polyline>{below, above}, std::vector<Polyline>{above, below}}) {
    const LineVoxels v = rasterize_lines(order, g, 3.0, CoverageRule::Subvoxels4, 1);
    const auto it = std::lower_bound(v.voxel.begin(), v.voxel.end(), std::uint32_t(g.index(10, 16, 16)));
    ASSERT_TRUE(it != v.voxel.end() && *it == g.index(10, 16, 16));
    EXPECT_EQ(v.line[std::size_t(it - v.voxel.begin())], 0u);
  }
}

TEST(LineRaster, BitIdenticalForOneAndTwoThreads) {
  std::mt19937 rng(77);
  const VoxelGrid g = cube_grid({40, 40, 40}, 0.25, {-2, -3, 1});
  auto lines = random_walks(rng, 24, 60, 40, 0.6, 2);
  for (auto& l : lines)
    for (auto& p : l.points) p = {-2 + 0.25 * p[0], -3 + 0.25 * p[1], 1 + 0.25 * p[2]};
  // Sub-voxels: several blocks of segments (512) and of voxels (256); the exact rule, slower,
  // on a quarter of the lines: still several blocks of voxels.
  const LineVoxels fast = rasterize_lines(lines, g, 1.8, CoverageRule::Subvoxels4, 1);
  ASSERT_GT(fast.size(), 2000u);
  expect_identical(fast, rasterize_lines(lines, g, 1.8, CoverageRule::Subvoxels4, 2));
  lines.resize(6);
  const LineVoxels exact = rasterize_lines(lines, g, 1.8, CoverageRule::Exact, 1);
  ASSERT_GT(exact.size(), 1000u);
  expect_identical(exact, rasterize_lines(lines, g, 1.8, CoverageRule::Exact, 2));
}

TEST(LineRaster, LinesOutsideTheGridAreClipped) {
  const VoxelGrid inner = cube_grid({20, 20, 20}, 1.0);
  const VoxelGrid outer = cube_grid({40, 40, 40}, 1.0, {-10, -10, -10});
  // Crossing the border twice, and entirely outside.
  const std::vector<Polyline> lines{straight_line({-6, 5, 5}, {25, 12, 14}, 9), straight_line({-8, -8, 30}, {28, -7, 29}, 4)};
  for (auto rule : {CoverageRule::Exact, CoverageRule::Subvoxels4}) {
    const LineVoxels clipped = rasterize_lines(lines, inner, 2.5, rule, 1);
    const LineVoxels whole = rasterize_lines(lines, outer, 2.5, rule, 1);
    LineVoxels expected;
    for (std::size_t n = 0; n < whole.size(); ++n) {
      const int i = int(whole.voxel[n] % 40) - 10, j = int(whole.voxel[n] / 40 % 40) - 10, k = int(whole.voxel[n] / 1600) - 10;
      if (i < 0 || j < 0 || k < 0 || i >= 20 || j >= 20 || k >= 20) continue;
      expected.voxel.push_back(std::uint32_t(inner.index(i, j, k)));
      expected.coverage.push_back(whole.coverage[n]);
      expected.tangent.push_back(whole.tangent[n]);
      expected.doi.push_back(whole.doi[n]);
      expected.line.push_back(whole.line[n]);
    }
    ASSERT_GT(expected.size(), 100u);
    ASSERT_LT(expected.size(), whole.size());
    expect_identical(clipped, expected);
    EXPECT_TRUE(rasterize_lines({lines[1]}, inner, 2.5, rule, 1).voxel.empty());
    // A segment from far outside to far outside: clipped to the grid before it is walked, and
    // covering what a short one through the grid covers (up to the rounding of huge coordinates).
    const LineVoxels huge = rasterize_lines({straight_line({-1e9, 9.3, 10.6}, {1e9, 9.3, 10.6}, 2)}, inner, 2.5, rule, 1);
    const LineVoxels short_one = rasterize_lines({straight_line({-5, 9.3, 10.6}, {25, 9.3, 10.6}, 2)}, inner, 2.5, rule, 1);
    std::map<std::uint32_t, float> a, b;
    for (std::size_t n = 0; n < huge.size(); ++n) a[huge.voxel[n]] = huge.coverage[n];
    for (std::size_t n = 0; n < short_one.size(); ++n) b[short_one.voxel[n]] = short_one.coverage[n];
    ASSERT_GT(b.size(), 100u);
    for (auto& [voxel, c] : a) EXPECT_NEAR(c, b.count(voxel) ? b[voxel] : 0.0f, 1e-3) << voxel;
    for (auto& [voxel, c] : b) EXPECT_NEAR(c, a.count(voxel) ? a[voxel] : 0.0f, 1e-3) << voxel;
  }
}

TEST(LineRaster, BadWidthAndAttributesAreInputErrors) {
  const VoxelGrid g = cube_grid({8, 8, 8}, 1.0);
  const std::vector<Polyline> lines{straight_line({1, 1, 1}, {6, 6, 6}, 3)};
  for (double width : {0.0, -1.0, std::nan("")}) {
    try {
      rasterize_lines(lines, g, width, CoverageRule::Subvoxels4, 1);
      ADD_FAILURE() << "width " << width << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("width"), std::string::npos) << e.what();
    }
  }
  std::vector<Polyline> short_doi = lines;
  short_doi[0].attributes["doi"] = {1.0, 0.5};
  EXPECT_THROW(rasterize_lines(short_doi, g, 2.0, CoverageRule::Exact, 1), InputError);
  // No lines, a single point, repeated points: nothing (or only the segments between distinct points).
  EXPECT_TRUE(rasterize_lines({}, g, 2.0, CoverageRule::Exact, 1).voxel.empty());
  Polyline dot;
  dot.points = {{4, 4, 4}, {4, 4, 4}};
  EXPECT_TRUE(rasterize_lines({dot}, g, 2.0, CoverageRule::Subvoxels4, 1).voxel.empty());
}

TEST(IlluminatedLines, LightAlongTheTangentGivesOnlyAmbient) {
  const PhongMaterial m;
  const Eigen::Vector3d colour(0.2, 0.6, 0.9), t = Eigen::Vector3d(1, 2, -2).normalized();
  const Eigen::Vector3d across = t.unitOrthogonal();
  // The reflections of L = T about the normal plane all point along -T: no highlight towards any
  // eye with V.T >= 0, and none diffuse at all.
  for (const Eigen::Vector3d& view : {across, t, Eigen::Vector3d((across + t).normalized())}) {
    EXPECT_LT((illuminated_line_colour(colour, t, t, view, m) - colour * m.ambient).norm(), 1e-12);
    EXPECT_LT((illuminated_line_colour(colour, -t, t, view, m) - colour * m.ambient).norm(), 1e-12);
  }
}

TEST(IlluminatedLines, LightAndViewAcrossTheTangentGiveThePhongMaximum) {
  const PhongMaterial m;
  const Eigen::Vector3d colour(0.7, 0.3, 0.1), t = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d maximum = colour * (m.ambient + m.diffuse) + Eigen::Vector3d::Constant(m.specular);
  // Any two directions in the normal plane: the bisecting normal reflects L into V.
  for (double angle : {0.0, 0.7, 2.0, 3.1}) {
    const Eigen::Vector3d light = Eigen::Vector3d::UnitX(), view(std::cos(angle), std::sin(angle), 0);
    EXPECT_LT((illuminated_line_colour(colour, t, light, view, m) - maximum).norm(), 1e-12) << angle;
  }
}

TEST(IlluminatedLines, MatchesTheClosedFormAndTheBestNormalOfThePlane) {
  const PhongMaterial m{0.1, 0.6, 0.5, 8};
  const Eigen::Vector3d colour(0.5, 0.8, 0.3), t = Eigen::Vector3d::UnitX();
  for (double a : {0.3, 1.1, 1.9, 2.8})
    for (double b : {0.2, 0.9, 1.6, 2.5}) {
      // T = x, L = (cos a, sin a, 0), V = (cos b, 0, sin b): L.T = cos a, V.T = cos b, so by hand
      // L.N = sin a and V.R = sin a sin b - cos a cos b = -cos(a + b).
      const Eigen::Vector3d light(std::cos(a), std::sin(a), 0), view(std::cos(b), 0, std::sin(b));
      const Eigen::Vector3d by_hand =
          colour * (m.ambient + m.diffuse * std::sin(a)) + Eigen::Vector3d::Constant(m.specular * std::pow(std::max(0.0, -std::cos(a + b)), m.shininess));
      EXPECT_LT((illuminated_line_colour(colour, t, light, view, m) - by_hand).norm(), 1e-12) << a << " " << b;
      // The same terms as the best of the normals N = (0, cos p, sin p): max L.N and max V.R,
      // R = 2 (L.N) N - L, over a fine sweep of p.
      double best_diffuse = 0, best_reflection = -1;
      for (int s = 0; s < 20000; ++s) {
        const double p = 2 * kPi * s / 20000;
        const Eigen::Vector3d n(0, std::cos(p), std::sin(p));
        best_diffuse = std::max(best_diffuse, light.dot(n));
        best_reflection = std::max(best_reflection, view.dot(2 * light.dot(n) * n - light));
      }
      EXPECT_NEAR(best_diffuse, std::sin(a), 1e-6);
      EXPECT_NEAR(best_reflection, -std::cos(a + b), 1e-6);
    }
}

}  // namespace line_raster_test
}  // namespace
}  // namespace fcv::flowfc
