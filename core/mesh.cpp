#include "core/mesh.h"

#include "core/error.h"

#include <cmath>
#include <limits>

namespace fcv {

int points_per_cell(CellType t) {
  switch (t) {
    case CellType::Vertex: return 1;
    case CellType::Line: return 2;
    case CellType::Triangle: return 3;
    case CellType::Quad: return 4;
    case CellType::Tetra: return 4;
    case CellType::Voxel: return 8;
    case CellType::Hexahedron: return 8;
    case CellType::Wedge: return 6;
    case CellType::Pyramid: return 5;
    case CellType::Polygon: return 0;
  }
  return 0;
}

const char* to_string(CellType t) {
  switch (t) {
    case CellType::Vertex: return "vertex";
    case CellType::Line: return "line";
    case CellType::Triangle: return "triangle";
    case CellType::Polygon: return "polygon";
    case CellType::Quad: return "quad";
    case CellType::Tetra: return "tetra";
    case CellType::Voxel: return "voxel";
    case CellType::Hexahedron: return "hexahedron";
    case CellType::Wedge: return "wedge";
    case CellType::Pyramid: return "pyramid";
  }
  return "?";
}

std::array<double, 2> Attribute::range(int component) const {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  const std::size_t n = tuples();
  for (std::size_t t = 0; t < n; ++t) {
    double v;
    if (component < 0) {
      double s = 0;
      for (int c = 0; c < components; ++c) s += get(t, c) * get(t, c);
      v = std::sqrt(s);
    } else {
      v = get(t, component);
    }
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (n == 0) return {0, 0};
  return {lo, hi};
}

std::size_t Mesh::cell_count() const {
  if (is_structured()) {
    std::size_t n = 1;
    for (int d : structured_dims) n *= std::size_t(std::max(d - 1, 1));
    return n;
  }
  return cell_types.size();
}

static const Attribute* find_in(const std::vector<Attribute>& list, const std::string& name) {
  for (const auto& a : list)
    if (a.name == name) return &a;
  return nullptr;
}
const Attribute* Mesh::find_point_attribute(const std::string& name) const { return find_in(point_data, name); }
const Attribute* Mesh::find_cell_attribute(const std::string& name) const { return find_in(cell_data, name); }

std::array<Eigen::Vector3d, 2> Mesh::bounds() const {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (points.empty()) lo = hi = Eigen::Vector3d::Zero();
  return {lo, hi};
}

static void validate_attribute(const Attribute& a, std::size_t expected, const char* kind, const std::string& where) {
  if (a.components <= 0) fail_input(where, std::string(kind) + " attribute '" + a.name + "' has no components");
  if (a.values.size() != expected * std::size_t(a.components))
    fail_input(where, std::string(kind) + " attribute '" + a.name + "' has " + std::to_string(a.tuples()) +
                          " tuples, expected " + std::to_string(expected));
  std::size_t bad = 0, first = 0;
  for (std::size_t i = 0; i < a.values.size(); ++i) {
    if (!std::isfinite(a.values[i])) {
      if (bad++ == 0) first = i;
    }
  }
  if (bad)
    fail_input(where, std::string(kind) + " attribute '" + a.name + "' has " + std::to_string(bad) +
                          " NaN/Inf values, the first at tuple " + std::to_string(first / std::size_t(a.components)));
}

void Mesh::validate(const std::string& where) const {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite()) fail_input(where, "point " + std::to_string(i) + " has a NaN/Inf coordinate");
  if (is_structured()) {
    const std::size_t n = std::size_t(structured_dims[0]) * structured_dims[1] * structured_dims[2];
    if (n != points.size())
      fail_input(where, "structured grid of " + std::to_string(structured_dims[0]) + "x" + std::to_string(structured_dims[1]) +
                            "x" + std::to_string(structured_dims[2]) + " has " + std::to_string(points.size()) + " points");
  } else {
    if (cell_offsets.size() != cell_types.size() + 1)
      fail_input(where, "cell offsets (" + std::to_string(cell_offsets.size()) + ") do not match cell count + 1 (" +
                            std::to_string(cell_types.size() + 1) + ")");
    for (std::size_t c = 0; c < cell_types.size(); ++c) {
      const auto b = cell_offsets[c], e = cell_offsets[c + 1];
      if (b < 0 || e < b || e > std::int64_t(connectivity.size()))
        fail_input(where, "cell " + std::to_string(c) + " has invalid offsets");
      const int n = points_per_cell(cell_types[c]);
      if (n > 0 && e - b != n)
        fail_input(where, "cell " + std::to_string(c) + " (" + to_string(cell_types[c]) + ") has " + std::to_string(e - b) +
                              " points, expected " + std::to_string(n));
      for (auto i = b; i < e; ++i) {
        if (connectivity[i] < 0 || connectivity[i] >= std::int64_t(points.size()))
          fail_input(where, "cell " + std::to_string(c) + " refers to point " + std::to_string(connectivity[i]) +
                                ", outside [0, " + std::to_string(points.size()) + ")");
      }
    }
  }
  for (const auto& a : point_data) validate_attribute(a, points.size(), "point", where);
  for (const auto& a : cell_data) validate_attribute(a, cell_count(), "cell", where);
}

std::size_t Mesh::bytes() const {
  std::size_t b = points.size() * sizeof(Eigen::Vector3d) + cell_types.size() + cell_offsets.size() * 8 + connectivity.size() * 8;
  for (const auto& a : point_data) b += a.values.size() * 8;
  for (const auto& a : cell_data) b += a.values.size() * 8;
  return b;
}

}  // namespace fcv
