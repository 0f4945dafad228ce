// Interest-dependent streamlines (reference/flowfc/streamlines.h; thesis §4.4.3) against analytic
// paths on the procedural flow (datasets/flow_fields.h): rotation (circles about the z axis through
// the box's centre; the field is linear, so the interpolated velocity is exact and the error is
// the integrator's), uniform (straight lines from wall to wall), saddle (the line stops at the
// critical point); the Jobard–Lefer separation; DOI = 1 nowhere; closed orbits ending by loop
// detection; determinism for 1 and 2 threads; bad input naming the field; the table lookup
// against the exact one (velocities and lines on random seeds, within stated bounds).
#include "accelerated/flowfc/redirection_table.h"
#include "core/error.h"
#include "core/registry.h"
#include "core/scene.h"
#include "datasets/flow_fields.h"
#include "reference/flowfc/flowfc_scene.h"
#include "reference/flowfc/resample.h"
#include "reference/flowfc/streamlines.h"

#include <Eigen/Core>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

namespace fcv::flowfc {
namespace {

using nlohmann::json;
using P3 = std::array<double, 3>;

json scene_doc(const std::string& mode, const std::string& dataset, const json& streamlines, int grid = 24) {
  return {{"technique", "flowfc"}, {"mode", mode}, {"dataset", dataset}, {"grid", grid}, {"streamlines", streamlines}};
}

// A scene loaded with both grids: the reference's (exact location) and the table's.
struct Case {
  Scene scene;
  FlowScene flow;
  StreamlineSettings settings;
  VoxelGrid exact, table;
  std::unique_ptr<ReferenceLocator> locator;

