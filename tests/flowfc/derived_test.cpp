// Derived attributes (reference/flowfc/derived.h) against the procedural flow's analytic fields:
// exact for linear fields (rotation: vorticity 2 omega z^ and lambda2 = -omega^2 at every point;
// temperature: gradient (10, 5, 2)) on jittered tetrahedra and non-planar hexahedra; first order
// for the ABC flow (a stated bound at the interior points); and the bad requests.
#include "core/attribute_table.h"
#include "core/error.h"
#include "datasets/flow_fields.h"
#include "datasets/procedural_meshes.h"
#include "reference/flowfc/derived.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fcv::test::derived_test {

using V = Eigen::Vector3d;

Mesh flow(const ProceduralParams& p) { return make_procedural_flow(p, "test", nullptr); }

TEST(FlowDerived, LinearFieldsAreExactOnTetsAndHexes) {
  for (const char* cell : {"tet", "hex"}) {
    Mesh m = flow({{"cells", cell == std::string("tet") ? "1500" : "250"}, {"cell", cell}, {"jitter", "0.4"}, {"seed", "6"}});
    flowfc::add_derived_attributes(m, {"vorticity(velocity)", "lambda2(velocity)", "gradient(temperature)"}, "s.json: derived", 2);
    const Attribute* w = m.find_point_attribute("vorticity");
    const Attribute* l2 = m.find_point_attribute("lambda2");
    const Attribute* gt = m.find_point_attribute("grad temperature");
    ASSERT_TRUE(w && l2 && gt);
    double worst = 0;
    for (std::size_t p = 0; p < m.points.size(); ++p) {
      worst = std::max(worst, (V(w->get(p, 0), w->get(p, 1), w->get(p, 2)) - V(0, 0, 2 * flow::kRotationRate)).norm());
      worst = std::max(worst, std::abs(l2->get(p) + flow::kRotationRate * flow::kRotationRate));
      worst = std::max(worst, (V(gt->get(p, 0), gt->get(p, 1), gt->get(p, 2)) - flow::temperature_gradient()).norm() / 10);
    }
    EXPECT_LT(worst, 1e-9) << cell;
  }
}

TEST(FlowDerived, AbcVorticityIsFirstOrder) {
  // h = 1/8; the ABC velocity's second derivatives are <= k^2 |v| ~ 10 * 1.6: a first-order
  // gradient errs by about h k^2 at the boundary and less inside. Bound at interior points: 0.5
  // (of |omega| = k |v| up to ~5), and it must shrink when h halves.
  double error[2];
  for (int level = 0; level < 2; ++level) {
    Mesh m = flow({{"cells", level == 0 ? "6144" : "49152"}, {"field", "abc"}, {"jitter", "0.3"}});
    flowfc::add_derived_attributes(m, {"vorticity(velocity)"}, "test", 0);
    const Attribute* w = m.find_point_attribute("vorticity");
    error[level] = 0;
    for (std::size_t p = 0; p < m.points.size(); ++p) {
      const V x = m.points[p];
      if ((x - flow::box_lo()).minCoeff() < 0.2 || (flow::box_hi() - x).minCoeff() < 0.2) continue;
      error[level] = std::max(error[level], (V(w->get(p, 0), w->get(p, 1), w->get(p, 2)) - flow::vorticity(flow::FlowField::Abc, x)).norm());
    }
  }
  EXPECT_LT(error[0], 0.5);
  EXPECT_LT(error[1], 0.7 * error[0]);
}

TEST(FlowDerived, MagnitudesAppearInTheCellTable) {
  Mesh m = flow({{"cells", "200"}});
  flowfc::add_derived_attributes(m, {"vorticity(velocity)", "gradient(pressure)"}, "test", 1);
  const Table t = attribute_table(m, AttributeSite::Cells);
  bool vorticity = false, grad = false;
  for (const auto& c : t.columns) {
    vorticity = vorticity || c.name == "|vorticity|";
    grad = grad || c.name == "|grad pressure|";
  }
  EXPECT_TRUE(vorticity && grad);
}

TEST(FlowDerived, SameAtOneAndTwoThreads) {
  const Mesh m = flow({{"cells", "3000"}, {"field", "abc"}});
  EXPECT_EQ(flowfc::point_gradients(m, *m.find_point_attribute("velocity"), 1),
            flowfc::point_gradients(m, *m.find_point_attribute("velocity"), 2));
}

TEST(FlowDerived, BadRequestsNameTheField) {
  for (const char* bad : {"curl(velocity)", "vorticity(pressure)", "gradient(velocity)", "gradient(nope)", "lambda2", "gradient()"}) {
    Mesh m = flow({{"cells", "100"}});
    try {
      flowfc::add_derived_attributes(m, {bad}, "s.json: derived", 1);
      FAIL() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("s.json: derived[0]"), std::string::npos) << e.what();
    }
  }
  Mesh m = flow({{"cells", "100"}});
  EXPECT_THROW(flowfc::add_derived_attributes(m, {"lambda2(velocity)", "lambda2(velocity)"}, "s", 1), InputError);  // twice
}

}  // namespace fcv::test::derived_test
