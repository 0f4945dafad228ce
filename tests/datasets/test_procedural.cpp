// Procedural data sets (datasets/procedural.h, datasets/phantoms.h): the analytic answers are
// right, the voxelized volumes agree with them, and parameters are parsed strictly.
#include "core/error.h"
#include "tests/common/input_error.h"
#include "core/gradient.h"
#include "core/sampling.h"
#include "datasets/phantoms.h"
#include "datasets/procedural.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>

using namespace fcv;
using ::testing::HasSubstr;

namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d voxel_centre(const Grid& g, int i, int j, int k) { return g.index_to_centred(Eigen::Vector3d(i, j, k)); }

}  // namespace

// ---- registry entries

TEST(ProceduralEntries, EveryGeneratorIsListedWithDefaults) {
  const auto entries = procedural_entries();
  std::set<std::string> names;
  for (const auto& e : entries) {
    names.insert(e.name);
    EXPECT_EQ(e.format, "procedural");
    EXPECT_TRUE(e.file.empty());
    EXPECT_FALSE(e.description.empty());
    EXPECT_FALSE(e.parameters.empty()) << e.name;
    EXPECT_TRUE(is_procedural(e.name));
    EXPECT_TRUE(is_procedural(e.name + ":size=8"));
  }
  for (const char* n : {"phantom-spheres", "phantom-labels", "gaussian-blob", "ramp", "marschner-lobb", "basins",
                        "basins-labels"})
    EXPECT_TRUE(names.count(n)) << n;
  EXPECT_FALSE(is_procedural("neghip"));
  EXPECT_FALSE(is_procedural("phantom"));
}

TEST(ProceduralEntries, KindMatchesGeneratedData) {
  for (const auto& e : procedural_entries()) {
    // small instances: volumes by their side, the table by its rows, the flow mesh by its cells, the plant as it is
    const std::string kind = e.kind;
    const ProceduralParams small = kind == "table" ? ProceduralParams{{"rows", "8"}}
                                   : e.name == "flow" ? ProceduralParams{{"cells", "100"}}
                                   : kind == "mesh"   ? ProceduralParams{}
                                                      : ProceduralParams{{"size", "8"}};
    const Dataset d = make_procedural(e.name, small, "test");
    EXPECT_EQ(std::string(d.kind()), e.kind) << e.name;
    EXPECT_EQ(d.format, "procedural");
  }
}

TEST(ProceduralEntries, CanonicalNameListsEveryParameter) {
  const Dataset d = make_procedural("gaussian-blob", {{"sigma", "4"}, {"size", "16"}}, "");
  EXPECT_EQ(d.name, "gaussian-blob:size=16,sigma=4,amplitude=1,cx=0,cy=0,cz=0");
  EXPECT_EQ(d.source, "size=16,sigma=4,amplitude=1,cx=0,cy=0,cz=0");
  // Regenerating from the canonical name gives the same data.
  const Dataset again = make_procedural(d.name, {}, "");
  EXPECT_EQ(again.name, d.name);
  EXPECT_EQ(again.volume()->values, d.volume()->values);
}

// ---- strict parameters

TEST(ProceduralParams, OutOfRangeSizeNamesDataSetAndKey) {
  EXPECT_EQ(input_error([] { make_procedural("gaussian-blob", {{"size", "0"}}, ""); }),
            "gaussian-blob: size: expected an integer in [2, 1024], got 0");
  EXPECT_THAT(input_error([] { make_procedural("ramp", {{"size", "5000"}}, ""); }), HasSubstr("ramp: size"));
  // The registry passes the reference itself as `where`: it is not repeated.
  EXPECT_EQ(input_error([] { make_procedural("gaussian-blob", {{"size", "0"}}, "gaussian-blob:size=0"); }),
            "gaussian-blob: size: expected an integer in [2, 1024], got 0");
}

