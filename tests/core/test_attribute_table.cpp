// A mesh's attributes as a table (core/attribute_table.h): rows per point or per cell, point data
// averaged over a cell's points, vectors as components and magnitude, checked by hand.
#include "core/attribute_table.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fcv {
namespace {

// Two tetrahedra sharing a face; "T" at the points (= point index), "V" a 3-vector at the
// points, "id" at the cells.
Mesh two_tetrahedra() {
  Mesh m;
  m.name = "two";
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  m.cell_types = {CellType::Tetra, CellType::Tetra};
  m.connectivity = {0, 1, 2, 3, 1, 2, 3, 4};
  m.cell_offsets = {0, 4, 8};
  m.point_data.push_back({"T", 1, {0, 1, 2, 3, 4}});
  m.point_data.push_back({"V", 3, {3, 4, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 8}});
  m.cell_data.push_back({"id", 1, {10, 20}});
  m.validate("two");
  return m;
}

const Column& column(const Table& t, const std::string& name) {
  const Column* c = t.find(name);
  EXPECT_NE(c, nullptr) << name;
  static const Column none;
  return c ? *c : none;
}

TEST(AttributeTable, CellsAverageTheirPointsAndKeepTheirOwnAttributes) {
  const Table t = attribute_table(two_tetrahedra(), AttributeSite::Cells);
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_DOUBLE_EQ(column(t, "T").values[0], (0 + 1 + 2 + 3) / 4.0);
  EXPECT_DOUBLE_EQ(column(t, "T").values[1], (1 + 2 + 3 + 4) / 4.0);
  EXPECT_DOUBLE_EQ(column(t, "x").values[1], (1 + 0 + 0 + 1) / 4.0);  // the centroid
  EXPECT_DOUBLE_EQ(column(t, "V[0]").values[0], 3 / 4.0);
  EXPECT_DOUBLE_EQ(column(t, "V[1]").values[0], 4 / 4.0);
  EXPECT_DOUBLE_EQ(column(t, "|V|").values[0], std::hypot(0.75, 1.0));  // of the mean vector
  EXPECT_DOUBLE_EQ(column(t, "V[2]").values[1], 8 / 4.0);
  EXPECT_EQ(column(t, "id").values, (std::vector<double>{10, 20}));
}

TEST(AttributeTable, PointsKeepTheirValuesAndLeaveCellAttributesOut) {
  const Table t = attribute_table(two_tetrahedra(), AttributeSite::Points);
  ASSERT_EQ(t.rows(), 5u);
  EXPECT_EQ(column(t, "T").values, (std::vector<double>{0, 1, 2, 3, 4}));
  EXPECT_DOUBLE_EQ(column(t, "|V|").values[0], 5.0);
  EXPECT_EQ(t.find("id"), nullptr);
  // x, y, z, T, V[0..2], |V|
  EXPECT_EQ(t.columns.size(), 8u);
}

TEST(AttributeTable, CurvilinearGridsHaveTheirImpliedHexahedra) {
  Mesh m;
  m.name = "grid";
  m.structured_dims = {3, 2, 2};  // 2 x 1 x 1 cells
  std::vector<double> s;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 3; ++i) {
        m.points.push_back({double(i), double(j), double(k)});
        s.push_back(double(i));
      }
  m.point_data.push_back({"s", 1, s});
  const Table t = attribute_table(m, AttributeSite::Cells);
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_DOUBLE_EQ(column(t, "s").values[0], 0.5);  // corners at i = 0 and 1
  EXPECT_DOUBLE_EQ(column(t, "s").values[1], 1.5);
  EXPECT_DOUBLE_EQ(column(t, "z").values[1], 0.5);
}

}  // namespace
}  // namespace fcv
