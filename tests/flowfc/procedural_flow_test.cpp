// The procedural flow (datasets/flow_fields.h, datasets/src/procedural_flow.cpp): the mesh's size
// and shape (the box filled exactly, every tetrahedron positive at the largest jitter, boundary
// points on the faces), the analytic values at the points, the fields' own identities (the
// gradient against finite differences, ABC's vorticity = k v, rotation's vorticity and lambda2),
// determinism, and bad parameters.
#include "core/error.h"
#include "datasets/flow_fields.h"
#include "datasets/procedural.h"
#include "datasets/procedural_meshes.h"
#include "datasets/registry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace fcv::test::procedural_flow_test {

using V = Eigen::Vector3d;

Mesh make(const ProceduralParams& p, std::string* canonical = nullptr) { return make_procedural_flow(p, "test", canonical); }

TEST(ProceduralFlow, TetrahedraFillTheBoxPositively) {
  std::string canonical;
  const Mesh m = make({{"cells", "1500"}, {"jitter", "0.49"}, {"seed", "4"}}, &canonical);
  EXPECT_EQ(canonical, "cells=1500,cell=tet,field=rotation,seed=4,jitter=0.49,hole=0");
  const int side = 5;  // round(cbrt(1500 / 12))
  ASSERT_EQ(m.cell_count(), std::size_t(12 * side * side * side));
  EXPECT_EQ(m.points.size(), std::size_t((2 * side + 1) * (side + 1) * (side + 1)));
  EXPECT_NO_THROW(m.validate("test"));
  double volume = 0, smallest = 1;
  for (std::size_t c = 0; c < m.cell_count(); ++c) {
    const auto* ids = &m.connectivity[std::size_t(m.cell_offsets[c])];
    const V a = m.points[std::size_t(ids[0])];
    const double v = (m.points[std::size_t(ids[1])] - a).dot((m.points[std::size_t(ids[2])] - a).cross(m.points[std::size_t(ids[3])] - a)) / 6;
    smallest = std::min(smallest, std::abs(v));
    volume += std::abs(v);
  }
  EXPECT_GT(smallest, 0);
  EXPECT_NEAR(volume, 2.0, 1e-12);  // the box, no overlap (every tetrahedron keeps its orientation)
  // Boundary points stay on their faces; interior ones moved.
  int moved = 0;
  for (const V& p : m.points) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(p[a], flow::box_lo()[a]);
      EXPECT_LE(p[a], flow::box_hi()[a]);
    }
    moved += std::abs(p.x() * side - std::round(p.x() * side)) > 1e-9;
  }
  EXPECT_GT(moved, 100);
}

double signed_volume(const Mesh& m, std::size_t c) {
  const auto* ids = &m.connectivity[std::size_t(m.cell_offsets[c])];
  const V a = m.points[std::size_t(ids[0])];
  return (m.points[std::size_t(ids[1])] - a).dot((m.points[std::size_t(ids[2])] - a).cross(m.points[std::size_t(ids[3])] - a));
}

TEST(ProceduralFlow, OrientationIsKeptAtTheLargestJitter) {
  const Mesh jittered = make({{"cells", "3000"}, {"jitter", "0.49"}, {"seed", "8"}}), regular = make({{"cells", "3000"}, {"jitter", "0"}});
  ASSERT_EQ(jittered.cell_count(), regular.cell_count());
  int flipped = 0;
  for (std::size_t c = 0; c < regular.cell_count(); ++c) flipped += (signed_volume(jittered, c) > 0) != (signed_volume(regular, c) > 0);
  EXPECT_EQ(flipped, 0);
}

TEST(ProceduralFlow, HexahedraAndTheirCount) {
  const Mesh m = make({{"cells", "250"}, {"cell", "hex"}, {"field", "abc"}});
  EXPECT_EQ(m.cell_count(), 250u);  // 2 * 5^3
  EXPECT_EQ(m.cell_types.front(), CellType::Hexahedron);
  EXPECT_NO_THROW(m.validate("test"));
}

TEST(ProceduralFlow, PointValuesAreTheAnalyticFields) {
  for (const char* field : {"rotation", "abc", "uniform", "saddle"}) {
    const Mesh m = make({{"cells", "500"}, {"field", field}});
    const flow::FlowField f = *flow::flow_field_from_name(field);
    const Attribute* v = m.find_point_attribute("velocity");
    ASSERT_TRUE(v && v->components == 3);
    for (std::size_t p = 0; p < m.points.size(); p += 7) {
      const V exact = flow::velocity(f, m.points[p]);
      for (int c = 0; c < 3; ++c) EXPECT_EQ(v->get(p, c), exact[c]);
      EXPECT_EQ(m.find_point_attribute("pressure")->get(p), flow::pressure(m.points[p]));
      EXPECT_EQ(m.find_point_attribute("temperature")->get(p), flow::temperature(m.points[p]));
    }
  }
}