TEST(ProceduralParams, NonNumericValues) {
  EXPECT_THAT(input_error([] { make_procedural("gaussian-blob", {{"size", "abc"}}, ""); }),
              HasSubstr("gaussian-blob: size: expected an integer"));
  EXPECT_THAT(input_error([] { make_procedural("gaussian-blob", {{"size", "16.5"}}, ""); }), HasSubstr("size"));
  EXPECT_THAT(input_error([] { make_procedural("gaussian-blob", {{"size", ""}}, ""); }), HasSubstr("size"));
  EXPECT_THAT(input_error([] { make_procedural("gaussian-blob", {{"sigma", "2x"}}, ""); }),
              HasSubstr("gaussian-blob: sigma: expected a number"));
  EXPECT_THAT(input_error([] { make_procedural("gaussian-blob", {{"sigma", "nan"}}, ""); }), HasSubstr("sigma"));
  EXPECT_THAT(input_error([] { make_procedural("gaussian-blob", {{"sigma", "inf"}}, ""); }), HasSubstr("sigma"));
  EXPECT_THAT(input_error([] { make_procedural("gaussian-blob", {{"sigma", "0"}}, ""); }), HasSubstr("sigma"));
  EXPECT_THAT(input_error([] { make_procedural("marschner-lobb", {{"alpha", "-1"}}, ""); }),
              HasSubstr("marschner-lobb: alpha"));
  EXPECT_THAT(input_error([] { make_procedural("basins", {{"damping", "1.5"}}, ""); }), HasSubstr("basins: damping"));
  EXPECT_THAT(input_error([] { make_procedural("phantom-spheres", {{"preset", "four"}}, ""); }),
              HasSubstr("phantom-spheres: preset: expected one of three|nested|thin"));
}

TEST(ProceduralParams, UnknownKeyIsNamed) {
  const std::string msg = input_error([] { make_procedural("ramp", {{"slope", "1"}}, "scene.json: dataset"); });
  EXPECT_THAT(msg, HasSubstr("scene.json: dataset: ramp"));
  EXPECT_THAT(msg, HasSubstr("'slope'"));
  EXPECT_THAT(input_error([] { make_procedural("phantom-labels", {{"sigma", "1"}}, ""); }), HasSubstr("'sigma'"));
}

TEST(ProceduralParams, UnknownGeneratorAndInlineParameters) {
  EXPECT_THAT(input_error([] { make_procedural("no-such-thing", {}, "x.json"); }), HasSubstr("no-such-thing"));
  EXPECT_THAT(input_error([] { make_procedural("ramp:size", {}, ""); }), HasSubstr("key=value"));
  EXPECT_THAT(input_error([] { make_procedural("ramp:size=8", {{"size", "8"}}, ""); }), HasSubstr("size"));
  const Dataset d = make_procedural("ramp:size=8,a=2", {}, "");
  EXPECT_EQ(d.volume()->grid.dims[0], 8);
  EXPECT_EQ(d.name, "ramp:size=8,a=2,b=0.5,c=0.25,d=0");
}

TEST(ProceduralParams, AcceptsSignsAndExponents) {
  const Ramp r = ramp_from_params({{"a", "-2.5"}, {"b", "+3"}, {"c", "1e-3"}});
  EXPECT_EQ(r.a, -2.5);
  EXPECT_EQ(r.b, 3);
  EXPECT_EQ(r.c, 1e-3);
}

// ---- ellipsoid geometry

TEST(PhantomGeometry, SphereChordIsTwoSqrtRSquaredMinusDSquared) {
  const Ellipsoid s{{1.5, -2, 0.25}, {5, 5, 5}, 1, 1};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int n = 0; n < 200; ++n) {
    Eigen::Vector3d dir(u(rng), u(rng), u(rng));
    dir.normalize();
    const Eigen::Vector3d origin = s.centre + Eigen::Vector3d(u(rng), u(rng), u(rng)) * 20;
    // Distance from the centre to the line.
    const Eigen::Vector3d w = s.centre - origin;
    const double d = (w - w.dot(dir) * dir).norm();
    const double expected = d < 5 ? 2 * std::sqrt(25 - d * d) : 0.0;
    EXPECT_NEAR(chord_length(s, origin, dir), expected, 1e-9);
    // A non-unit direction measures the same world length.
    EXPECT_NEAR(chord_length(s, origin, 3.0 * dir), expected, 1e-9);
  }
}

