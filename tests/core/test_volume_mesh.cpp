// Grids, volumes, label volumes and meshes (core/grid.h, core/volume.h, core/mesh.h): the
// centred world frame, threshold segmentation, label conversion and mesh validation.
#include "core/dataset.h"
#include "core/error.h"
#include "core/grid.h"
#include "core/mesh.h"
#include "core/volume.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace fcv;
using ::testing::HasSubstr;

TEST(Grid, CentredFrameAndIndexing) {
  Grid g;
  g.dims = {5, 3, 2};
  g.spacing = {0.5, 2, 4};
  EXPECT_EQ(g.voxel_count(), 30u);
  EXPECT_EQ(g.index(0, 0, 0), 0u);
  EXPECT_EQ(g.index(1, 0, 0), 1u);  // x fastest
  EXPECT_EQ(g.index(0, 1, 0), 5u);
  EXPECT_EQ(g.index(4, 2, 1), 29u);
  EXPECT_EQ(g.extent(), Eigen::Vector3d(2, 4, 4));
  EXPECT_DOUBLE_EQ(g.bounding_radius(), 3);  // 0.5 * |(2, 4, 4)|
  // The box centre is the origin; corners at -extent/2 and +extent/2.
  EXPECT_EQ(g.index_to_centred({0, 0, 0}), Eigen::Vector3d(-1, -2, -2));
  EXPECT_EQ(g.index_to_centred({4, 2, 1}), Eigen::Vector3d(1, 2, 2));
  EXPECT_EQ(g.index_to_centred({2, 1, 0.5}), Eigen::Vector3d(0, 0, 0));
  const Eigen::Vector3d p(0.3, -1.7, 1.25);
  EXPECT_NEAR((g.index_to_centred(g.centred_to_index(p)) - p).norm(), 0, 1e-15);
  EXPECT_TRUE(g.contains(4, 2, 1));
  EXPECT_FALSE(g.contains(5, 0, 0));
  EXPECT_FALSE(g.contains(0, -1, 0));
}

TEST(Volume, RangeAndThresholdLabels) {
  Volume v;
  v.grid.dims = {6, 1, 1};
  v.values = {-1, 0, 5, 10, 10.5f, 300};
  v.update_range();
  EXPECT_EQ(v.range, (std::array<double, 2>{-1, 300}));
  EXPECT_EQ(v.bytes(), 24u);
  // First matching range wins; bounds inclusive.
  const LabelVolume l = threshold_labels(v, {{0, 10}, {10, 20}, {-5, 1000}});
  EXPECT_EQ(l.labels, (std::vector<std::uint16_t>{3, 1, 1, 1, 2, 3}));
  EXPECT_TRUE(l.grid.same_shape(v.grid));
  const auto h = l.histogram();
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ(h[0], (std::pair<std::uint16_t, std::size_t>{1, 3}));
  EXPECT_EQ(h[2], (std::pair<std::uint16_t, std::size_t>{3, 2}));
  EXPECT_EQ(threshold_labels(v, {{100, 200}}).labels, (std::vector<std::uint16_t>(6, 0)));
  Volume empty;
  empty.update_range();
  EXPECT_EQ(empty.range, (std::array<double, 2>{0, 0}));
}

TEST(Volume, ToLabelsAcceptsIntegralValuesOnly) {
  Volume v;
  v.grid.dims = {4, 1, 1};
  v.values = {0, 1, 65535, 7};
  EXPECT_EQ(to_labels(v, "l.nhdr").labels, (std::vector<std::uint16_t>{0, 1, 65535, 7}));
  for (float bad : {-1.0f, 0.5f, 65536.0f, std::numeric_limits<float>::quiet_NaN()}) {
    v.values[3] = bad;
    try {
      to_labels(v, "l.nhdr");
      ADD_FAILURE() << "expected an InputError for " << bad;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("l.nhdr"));
      EXPECT_THAT(e.what(), HasSubstr("voxel 3"));
    }
  }
}

TEST(ValueTypes, SizesAndNames) {
  EXPECT_EQ(byte_size(ValueType::UInt8), 1u);
  EXPECT_EQ(byte_size(ValueType::Int16), 2u);
  EXPECT_EQ(byte_size(ValueType::Float32), 4u);
  EXPECT_EQ(byte_size(ValueType::Float64), 8u);
  EXPECT_STREQ(to_string(ValueType::UInt16), "uint16");
  EXPECT_TRUE(is_floating(ValueType::Float64));
  EXPECT_FALSE(is_floating(ValueType::Int32));
}

