// A mesh's attributes as a table (attribute_table.h).
#include "core/attribute_table.h"

#include <cmath>

namespace fcv {

namespace {

// The point indices of every cell: the connectivity, or a curvilinear grid's implied hexahedra.
std::vector<std::vector<std::int64_t>> cell_points(const Mesh& m) {
  std::vector<std::vector<std::int64_t>> cells(m.cell_count());
  if (m.is_structured()) {
    const auto& d = m.structured_dims;
    const auto index = [&](int i, int j, int k) { return std::int64_t(i) + std::int64_t(d[0]) * (j + std::int64_t(d[1]) * k); };
    const int ci = std::max(d[0] - 1, 1), cj = std::max(d[1] - 1, 1), ck = std::max(d[2] - 1, 1);
    std::size_t c = 0;
    for (int k = 0; k < ck; ++k)
      for (int j = 0; j < cj; ++j)
        for (int i = 0; i < ci; ++i, ++c)
          for (int dk = 0; dk < 2; ++dk)
            for (int dj = 0; dj < 2; ++dj)
              for (int di = 0; di < 2; ++di)
                cells[c].push_back(index(std::min(i + di, d[0] - 1), std::min(j + dj, d[1] - 1), std::min(k + dk, d[2] - 1)));
    return cells;
  }
  for (std::size_t c = 0; c < cells.size(); ++c)
    cells[c].assign(m.connectivity.begin() + m.cell_offsets[c], m.connectivity.begin() + m.cell_offsets[c + 1]);
  return cells;
}

Column numeric_column(const std::string& name, std::vector<double> values) {
  Column c;
  c.name = name;
  c.values = std::move(values);
  return c;
}

// The attribute's columns (components and magnitude), one value per row of `rows`: a row is the
// list of tuples whose mean it takes (one tuple per point or cell, a cell's points when averaged).
void append_attribute(Table& t, const Attribute& a, const std::vector<std::vector<std::int64_t>>& rows) {
  const int k = a.components;
  std::vector<std::vector<double>> comps(std::size_t(k), std::vector<double>(rows.size(), 0.0));
  std::vector<double> magnitude(rows.size(), 0.0);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    double sq = 0;
    for (int c = 0; c < k; ++c) {
      double sum = 0;
      for (std::int64_t tuple : rows[r]) sum += a.get(std::size_t(tuple), c);
      const double mean = rows[r].empty() ? std::nan("") : sum / double(rows[r].size());
      comps[std::size_t(c)][r] = mean;
      sq += mean * mean;
    }
    magnitude[r] = std::sqrt(sq);
  }
  if (k == 1) {
    t.columns.push_back(numeric_column(a.name, std::move(comps[0])));
    return;
  }
  for (int c = 0; c < k; ++c) t.columns.push_back(numeric_column(a.name + "[" + std::to_string(c) + "]", std::move(comps[std::size_t(c)])));
  t.columns.push_back(numeric_column("|" + a.name + "|", std::move(magnitude)));
}

}  // namespace

Table attribute_table(const Mesh& mesh, AttributeSite site) {
  Table t;
  t.name = mesh.name + (site == AttributeSite::Cells ? " (cells)" : " (points)");
  std::vector<std::vector<std::int64_t>> own, points_of_row;
  if (site == AttributeSite::Points) {
    own.resize(mesh.points.size());
    for (std::size_t p = 0; p < own.size(); ++p) own[p] = {std::int64_t(p)};
    points_of_row = own;
  } else {
    points_of_row = cell_points(mesh);
    own.resize(points_of_row.size());
    for (std::size_t c = 0; c < own.size(); ++c) own[c] = {std::int64_t(c)};
  }
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> v(points_of_row.size(), 0.0);
    for (std::size_t r = 0; r < v.size(); ++r) {
      for (std::int64_t p : points_of_row[r]) v[r] += mesh.points[std::size_t(p)][axis];
      v[r] = points_of_row[r].empty() ? std::nan("") : v[r] / double(points_of_row[r].size());
    }
    t.columns.push_back(numeric_column(std::string(1, char('x' + axis)), std::move(v)));
  }
  for (const Attribute& a : mesh.point_data) append_attribute(t, a, points_of_row);
  if (site == AttributeSite::Cells)
    for (const Attribute& a : mesh.cell_data) append_attribute(t, a, own);
  return t;
}

}  // namespace fcv