TEST(PhantomGeometry, EllipsoidChordAlongAxesAndSegments) {
  const Ellipsoid e{{0, 0, 0}, {4, 2, 1}, 1, 1};
  EXPECT_NEAR(chord_length(e, {-10, 0, 0}, {1, 0, 0}), 8, 1e-12);
  EXPECT_NEAR(chord_length(e, {0, -10, 0}, {0, 1, 0}), 4, 1e-12);
  EXPECT_NEAR(chord_length(e, {0, 0, 10}, {0, 0, -1}), 2, 1e-12);
  // Off-axis along x at height y: x half-width 4 sqrt(1 - (y/2)^2).
  EXPECT_NEAR(chord_length(e, {-10, 1, 0}, {1, 0, 0}), 8 * std::sqrt(0.75), 1e-12);
  EXPECT_EQ(chord_length(e, {-10, 2.5, 0}, {1, 0, 0}), 0);
  // Segment clipping: the ray starts inside at x = 1.
  EXPECT_NEAR(chord_length(e, {1, 0, 0}, {1, 0, 0}, 0, 1e30), 3, 1e-12);
  EXPECT_NEAR(chord_length(e, {-10, 0, 0}, {1, 0, 0}, 0, 7), 1, 1e-12);
}

TEST(PhantomGeometry, SurfaceDistanceAndNormalOfSphere) {
  const Ellipsoid s{{1, 2, 3}, {2, 2, 2}, 1, 1};
  EXPECT_NEAR(surface_distance(s, {1, 2, 3}), -2, 1e-12);
  EXPECT_NEAR(surface_distance(s, {1, 2, 8}), 3, 1e-12);
  EXPECT_NEAR(surface_distance(s, {2, 2, 3}), -1, 1e-12);
  const Eigen::Vector3d n = surface_normal(s, {4, 6, 3});
  EXPECT_NEAR((n - Eigen::Vector3d(0.6, 0.8, 0)).norm(), 0, 1e-12);
}

TEST(PhantomGeometry, EllipsoidClosestPointIsOnSurfaceAndOrthogonal) {
  const Ellipsoid e{{0.5, -1, 2}, {6, 2, 3}, 1, 1};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-10, 10);
  for (int n = 0; n < 300; ++n) {
    const Eigen::Vector3d p = e.centre + Eigen::Vector3d(u(rng), u(rng), u(rng)) * (n % 2 ? 1.0 : 0.3);
    const Eigen::Vector3d x = closest_surface_point(e, p);
    EXPECT_NEAR(e.implicit(x), 0, 1e-9);
    const Eigen::Vector3d nrm = surface_normal(e, p);
    EXPECT_NEAR(nrm.norm(), 1, 1e-12);
    // p - x is parallel to the normal (zero tangential part) and its length is |distance|.
    const Eigen::Vector3d r = p - x;
    EXPECT_NEAR((r - r.dot(nrm) * nrm).norm(), 0, 1e-7 * (1 + r.norm()));
    EXPECT_NEAR(std::abs(surface_distance(e, p)), r.norm(), 1e-12);
    EXPECT_EQ(surface_distance(e, p) < 0, e.contains(p));
    // No sampled surface point is closer (the closest point is a global minimum).
    for (int m = 0; m < 40; ++m) {
      const double th = kPi * (m + 0.5) / 40;
      for (int q = 0; q < 8; ++q) {
        const double ph = 2 * kPi * q / 8 + 0.1 * m;
        const Eigen::Vector3d s = e.centre + Eigen::Vector3d(6 * std::sin(th) * std::cos(ph), 2 * std::sin(th) * std::sin(ph),
                                                             3 * std::cos(th));
        EXPECT_GE((p - s).norm(), r.norm() - 1e-9);
      }
    }
  }
}