namespace {

// Two tetrahedra sharing a face.
Mesh two_tets() {
  Mesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  m.cell_types = {CellType::Tetra, CellType::Tetra};
  m.cell_offsets = {0, 4, 8};
  m.connectivity = {0, 1, 2, 3, 1, 2, 3, 4};
  m.point_data.push_back({"velocity", 3, std::vector<double>(15, 1.0)});
  m.cell_data.push_back({"pressure", 1, {2.0, -3.0}});
  return m;
}

std::string validate_error(const Mesh& m) {
  try {
    m.validate("mesh.vtu");
  } catch (const InputError& e) {
    return e.what();
  }
  return "valid";
}

}  // namespace

TEST(Mesh, ValidMeshAndAccessors) {
  const Mesh m = two_tets();
  EXPECT_EQ(validate_error(m), "valid");
  EXPECT_EQ(m.cell_count(), 2u);
  EXPECT_FALSE(m.is_structured());
  ASSERT_NE(m.find_cell_attribute("pressure"), nullptr);
  EXPECT_EQ(m.find_point_attribute("pressure"), nullptr);
  EXPECT_EQ(m.find_cell_attribute("pressure")->range(), (std::array<double, 2>{-3, 2}));
  EXPECT_NEAR(m.find_point_attribute("velocity")->range(-1)[1], std::sqrt(3.0), 1e-15);  // magnitude
  const auto b = m.bounds();
  EXPECT_EQ(b[0], Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(b[1], Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(points_per_cell(CellType::Hexahedron), 8);
  EXPECT_EQ(points_per_cell(CellType::Polygon), 0);
  const Dataset ds{"x", "vtk-xml", "x.vtu", m};
  EXPECT_STREQ(ds.kind(), "mesh");
}

TEST(Mesh, StructuredGridCellCount) {
  Mesh m;
  m.structured_dims = {4, 3, 2};
  m.points.resize(24, Eigen::Vector3d::Zero());
  m.cell_data.push_back({"q", 1, std::vector<double>(6, 0.0)});
  EXPECT_TRUE(m.is_structured());
  EXPECT_EQ(m.cell_count(), 6u);
  EXPECT_EQ(validate_error(m), "valid");
  const Dataset ds{"x", "plot3d", "x.xyz", m};
  EXPECT_STREQ(ds.kind(), "curvilinear");
  m.points.pop_back();
  EXPECT_THAT(validate_error(m), HasSubstr("has 23 points"));
}

TEST(Mesh, ValidationErrors) {
  Mesh m = two_tets();
  m.connectivity[5] = 9;
  EXPECT_THAT(validate_error(m), HasSubstr("cell 1 refers to point 9"));
  m = two_tets();
  m.connectivity[0] = -1;
  EXPECT_THAT(validate_error(m), HasSubstr("cell 0 refers to point -1"));
  m = two_tets();
  m.cell_offsets = {0, 3, 8};
  EXPECT_THAT(validate_error(m), HasSubstr("cell 0 (tetra) has 3 points, expected 4"));
  m = two_tets();
  m.cell_offsets = {0, 4, 12};
  EXPECT_THAT(validate_error(m), HasSubstr("cell 1 has invalid offsets"));
  m = two_tets();
  m.cell_offsets = {-4, 4, 8};  // a negative first offset must not index before connectivity
  EXPECT_THAT(validate_error(m), HasSubstr("cell 0 has invalid offsets"));
  m = two_tets();
  m.cell_offsets = {0, 4};
  EXPECT_THAT(validate_error(m), HasSubstr("cell offsets"));
  m = two_tets();
  m.cell_data[0].values.push_back(1);
  EXPECT_THAT(validate_error(m), HasSubstr("cell attribute 'pressure' has 3 tuples, expected 2"));
  m = two_tets();
  m.point_data[0].values[7] = std::numeric_limits<double>::infinity();
  EXPECT_THAT(validate_error(m), HasSubstr("point attribute 'velocity' has 1 NaN/Inf values, the first at tuple 2"));
  m = two_tets();
  m.points[3].y() = std::nan("");
  EXPECT_THAT(validate_error(m), HasSubstr("point 3 has a NaN/Inf coordinate"));
  EXPECT_THAT(validate_error(m), HasSubstr("mesh.vtu"));
}