TEST(ProceduralFlow, AnalyticGradientsMatchFiniteDifferences) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0.1, 0.9);
  constexpr double kStep = 1e-6;
  for (auto f : {flow::FlowField::Rotation, flow::FlowField::Abc, flow::FlowField::Uniform, flow::FlowField::Saddle})
    for (int i = 0; i < 20; ++i) {
      const V p(2 * u(rng), u(rng), u(rng));
      const Eigen::Matrix3d j = flow::velocity_gradient(f, p);
      for (int a = 0; a < 3; ++a) {
        const V e = V::Unit(a) * kStep;
        const V fd = (flow::velocity(f, p + e) - flow::velocity(f, p - e)) / (2 * kStep);
        for (int r = 0; r < 3; ++r) EXPECT_NEAR(j(r, a), fd[r], 1e-7) << flow::to_string(f);
      }
      const V g = (V(flow::pressure(p + V::UnitX() * kStep), flow::pressure(p + V::UnitY() * kStep), flow::pressure(p + V::UnitZ() * kStep)) -
                   V::Constant(flow::pressure(p))) / kStep;
      EXPECT_NEAR((g - flow::pressure_gradient(p)).norm(), 0, 1e-5);
    }
}

TEST(ProceduralFlow, KnownVorticityAndLambda2) {
  const V p(0.3, 0.8, 0.4);
  EXPECT_NEAR((flow::vorticity(flow::FlowField::Rotation, p) - V(0, 0, 2 * flow::kRotationRate)).norm(), 0, 1e-15);
  EXPECT_NEAR(flow::lambda2(flow::FlowField::Rotation, p), -flow::kRotationRate * flow::kRotationRate, 1e-12);
  EXPECT_NEAR((flow::vorticity(flow::FlowField::Abc, p) - flow::kAbcWavenumber * flow::velocity(flow::FlowField::Abc, p)).norm(), 0, 1e-12);
  EXPECT_NEAR(flow::vorticity(flow::FlowField::Saddle, p).norm(), 0, 1e-15);
  // Pure strain: lambda2 of diag(1, 1, -2)^2 = diag(1, 1, 4) is 1 (no vortex).
  EXPECT_NEAR(flow::lambda2(flow::FlowField::Saddle, p), 1.0, 1e-12);
}

TEST(ProceduralFlow, DeterministicAndRegistered) {
  const Mesh a = make({{"cells", "5000"}, {"seed", "3"}}), b = make({{"cells", "5000"}, {"seed", "3"}}), c = make({{"cells", "5000"}, {"seed", "4"}});
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.connectivity, b.connectivity);
  EXPECT_NE(a.points, c.points);
  const Dataset ds = load_dataset("flow:cells=200,field=saddle");
  ASSERT_TRUE(ds.mesh());
  EXPECT_EQ(ds.source, "cells=200,cell=tet,field=saddle,seed=1,jitter=0.3,hole=0");
  EXPECT_EQ(flow::flow_field_of_parameters(ds.source), flow::FlowField::Saddle);
  EXPECT_EQ(flow::flow_field_of_parameters("cells=3"), std::nullopt);
}

TEST(ProceduralFlow, HoleRemovesTheCellsAroundTheCentre) {
  const Mesh full = make({{"cells", "3000"}}), holed = make({{"cells", "3000"}, {"hole", "0.3"}});
  EXPECT_LT(holed.cell_count(), full.cell_count());
  EXPECT_GT(holed.cell_count(), full.cell_count() / 2);
  EXPECT_NO_THROW(holed.validate("test"));
  for (std::size_t c = 0; c < holed.cell_count(); ++c) {
    V centroid = V::Zero();
    for (auto i = holed.cell_offsets[c]; i < holed.cell_offsets[c + 1]; ++i) centroid += holed.points[std::size_t(holed.connectivity[std::size_t(i)])] / 4;
    EXPECT_GE((centroid - flow::box_centre()).norm(), 0.3);
  }
}

TEST(ProceduralFlow, BadParametersNameTheKey) {
  for (const ProceduralParams& p : std::vector<ProceduralParams>{{{"cells", "0"}}, {{"cells", "3000000"}}, {{"jitter", "0.5"}},
                                                                 {{"field", "vortex"}}, {{"cell", "wedge"}}, {{"bogus", "1"}}}) {
    try {
      make(p);
      FAIL() << p.begin()->first;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(p.begin()->first), std::string::npos) << e.what();
    }
  }
}

}  // namespace fcv::test::procedural_flow_test