TEST(PhantomGeometry, EllipsoidDistanceOnAxes) {
  const Ellipsoid e{{0, 0, 0}, {6, 2, 3}, 1, 1};
  EXPECT_NEAR(surface_distance(e, {10, 0, 0}), 4, 1e-12);
  EXPECT_NEAR(surface_distance(e, {0, 5, 0}), 3, 1e-12);
  EXPECT_NEAR(surface_distance(e, {0, 0, -3.5}), 0.5, 1e-12);
  EXPECT_NEAR(surface_distance(e, {0, 0, 0}), -2, 1e-12);  // nearest surface: the shortest semi-axis
  EXPECT_NEAR((surface_normal(e, {0, 0, -3.5}) - Eigen::Vector3d(0, 0, -1)).norm(), 0, 1e-12);
}

// ---- voxelized phantoms

TEST(PhantomVolume, VoxelValuesArePointSamplesOfTheDensity) {
  for (const char* preset : {"three", "nested", "thin", "shell"}) {
    const Phantom ph = phantom_from_params({{"size", "32"}, {"preset", preset}});
    const Dataset d = make_procedural("phantom-spheres", {{"size", "32"}, {"preset", preset}}, "");
    const Dataset l = make_procedural("phantom-labels", {{"size", "32"}, {"preset", preset}}, "");
    const Volume& v = *d.volume();
    const LabelVolume& lv = *l.label_volume();
    ASSERT_TRUE(v.grid.same_shape(ph.grid));
    for (int k = 0; k < 32; ++k)
      for (int j = 0; j < 32; ++j)
        for (int i = 0; i < 32; ++i) {
          const Eigen::Vector3d p = voxel_centre(v.grid, i, j, k);
          ASSERT_EQ(v.at(i, j, k), float(ph.density_at(p)));
          ASSERT_EQ(lv.at(i, j, k), ph.label_at(p));
        }
    // Every object is present.
    std::set<int> present;
    for (auto [label, count] : lv.histogram()) present.insert(label);
    for (const auto& s : ph.shapes) EXPECT_TRUE(present.count(s.label)) << preset << " label " << s.label;
  }
}

TEST(PhantomVolume, VoxelCountApproximatesAnalyticVolume) {
  // preset=three: disjoint objects, so each label's voxel count estimates its ellipsoid's volume
  // (voxel volume 1). Lattice-point counting error is O(surface), about 1% at this size.
  const Phantom ph = phantom_from_params({{"size", "96"}});
  const Dataset l = make_procedural("phantom-labels", {{"size", "96"}}, "");
  std::map<int, std::size_t> counts;
  for (auto [label, count] : l.label_volume()->histogram()) counts[label] = count;
  for (const auto& s : ph.shapes) {
    EXPECT_NEAR(double(counts[s.label]) / s.volume(), 1.0, 0.02) << "label " << s.label;
  }
}