  explicit Case(const json& doc) : scene(Scene::parse(doc, "s.json")), flow(load_flow_scene(scene)) {
    settings = parse_streamline_settings(scene, flow);
    exact = grid_over(*flow.mesh, flow.longest_side, flow.file);
    table = exact;
    locator = std::make_unique<ReferenceLocator>(*flow.mesh, flow.file);
    locate_voxels_reference(*locator, exact, 1);
    const std::vector<double> doi = doi_per_cell_reference(flow);
    lookup_arrays({}, flow.mesh->cell_count(), doi, exact, 1, flow.file);
    RedirectionTable t(*flow.mesh, table, 1, flow.file, TetRaster::Span);
    table.cell = std::move(t.cells);
    lookup_arrays({}, flow.mesh->cell_count(), doi, table, 1, flow.file);
  }
  StreamlineResult run(VelocityLookup lookup, int threads = 1) const {
    const bool evenly = flow.mode == "streamlines";
    return compute_streamlines(flow, lookup == VelocityLookup::Exact ? exact : table, settings, lookup, evenly, threads,
                               lookup == VelocityLookup::Exact ? locator.get() : nullptr);
  }
};

double distance(const P3& a, const P3& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }

// The distance from p to the polyline's nearest segment.
double distance_to_line(const P3& p, const Polyline& l) {
  double best = INFINITY;
  for (std::size_t i = 0; i + 1 < l.points.size(); ++i) {
    const Eigen::Vector3d a(l.points[i].data()), b(l.points[i + 1].data()), q(p.data());
    const double len2 = (b - a).squaredNorm();
    const double t = len2 > 0 ? std::clamp((q - a).dot(b - a) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (q - a - t * (b - a)).norm());
  }
  return best;
}

std::string input_error(const json& doc) {
  try {
    Case c(doc);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const std::string kRotation = "flow:cells=3000,field=rotation,jitter=0.3,seed=3";

// The reference traces circles to within its tolerance (rotation is linear: exact in every
// tetrahedron); the table lookup with its looser tolerance within 1e-4 (measured 4e-7 to 1e-5).
TEST(Streamlines, RotationFollowsCircles) {
  const Case c(scene_doc("trace", kRotation, {{"seeds", {{1.3, 0.5, 0.5}, {1.0, 0.85, 0.2}, {0.6, 0.5, 0.7}}}, {"max_length", 8}}));
  for (VelocityLookup lookup : {VelocityLookup::Exact, VelocityLookup::Table}) {
    StreamlineResult r = c.run(lookup);
    ASSERT_EQ(r.lines.size(), 3u);
    std::map<std::string, double> counters;
    add_analytic_distances(r, "rotation", streamline_max_step(c.exact, c.settings, false), counters);
    EXPECT_LT(counters["analytic_max_distance"], lookup == VelocityLookup::Exact ? 1e-7 : 1e-4);
    EXPECT_GT(counters["analytic_max_distance"], 0.0);
    // Every line goes once around (closed orbits: loop detection, the backward half not traced).
    EXPECT_EQ(r.counters["ends_loop"], 3.0);
    for (const Polyline& l : r.lines) {
      EXPECT_LT(distance(l.points.front(), l.points.back()), 2 * c.exact.spacing[0]);
      ASSERT_EQ(l.attributes.at("speed").size(), l.points.size());
      ASSERT_EQ(l.attributes.at("doi").size(), l.points.size());
      const Eigen::Vector3d p(l.points[l.points.size() / 2].data());
      EXPECT_NEAR(l.attributes.at("speed")[l.points.size() / 2], flow::velocity(flow::FlowField::Rotation, p).norm(), 1e-9);
    }
  }
}

// Uniform flow: straight lines along x from wall to wall through every seed.
TEST(Streamlines, UniformGivesStraightLinesWallToWall) {
  const Case c(scene_doc("trace", "flow:cells=3000,field=uniform,jitter=0.3,seed=2", {{"lattice", 3}}));
  for (VelocityLookup lookup : {VelocityLookup::Exact, VelocityLookup::Table}) {
    const StreamlineResult r = c.run(lookup);
    ASSERT_FALSE(r.lines.empty());
    EXPECT_EQ(r.counters.at("ends_domain"), 2.0 * double(r.lines.size()));
    for (std::size_t l = 0; l < r.lines.size(); ++l) {
      for (const P3& p : r.lines[l].points) {
        EXPECT_NEAR(p[1], r.seeds[l][1], 1e-9);
        EXPECT_NEAR(p[2], r.seeds[l][2], 1e-9);
      }
      EXPECT_LT(r.lines[l].points.front()[0], 1e-3);
      EXPECT_GT(r.lines[l].points.back()[0], 2 - 1e-3);
    }
  }
}

// Saddle v = (X, Y, -2Z) about the centre c: from a seed on the z axis through c the forward
// half runs into c and stops where |v| = 2|Z| < min_speed.
TEST(Streamlines, SaddleStopsAtTheCriticalPoint) {
  const Case c(scene_doc("trace", "flow:cells=3000,field=saddle,jitter=0.3,seed=2",
                         {{"seeds", {{1.0, 0.5, 0.9}}}, {"min_speed", 1e-3}, {"max_length", 4}}));
  for (VelocityLookup lookup : {VelocityLookup::Exact, VelocityLookup::Table}) {
    const StreamlineResult r = c.run(lookup);
    ASSERT_EQ(r.lines.size(), 1u);
    EXPECT_GE(r.counters.at("ends_critical"), 1.0);
    const P3 end = r.lines[0].points.back();
    EXPECT_LT(distance(end, {1.0, 0.5, 0.5}), 1e-3);
    EXPECT_LT(r.lines[0].attributes.at("speed").back(), 1e-3 + 1e-12);
  }
}

// Jobard–Lefer: points of different lines are never closer than d_test (a point within d_test
// of another line ends its line and is dropped; seeds are at >= d_sep from every point).
TEST(Streamlines, EvenlySpacedKeepTheSeparation) {
  const double d_sep = 0.15;
  const Case c(scene_doc("streamlines", "flow:cells=3000,field=abc,jitter=0.3,seed=4", {{"separation", d_sep}, {"max_length", 3}}));
  for (VelocityLookup lookup : {VelocityLookup::Exact, VelocityLookup::Table}) {
    const StreamlineResult r = c.run(lookup);
    ASSERT_GT(r.lines.size(), 10u);
    EXPECT_GT(r.counters.at("ends_separation"), 0.0);
    double closest = INFINITY;
    for (std::size_t a = 0; a < r.lines.size(); ++a)
      for (std::size_t b = a + 1; b < r.lines.size(); ++b)
        for (const P3& p : r.lines[a].points)
          for (const P3& q : r.lines[b].points) closest = std::min(closest, distance(p, q));
    EXPECT_GE(closest, c.settings.d_test() * (1 - 1e-12));
    for (std::size_t a = 0; a < r.lines.size(); ++a)  // every seed at >= d_sep from the earlier lines
      for (std::size_t b = 0; b < a; ++b)
        for (const P3& q : r.lines[b].points) ASSERT_GE(distance(r.seeds[a], q), d_sep * (1 - 1e-12));
  }
}

// A brush that selects nothing: no seeds, no lines, the counter says so.
TEST(Streamlines, DoiOneNowhereGivesNoLines) {
  json doc = scene_doc("streamlines", kRotation, {{"separation", 0.2}});
  doc["brushes"] = {{"brushes", json::array({{{"type", "range"}, {"axis", "pressure"}, {"range", {50, 60}}}})}};
  const Case c(doc);
  for (VelocityLookup lookup : {VelocityLookup::Exact, VelocityLookup::Table}) {
    const StreamlineResult r = c.run(lookup);
    EXPECT_TRUE(r.lines.empty());
    EXPECT_EQ(r.counters.at("no_doi_seeds"), 1.0);
  }
  json trace = doc;
  trace["mode"] = "trace";
  trace["streamlines"] = {{"lattice", 5}};
  const Case t(trace);
  EXPECT_TRUE(t.run(VelocityLookup::Exact).lines.empty());
  EXPECT_EQ(t.run(VelocityLookup::Exact).counters.at("no_doi_seeds"), 1.0);
}

// Seeds only where the DOI is 1: every line's seed lies in a DOI = 1 voxel.
TEST(Streamlines, SeedsOnlyWhereDoiIsOne) {
  json doc = scene_doc("streamlines", kRotation, {{"separation", 0.1}});
  doc["brushes"] = {{"brushes", json::array({{{"type", "range"}, {"axis", "temperature"}, {"range", {300, 310}}}})}};  // x < ~0.7
  const Case c(doc);
  const StreamlineResult r = c.run(VelocityLookup::Exact);
  ASSERT_FALSE(r.lines.empty());
  for (const P3& s : r.seeds) EXPECT_LT(s[0], 1.0 + 1e-9);
}

// The rotation's closed orbits end by loop detection in the evenly spaced mode too.
TEST(Streamlines, ClosedOrbitsEndByLoopDetection) {
  const Case c(scene_doc("streamlines", kRotation, {{"separation", 0.12}, {"max_length", 20}}));
  const StreamlineResult r = c.run(VelocityLookup::Exact);
  ASSERT_FALSE(r.lines.empty());
  EXPECT_GT(r.counters.at("ends_loop"), 0.0);
  EXPECT_EQ(r.counters.at("ends_length"), 0.0);  // no orbit runs round until max_length
  EXPECT_EQ(r.counters.at("ends_step_cap"), 0.0);
}

void expect_identical(const StreamlineResult& a, const StreamlineResult& b) {
  ASSERT_EQ(a.lines.size(), b.lines.size());
  for (std::size_t l = 0; l < a.lines.size(); ++l) {
    EXPECT_EQ(a.lines[l].points, b.lines[l].points);
    EXPECT_EQ(a.lines[l].attributes, b.lines[l].attributes);
  }
  EXPECT_EQ(a.seeds, b.seeds);
  EXPECT_EQ(a.counters, b.counters);
}

TEST(Streamlines, SameOutputForOneAndTwoThreads) {
  const Case trace(scene_doc("trace", "flow:cells=3000,field=abc,jitter=0.3,seed=4", {{"lattice", 4}}));
  const Case even(scene_doc("streamlines", "flow:cells=3000,field=abc,jitter=0.3,seed=4", {{"separation", 0.2}}));
  for (VelocityLookup lookup : {VelocityLookup::Exact, VelocityLookup::Table}) {
    expect_identical(trace.run(lookup, 1), trace.run(lookup, 2));
    expect_identical(even.run(lookup, 1), even.run(lookup, 2));
  }
}

TEST(Streamlines, BadInputNamesTheField) {
  auto doc = [](const json& s) { return scene_doc("trace", "flow:cells=800,jitter=0.3", s, 12); };
  EXPECT_NE(input_error(doc({{"separation", -1}})).find("s.json: streamlines.separation: expected a number > 0, got -1"), std::string::npos);
  EXPECT_NE(input_error(doc({{"step", 0}})).find("s.json: streamlines.step: expected a number > 0"), std::string::npos);
  EXPECT_NE(input_error(doc({{"seeds", {{0.5, 0.5, 3.0}}}})).find("s.json: streamlines.seeds[0]: the seed"), std::string::npos);
  EXPECT_NE(input_error(doc({{"seeds", {{0.5, 0.5}}}})).find("s.json: streamlines.seeds[0]: expected [x, y, z]"), std::string::npos);
  EXPECT_NE(input_error(doc({{"velocity", "pressure"}})).find("s.json: streamlines.velocity: 'pressure' has 1 components"),
            std::string::npos);
  EXPECT_NE(input_error(doc({{"velocity", "nope"}})).find("s.json: streamlines.velocity: the mesh has no"), std::string::npos);
  EXPECT_NE(input_error(doc({{"test_ratio", 1.5}})).find("s.json: streamlines.test_ratio"), std::string::npos);
  EXPECT_NE(input_error(doc({{"lattice", 0}})).find("s.json: streamlines.lattice"), std::string::npos);
  EXPECT_EQ(input_error(doc({{"separation", 0.1}, {"seeds", {{0, 0, 0}, {2, 1, 1}}}})), "");  // corners are inside
}

// The table lookup gives the exact lookup's velocity wherever both find a cell (a continuous
// point attribute: equal to rounding even where they pick different cells at a shared face),
// and finds one at (nearly) every point inside.
TEST(Streamlines, TableLookupAgreesWithExactLocation) {
  for (const std::string cell : {"tet", "hex"}) {
    const Case c(scene_doc("trace", "flow:cells=3000,field=abc,jitter=0.3,seed=6,cell=" + cell, json::object()));
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> x(0, 2), yz(0, 1);
    int both = 0, table_missed = 0;
    for (int i = 0; i < 2000; ++i) {
      const P3 p{x(rng), yz(rng), yz(rng)};
      const auto e = velocity_at(c.flow, c.exact, c.settings, VelocityLookup::Exact, p, c.locator.get());
      const auto t = velocity_at(c.flow, c.table, c.settings, VelocityLookup::Table, p);
      ASSERT_TRUE(e.has_value());  // the box is the domain
      if (!t) {
        ++table_missed;
        continue;
      }
      ++both;
      for (int a = 0; a < 3; ++a) EXPECT_NEAR((*e)[std::size_t(a)], (*t)[std::size_t(a)], 1e-9) << cell;
    }
    EXPECT_LE(table_missed, cell == "tet" ? 0 : 20) << cell;  // hexahedra: non-planar faces against the table's triangles
    EXPECT_GT(both, 1900);
  }
}

// Uniform flow on hexahedra: the decomposition's interpolation reproduces the constant field.
TEST(Streamlines, HexahedraReproduceALinearField) {
  const Case c(scene_doc("trace", "flow:cells=2000,field=uniform,cell=hex,jitter=0.2,seed=5", json::object()));
  const auto v = velocity_at(c.flow, c.exact, c.settings, VelocityLookup::Exact, {0.77, 0.31, 0.62}, c.locator.get());
  ASSERT_TRUE(v.has_value());
  EXPECT_NEAR((*v)[0], 1.0, 1e-12);
  EXPECT_NEAR((*v)[1], 0.0, 1e-12);
  EXPECT_NEAR((*v)[2], 0.0, 1e-12);
}

// Fast against reference on fresh random seeds (abc: a non-linear field, the same piecewise
// linear interpolant for both): every table line within 2e-3 of the reference line from the same
// seed (measured below 1e-4 typically; the looser RK45 tolerance and the lines' ends at walls).
TEST(Streamlines, TableAgainstReferenceOnRandomSeeds) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(0.05, 1.95), yz(0.05, 0.95);
  json seeds = json::array();
  for (int i = 0; i < 12; ++i) seeds.push_back({x(rng), yz(rng), yz(rng)});
  const Case c(scene_doc("trace", "flow:cells=3000,field=abc,jitter=0.3,seed=9", {{"seeds", seeds}, {"max_length", 2}}));
  const StreamlineResult ref = c.run(VelocityLookup::Exact), fast = c.run(VelocityLookup::Table);
  ASSERT_EQ(ref.lines.size(), 12u);
  ASSERT_EQ(fast.lines.size(), 12u);
  double worst = 0;
  for (std::size_t l = 0; l < ref.lines.size(); ++l) {
    EXPECT_EQ(ref.seeds[l], fast.seeds[l]);
    for (const P3& p : fast.lines[l].points) worst = std::max(worst, distance_to_line(p, ref.lines[l]));
  }
  EXPECT_LT(worst, 2e-3);
  EXPECT_LT(fast.counters.at("velocity_samples"), ref.counters.at("velocity_samples"));
}

// The variants end to end: reference and table-streamlines render polylines with the analytic counters.
TEST(Streamlines, VariantsRenderPolylines) {
  const json doc = scene_doc("streamlines", kRotation, {{"separation", 0.2}});
  for (const char* name : {"reference", "table-streamlines"}) {
    auto v = VariantRegistry::find("flowfc", name).create();
    v->prepare(Scene::parse(doc, "s.json"), RenderSettings{1});
    const RenderOutput out = v->render();
    EXPECT_FALSE(out.polylines.empty()) << name;
    EXPECT_EQ(out.counters.at("lines"), double(out.polylines.size())) << name;
    EXPECT_LT(out.counters.at("analytic_max_distance"), 1e-4) << name;
  }
}

// The conformance cases (small, grid <= 24) and their budgets, met by the table lookup with the
// polylines metrics of the harness (bench/runner/output_kinds.cpp: the mean and largest distance
// of every point of either set to the other set's nearest segment, the relative line count).
TEST(Streamlines, ConformanceCasesMeetTheirBudgets) {
  auto one_way = [](const std::vector<Polyline>& from, const std::vector<Polyline>& to, double& sum, double& worst, std::size_t& n) {
    for (const auto& l : from)
      for (const auto& p : l.points) {
        double best = INFINITY;
        for (const auto& m : to) best = std::min(best, distance_to_line(p, m));
        sum += best;
        worst = std::max(worst, best);
        ++n;
      }
  };
  const std::vector<ConformanceCase> cases = streamline_conformance_cases();
  ASSERT_GE(cases.size(), 4u);
  for (const ConformanceCase& cc : cases) {
    EXPECT_LE(cc.scene.at("grid").get<int>(), 24) << cc.name;
    const Case c(cc.scene);
    EXPECT_LE(c.flow.mesh->cell_count(), 5000u) << cc.name;
    const StreamlineResult ref = c.run(VelocityLookup::Exact), fast = c.run(VelocityLookup::Table);
    ASSERT_FALSE(ref.lines.empty()) << cc.name;
    double sum = 0, worst = 0;
    std::size_t n = 0;
    one_way(fast.lines, ref.lines, sum, worst, n);
    one_way(ref.lines, fast.lines, sum, worst, n);
    const double count_rel = std::abs(double(fast.lines.size()) - double(ref.lines.size())) / double(ref.lines.size());
    EXPECT_LE(sum / double(n), cc.budget.at("mean_distance_max").get<double>()) << cc.name;
    EXPECT_LE(worst, cc.budget.at("hausdorff_max").get<double>()) << cc.name;
    EXPECT_LE(count_rel, cc.budget.at("line_count_rel_max").get<double>()) << cc.name;
  }
}

}  // namespace
}  // namespace fcv::flowfc
