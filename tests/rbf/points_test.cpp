// Extraction of scalar points from fcv's data types.
#include "core/error.h"
#include "reference/rbf/scalar_points.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace fcv::rbf {
namespace {

using ::testing::HasSubstr;

TEST(RbfPoints, VolumeVoxelsSitAtOriginPlusIndexTimesSpacing) {
  Volume v;
  v.name = "vol";
  v.grid.dims = {3, 2, 2};
  v.grid.spacing = {0.5, 2.0, 1.0};
  v.grid.origin = {10, 20, 30};
  v.source_type = ValueType::UInt16;
  for (int i = 0; i < 12; ++i) v.values.push_back(float(i * 3));
  const ScalarPoints p = points_from_volume(v);
  ASSERT_EQ(p.size(), 12u);
  EXPECT_EQ(p.positions[v.grid.index(2, 1, 1)], Eigen::Vector3d(11, 22, 31));
  EXPECT_EQ(p.values[v.grid.index(2, 1, 1)], v.at(2, 1, 1));
  EXPECT_EQ(p.bounds[0], Eigen::Vector3d(10, 20, 30));
  EXPECT_EQ(p.bounds[1], Eigen::Vector3d(11, 22, 31));
  EXPECT_EQ(p.range[0], 0);
  EXPECT_EQ(p.range[1], 33);
  EXPECT_EQ(p.source_bytes, 24u);  // 12 voxels of uint16
}

Mesh two_tetrahedra() {
  Mesh m;
  m.name = "tets";
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  m.cell_types = {CellType::Tetra, CellType::Tetra};
  m.cell_offsets = {0, 4, 8};
  m.connectivity = {0, 1, 2, 3, 1, 2, 3, 4};
  m.point_data.push_back({"Temp", 1, {1, 2, 3, 4, 5}});
  m.point_data.push_back({"V", 3, {1, 0, 0, 0, 2, 0, 0, 0, 3, 3, 4, 0, 0, 0, 0}});
  m.cell_data.push_back({"Pres", 1, {7, 9}});
  return m;
}

TEST(RbfPoints, MeshPointAndCellAttributes) {
  const Mesh m = two_tetrahedra();
  const ScalarPoints temp = points_from_mesh(m, "Temp", "tets.vtk");
  EXPECT_EQ(temp.name, "tets:Temp");
  EXPECT_EQ(temp.positions, m.points);
  EXPECT_EQ(temp.values, (std::vector<double>{1, 2, 3, 4, 5}));
  EXPECT_EQ(points_from_mesh(m, "", "tets.vtk").values, temp.values);  // first scalar point attribute

  const ScalarPoints pres = points_from_mesh(m, "Pres", "tets.vtk");
  ASSERT_EQ(pres.size(), 2u);
  EXPECT_TRUE(pres.positions[0].isApprox(Eigen::Vector3d(0.25, 0.25, 0.25)));  // cell centroids
  EXPECT_TRUE(pres.positions[1].isApprox(Eigen::Vector3d(0.5, 0.5, 0.5)));
  EXPECT_EQ(pres.values, (std::vector<double>{7, 9}));

  EXPECT_EQ(points_from_mesh(m, "V[1]", "tets.vtk").values, (std::vector<double>{0, 2, 0, 4, 0}));
  EXPECT_EQ(points_from_mesh(m, "V[magnitude]", "tets.vtk").values, (std::vector<double>{1, 2, 3, 5, 0}));
}

TEST(RbfPoints, MissingOrAmbiguousAttributesAreClearErrors) {
  const Mesh m = two_tetrahedra();
  auto error = [&](const std::string& a) {
    try {
      points_from_mesh(m, a, "tets.vtk");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_THAT(error("Density"), HasSubstr("tets.vtk: no attribute \"Density\" (available: Temp (point), V (point, 3 components), Pres (cell))"));
  EXPECT_THAT(error("V"), HasSubstr("V has 3 components: name one, e.g. V[0] or V[magnitude]"));
  EXPECT_THAT(error("V[3]"), HasSubstr("component \"3\""));
}

TEST(RbfPoints, CurvilinearCellCentroids) {
  Mesh m;
  m.name = "curvi";
  m.structured_dims = {2, 2, 2};
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) m.points.emplace_back(i * 2.0 + j * 0.5, j, k * 3.0);
  m.point_data.push_back({"density", 1, {1, 2, 3, 4, 5, 6, 7, 8}});
  m.cell_data.push_back({"q", 1, {42}});
  const ScalarPoints q = points_from_mesh(m, "q", "curvi");
  ASSERT_EQ(q.size(), 1u);
  EXPECT_TRUE(q.positions[0].isApprox(Eigen::Vector3d(1.25, 0.5, 1.5)));
  const ScalarPoints d = points_from_mesh(m, "density", "curvi");
  EXPECT_EQ(d.size(), 8u);
  EXPECT_EQ(d.range[1], 8);
}

TEST(RbfPoints, CanonicalOrderIsIndependentOfTheInputOrder) {
  ScalarPoints a;
  a.positions = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 1}};
  a.values = {1, 2, 4, 3};
  ScalarPoints b;
  b.positions = {a.positions[3], a.positions[1], a.positions[0], a.positions[2]};
  b.values = {a.values[3], a.values[1], a.values[0], a.values[2]};
  sort_canonically(a);
  sort_canonically(b);
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.values, b.values);
  EXPECT_EQ(a.values, (std::vector<double>{3, 4, 2, 1}));
}

}  // namespace
}  // namespace fcv::rbf