TEST(PhantomVolume, RaysThroughLabelsMatchChordLengths) {
  // March rays through the voxelized labels (nearest voxel); the length spent in each label
  // must match the analytic chord to within the voxel quantization at both ends.
  const Phantom ph = phantom_from_params({{"size", "64"}});
  const Dataset l = make_procedural("phantom-labels", {{"size", "64"}}, "");
  const LabelVolume& lv = *l.label_volume();
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1, 1);
  int tested = 0;
  for (int n = 0; n < 200 && tested < 40; ++n) {
    const Ellipsoid& target = ph.shapes[std::size_t(n) % ph.shapes.size()];
    Eigen::Vector3d dir(u(rng), u(rng), u(rng));
    dir.normalize();
    // Aim near the target's centre, starting outside the box.
    const Eigen::Vector3d through = target.centre + 0.5 * target.semi_axes.cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    const Eigen::Vector3d origin = through - 80 * dir;
    const double chord = chord_length(target, origin, dir);
    if (chord < 4) continue;
    double t0, t1;
    ASSERT_TRUE(intersect_ellipsoid(target, origin, dir, t0, t1));
    const double step = 0.01;
    double inside = 0, first = -1, last = -1;
    for (double t = 0; t < 160; t += step)
      if (sample_nearest_label(lv, lv.grid.centred_to_index(origin + t * dir)) == target.label) {
        inside += step;
        if (first < 0) first = t;
        last = t;
      }
    EXPECT_NEAR(inside, chord, 1.5) << "label " << target.label;
    // Entry and exit within a voxel's half-diagonal or so: a half-voxel shift between the
    // voxelization and the analytic frame would fail here.
    EXPECT_NEAR(first, t0, 0.9) << "label " << target.label;
    EXPECT_NEAR(last, t1, 0.9) << "label " << target.label;
    ++tested;
  }
  EXPECT_GE(tested, 20);
}

TEST(PhantomVolume, SupersamplingIntegratesDensity) {
  // aa=4: the sum of voxel values approximates the integral of the density much better than
  // point sampling does, and voxels deep inside keep the exact density.
  const Phantom ph = phantom_from_params({{"size", "48"}, {"aa", "4"}});
  const Dataset d = make_procedural("phantom-spheres", {{"size", "48"}, {"aa", "4"}}, "");
  double sum = 0, integral = 0;
  for (float v : d.volume()->values) sum += v;
  for (const auto& s : ph.shapes) integral += s.density * s.volume();
  EXPECT_NEAR(sum / integral, 1.0, 0.005);
  const Eigen::Vector3d c = ph.shapes[0].centre;
  const Eigen::Vector3d ijk = ph.grid.centred_to_index(c);
  EXPECT_FLOAT_EQ(d.volume()->at(int(std::lround(ijk.x())), int(std::lround(ijk.y())), int(std::lround(ijk.z()))),
                  float(ph.shapes[0].density));
  EXPECT_EQ(d.name, "phantom-spheres:size=48,preset=three,aa=4");
  // The supersampled labels are still labels of the phantom.
  const Dataset l = make_procedural("phantom-labels", {{"size", "48"}, {"aa", "3"}}, "");
  for (auto [label, count] : l.label_volume()->histogram()) EXPECT_LE(label, 3);
}

TEST(PhantomVolume, NestedShellsAndThinObjects) {
  const Phantom nested = phantom_from_params({{"preset", "nested"}});
  // A ray through the centre crosses label 1, 2, 3, 2, 1: chord of the outer shell minus inner.
  const Eigen::Vector3d o(-100, 0, 0), dir(1, 0, 0);
  const double outer = chord_length(nested.shapes[0], o, dir), mid = chord_length(nested.shapes[1], o, dir);
  EXPECT_GT(outer, mid);
  EXPECT_EQ(nested.label_at({0, 0, 0}), 3);
  EXPECT_EQ(nested.label_at({0.65 * nested.shapes[0].semi_axes.x(), 0, 0}), 1);
  const Phantom thin = phantom_from_params({{"preset", "thin"}, {"size", "128"}});
  for (const auto& s : thin.shapes) EXPECT_NEAR(s.semi_axes.minCoeff(), 0.6, 1e-12);  // 1.2 voxels thick
  const Phantom thinner = phantom_from_params({{"preset", "thin"}, {"thickness", "0.8"}});
  for (const auto& s : thinner.shapes) EXPECT_NEAR(s.semi_axes.minCoeff(), 0.4, 1e-12);
}

