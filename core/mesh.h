// Meshes with named attributes: unstructured grids (tetrahedra, hexahedra, ...) and
// curvilinear (structured) grids, each with any number of point and cell attributes.
#pragma once
#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace fcv {

// Cell type codes are VTK's, so that files round-trip without a table.
enum class CellType : std::uint8_t {
  Vertex = 1, Line = 3, Triangle = 5, Polygon = 7, Quad = 9,
  Tetra = 10, Voxel = 11, Hexahedron = 12, Wedge = 13, Pyramid = 14,
};
// Number of points of a fixed-size cell type; 0 for variable-size types (polygon).
int points_per_cell(CellType t);
const char* to_string(CellType t);

struct Attribute {
  std::string name;
  int components = 1;
  std::vector<double> values;  // tuple-major: values[tuple * components + c]

  std::size_t tuples() const { return components > 0 ? values.size() / std::size_t(components) : 0; }
  double get(std::size_t tuple, int c = 0) const { return values[tuple * std::size_t(components) + std::size_t(c)]; }
  // Range of one component, or of the tuple's Euclidean magnitude for component = -1.
  std::array<double, 2> range(int component = 0) const;
};

struct Mesh {
  std::string name;
  std::vector<Eigen::Vector3d> points;
  // Non-zero for a curvilinear grid: points are then x-fastest on dims, and hexahedral cells
  // are implied (cell arrays below are empty).
  std::array<int, 3> structured_dims{0, 0, 0};
  std::vector<CellType> cell_types;
  std::vector<std::int64_t> cell_offsets{0};  // cell c has points connectivity[offsets[c] .. offsets[c+1])
  std::vector<std::int64_t> connectivity;
  std::vector<Attribute> point_data;
  std::vector<Attribute> cell_data;

  bool is_structured() const { return structured_dims[0] > 0; }
  std::size_t cell_count() const;
  const Attribute* find_point_attribute(const std::string& name) const;
  const Attribute* find_cell_attribute(const std::string& name) const;
  // Axis-aligned bounds of the points: {min, max}.
  std::array<Eigen::Vector3d, 2> bounds() const;
  // Throws InputError naming `where` if a connectivity index is outside [0, points),
  // offsets are not monotone, a cell has the wrong point count for its type, or an
  // attribute's tuple count does not match points/cells, or a value is NaN/Inf.
  void validate(const std::string& where) const;
  std::size_t bytes() const;
};

}  // namespace fcv