TEST(PhantomVolume, ShellIsHollowAndThicknessVoxelsThick) {
  for (const char* t : {"1", "2.5"}) {
    const double thickness = std::stod(t);
    const Phantom ph = phantom_from_params({{"preset", "shell"}, {"size", "64"}, {"thickness", t}});
    ASSERT_EQ(ph.shapes.size(), 3u);
    const double h = 0.5 * ph.grid.extent().minCoeff(), r = 0.7 * h;
    // Along any line through the centre the shell's two walls are `thickness` long each.
    for (const Eigen::Vector3d& dir : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.3, -0.5, 0.8)}) {
      const Eigen::Vector3d o = -100 * dir;
      EXPECT_NEAR(chord_length(ph.shapes[0], o, dir) - chord_length(ph.shapes[1], o, dir), 2 * thickness, 1e-9);
    }
    EXPECT_EQ(ph.label_at({r, 0, 0}), 1);
    EXPECT_EQ(ph.label_at({0, -r, 0}), 1);
    EXPECT_EQ(ph.label_at({0, 0, 0}), 0);  // hollow
    EXPECT_EQ(ph.density_at({0, 0, 0}), 0);
    EXPECT_EQ(ph.label_at({0.2 * h, 0, 0.1 * h}), 2);  // the plate inside
    EXPECT_EQ(ph.label_at({0.2 * h, 0, 0.1 * h + 0.5 * thickness + 0.05}), 0);
    EXPECT_EQ(ph.label_at({r + 0.5 * thickness + 0.05, 0, 0}), 0);
    // The voxelized shell: about its analytic volume in voxels (4 pi r^2 t for a thin shell).
    const Dataset l = make_procedural("phantom-labels", {{"preset", "shell"}, {"size", "64"}, {"thickness", t}}, "");
    std::map<int, std::size_t> counts;
    for (auto [label, count] : l.label_volume()->histogram()) counts[label] = count;
    const double shell = ph.shapes[0].volume() - ph.shapes[1].volume();
    EXPECT_NEAR(double(counts[1]) / shell, 1.0, 0.05) << t;
  }
  // thickness belongs to the thin presets only.
  EXPECT_THAT(input_error([] { phantom_from_params({{"preset", "three"}, {"thickness", "1"}}); }),
              HasSubstr("unknown parameter 'thickness'"));
  EXPECT_THAT(input_error([] { make_procedural("phantom-labels", {{"preset", "shell"}, {"thickness", "0"}}, ""); }),
              HasSubstr("phantom-labels: thickness: expected a number in [0.1, 16], got 0"));
}

// ---- analytic fields

TEST(GaussianBlob, VoxelsAndKnownMaximum) {
  const GaussianBlob b = gaussian_blob_from_params({{"size", "33"}, {"sigma", "5"}, {"amplitude", "2"}, {"cx", "1.5"}});
  const Dataset d = make_procedural("gaussian-blob", {{"size", "33"}, {"sigma", "5"}, {"amplitude", "2"}, {"cx", "1.5"}}, "");
  const Volume& v = *d.volume();
  EXPECT_EQ(b.max_value(), 2);
  EXPECT_DOUBLE_EQ(gaussian_blob_value(b, b.centre), 2);
  EXPECT_NEAR(b.value(b.centre + Eigen::Vector3d(0, 5, 0)), 2 * std::exp(-0.5), 1e-15);
  // 33 voxels: the centre of the box is voxel 16; cx = 1.5 lies between voxels 17 and 18.
  EXPECT_NEAR(b.max_voxel_value(), 2 * std::exp(-0.25 / 50), 1e-12);
  EXPECT_NEAR(v.range[1], b.max_voxel_value(), 1e-6);
  for (int k = 0; k < 33; k += 4)
    for (int j = 0; j < 33; j += 3)
      for (int i = 0; i < 33; i += 2) ASSERT_FLOAT_EQ(v.at(i, j, k), float(b.value(voxel_centre(v.grid, i, j, k))));
  // Analytic gradient against a central difference of the analytic function.
  const Eigen::Vector3d p(3, -2, 1);
  const double h = 1e-5;
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(a) * h;
    EXPECT_NEAR(b.gradient(p)[a], (b.value(p + e) - b.value(p - e)) / (2 * h), 1e-8);
  }
}

TEST(Ramp, ExactLinearValues) {
  const Dataset d = make_procedural("ramp", {{"size", "10"}, {"a", "2"}, {"b", "-1"}, {"c", "0.5"}, {"d", "3"}}, "");
  const Volume& v = *d.volume();
  // Centred frame: voxel i sits at i - 4.5.
  EXPECT_FLOAT_EQ(v.at(0, 0, 0), float(2 * -4.5 - 1 * -4.5 + 0.5 * -4.5 + 3));
  EXPECT_FLOAT_EQ(v.at(9, 3, 7), float(2 * 4.5 - 1 * -1.5 + 0.5 * 2.5 + 3));
  const Ramp r = ramp_from_params({{"a", "2"}, {"b", "-1"}, {"c", "0.5"}});
  EXPECT_EQ(r.gradient(), Eigen::Vector3d(2, -1, 0.5));
  // Both gradient estimators recover the exact gradient from the generated voxels.
  for (auto e : {GradientEstimator::CentralDifference, GradientEstimator::LinearRegression})
    for (auto ijk : {std::array<int, 3>{0, 0, 0}, std::array<int, 3>{4, 5, 6}, std::array<int, 3>{9, 0, 9}})
      EXPECT_NEAR((gradient_at_voxel(v, ijk[0], ijk[1], ijk[2], e) - r.gradient()).norm(), 0, 1e-9);
}

TEST(MarschnerLobb, FormulaAndGrid) {
  const MarschnerLobb ml = marschner_lobb_from_params({});
  const Dataset d = make_procedural("marschner-lobb", {}, "");
  const Volume& v = *d.volume();
  EXPECT_EQ(v.grid.dims, (std::array<int, 3>{41, 41, 41}));
  // The grid spans exactly [-1, 1]^3.
  EXPECT_NEAR((v.grid.index_to_centred({0, 0, 0}) - Eigen::Vector3d(-1, -1, -1)).norm(), 0, 1e-15);
  EXPECT_NEAR((v.grid.index_to_centred({40, 40, 40}) - Eigen::Vector3d(1, 1, 1)).norm(), 0, 1e-15);
  // Hand values: at the origin rho(0) = cos(2 pi 6) = 1, f = (1 - 0 + 0.25 * 2) / 2.5 = 0.6.
  EXPECT_NEAR(ml.value({0, 0, 0}), 0.6, 1e-12);
  // At z = 1, r = 1: rho = cos(0) = 1, f = (1 - 1 + 0.5) / 2.5 = 0.2.
  EXPECT_NEAR(ml.value({1, 0, 1}), 0.2, 1e-12);
  EXPECT_FLOAT_EQ(v.at(20, 20, 20), 0.6f);
  EXPECT_GE(v.range[0], 0.0);
  EXPECT_LE(v.range[1], 1.0);
  const Eigen::Vector3d p(0.3, -0.2, 0.1), q(0, 0, 0.4);
  const double h = 1e-6;
  for (const auto& x : {p, q})
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(a) * h;
      EXPECT_NEAR(ml.gradient(x)[a], (ml.value(x + e) - ml.value(x - e)) / (2 * h), 1e-6);
    }
}

// ---- basins of attraction

TEST(Basins, AttractorsAreFixedPoints) {
  const Basins b = basins_from_params({});
  ASSERT_EQ(b.attractor_count(), 5);
  for (int a = 0; a < 5; ++a) {
    Eigen::Vector3d p = b.attractors[std::size_t(a)];
    ASSERT_TRUE(b.step(p));
    EXPECT_NEAR((p - b.attractors[std::size_t(a)]).norm(), 0, 1e-15);
    // A start near an attractor converges to it.
    const BasinResult r = b.iterate(b.attractors[std::size_t(a)] + Eigen::Vector3d(0.01, -0.02, 0.015));
    EXPECT_EQ(r.attractor, a);
    EXPECT_LE(r.iterations, 5);
    EXPECT_LE(r.smooth, r.iterations);
    EXPECT_GE(r.smooth, r.iterations - 1);
  }
}

TEST(Basins, LabelsContainEveryAttractorAndMostVoxelsConverge) {
  const Dataset l = make_procedural("basins-labels", {{"size", "48"}}, "");
  const Dataset v = make_procedural("basins", {{"size", "48"}}, "");
  const Basins b = basins_from_params({{"size", "48"}}, "basins-labels");
  const LabelVolume& lv = *l.label_volume();
  std::map<int, std::size_t> counts;
  for (auto [label, count] : lv.histogram()) counts[label] = count;
  for (int a = 0; a < b.attractor_count(); ++a) {
    EXPECT_GT(counts[b.basin_label(a)], 100u) << "basin " << a;
    EXPECT_GT(counts[b.attractor_label(a)], 0u) << "attractor " << a;
  }
  EXPECT_LE(counts.rbegin()->first, 2 * b.attractor_count());
  EXPECT_LT(double(counts[0]) / double(lv.grid.voxel_count()), 0.05);
  // Scalar volume: 1 inside the attractor marks, in [0, 1] elsewhere, 0 exactly where not converged.
  const Volume& vol = *v.volume();
  for (std::size_t i = 0; i < vol.values.size(); ++i) {
    const int label = lv.labels[i];
    if (label > b.attractor_count()) {
      ASSERT_EQ(vol.values[i], 1.0f);
    }
    if (label == 0) {
      ASSERT_EQ(vol.values[i], 0.0f);
    }
    if (label >= 1 && label <= b.attractor_count()) {
      ASSERT_GT(vol.values[i], 0.0f);
      ASSERT_LE(vol.values[i], 1.0f);
    }
  }
  // The basins are not just octants: the fractal boundary mixes labels along a line.
  int changes = 0;
  for (int i = 1; i < 48; ++i) changes += lv.at(i, 20, 30) != lv.at(i - 1, 20, 30);
  EXPECT_GE(changes, 2);
}

TEST(Basins, DampedMapConvergesToo) {
  const Basins b = basins_from_params({{"damping", "0.5"}, {"iterations", "200"}});
  const BasinResult r = b.iterate({0.9, 1.2, 1.1});
  EXPECT_EQ(r.attractor, 1);  // (1, 1, 1)
  EXPECT_GT(r.iterations, 5);  // linear convergence: many more steps than Newton's
}

// The stability knobs of the procedural table: repeated rows (saturation) and zero-range columns.
TEST(ProceduralTableStability, DistinctRowsRepeatWithTheirJitterAndConstantColumnsHaveZeroRange) {
  const Dataset plain = make_procedural("table:rows=400,dims=4,seed=3", {}, "test");
  const Dataset repeated = make_procedural("table:rows=400,dims=4,seed=3,distinct=50,jitter=0.001,constant=1", {}, "test");
  const Table& p = *plain.table();
  const Table& t = *repeated.table();
  double max_jitter = 0;
  bool some_jitter = false;
  for (std::size_t r = 0; r < 400; ++r) {
    const std::size_t source = r % 50;
    for (int k = 0; k < 3; ++k) {
      const double d = t.columns[std::size_t(k)].values[r] - p.columns[std::size_t(k)].values[source];
      if (r < 50) {
        EXPECT_EQ(d, 0.0) << "row " << r << " is its own source";
      }
      max_jitter = std::max(max_jitter, std::abs(d));
      some_jitter |= d != 0;
    }
    EXPECT_EQ(t.columns[3].values[r], ProceduralTable::kConstantValue);
  }
  EXPECT_LE(max_jitter, 0.0005);  // jitter * |u - 1/2| <= jitter / 2
  EXPECT_TRUE(some_jitter);
  EXPECT_THAT(input_error([] { make_procedural("table:dims=3,constant=4", {}, ""); }), HasSubstr("constant"));
}
