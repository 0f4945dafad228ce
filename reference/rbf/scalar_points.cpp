#include "reference/rbf/scalar_points.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace fcv::rbf {

void ScalarPoints::update_extent() {
  if (positions.empty()) return;
  bounds = {positions[0], positions[0]};
  for (const auto& p : positions) {
    bounds[0] = bounds[0].cwiseMin(p);
    bounds[1] = bounds[1].cwiseMax(p);
  }
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  range = {*lo, *hi};
}

void ScalarPoints::validate(const std::string& where) const {
  if (values.empty()) fail_input(where, "no points to encode (empty input)");
  if (positions.size() != values.size())
    fail_input(where, std::to_string(positions.size()) + " positions but " + std::to_string(values.size()) + " values");
  for (std::size_t p = 0; p < values.size(); ++p) {
    if (!positions[p].allFinite()) fail_input(where, "point " + std::to_string(p) + ": position is not finite");
    if (!std::isfinite(values[p])) fail_input(where, "point " + std::to_string(p) + ": value is not finite");
  }
}

ScalarPoints points_from_volume(const Volume& volume) {
  const Grid& g = volume.grid;
  ScalarPoints out;
  out.name = volume.name;
  out.positions.reserve(g.voxel_count());
  out.values.reserve(g.voxel_count());
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i) {
        out.positions.push_back(g.origin + Eigen::Vector3d(i, j, k).cwiseProduct(g.spacing));
        out.values.push_back(volume.at(i, j, k));
      }
  out.source_bytes = out.values.size() * byte_size(volume.source_type);
  out.update_extent();
  return out;
}

namespace {

// "V[1]" -> ("V", "1"); "V" -> ("V", "").
std::pair<std::string, std::string> split_component(const std::string& attribute) {
  const auto open = attribute.find('[');
  if (open == std::string::npos || attribute.back() != ']') return {attribute, ""};
  return {attribute.substr(0, open), attribute.substr(open + 1, attribute.size() - open - 2)};
}

std::string attribute_list(const Mesh& mesh) {
  std::string s;
  auto add = [&](const Attribute& a, const char* where) {
    s += (s.empty() ? "" : ", ") + a.name + " (" + where + (a.components > 1 ? ", " + std::to_string(a.components) + " components" : "") + ")";
  };
  for (const auto& a : mesh.point_data) add(a, "point");
  for (const auto& a : mesh.cell_data) add(a, "cell");
  return s.empty() ? "none" : s;
}

// Scalar per tuple of `a`: component c, or the magnitude for c = -1.
std::vector<double> scalar_of(const Attribute& a, int c) {
  std::vector<double> out(a.tuples());
  for (std::size_t t = 0; t < out.size(); ++t) {
    if (c >= 0) {
      out[t] = a.get(t, c);
    } else {
      double s = 0;
      for (int k = 0; k < a.components; ++k) s += a.get(t, k) * a.get(t, k);
      out[t] = std::sqrt(s);
    }
  }
  return out;
}

std::vector<Eigen::Vector3d> cell_centroids(const Mesh& mesh) {
  std::vector<Eigen::Vector3d> out;
  if (mesh.is_structured()) {
    const auto& d = mesh.structured_dims;
    auto point = [&](int i, int j, int k) { return mesh.points[(std::size_t(k) * d[1] + j) * d[0] + i]; };
    const int ci = std::max(d[0] - 1, 1), cj = std::max(d[1] - 1, 1), ck = std::max(d[2] - 1, 1);
    for (int k = 0; k < ck; ++k)
      for (int j = 0; j < cj; ++j)
        for (int i = 0; i < ci; ++i) {
          Eigen::Vector3d sum = Eigen::Vector3d::Zero();
          int n = 0;
          for (int dk = 0; dk < (d[2] > 1 ? 2 : 1); ++dk)
            for (int dj = 0; dj < (d[1] > 1 ? 2 : 1); ++dj)
              for (int di = 0; di < (d[0] > 1 ? 2 : 1); ++di, ++n) sum += point(i + di, j + dj, k + dk);
          out.push_back(sum / n);
        }
    return out;
  }
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    const auto begin = mesh.cell_offsets[c], end = mesh.cell_offsets[c + 1];
    for (auto i = begin; i < end; ++i) sum += mesh.points[std::size_t(mesh.connectivity[std::size_t(i)])];
    out.push_back(end > begin ? Eigen::Vector3d(sum / double(end - begin)) : sum);
  }
  return out;
}

}  // namespace

ScalarPoints points_from_mesh(const Mesh& mesh, const std::string& attribute, const std::string& where) {
  auto [name, component] = split_component(attribute);
  const Attribute* a = nullptr;
  bool cell = false;
  if (name.empty()) {
    for (const auto& p : mesh.point_data)
      if (p.components == 1) {
        a = &p;
        break;
      }
    if (!a) fail_input(where, "no one-component point attribute to encode; choose one with --attribute (available: " + attribute_list(mesh) + ")");
  } else {
    a = mesh.find_point_attribute(name);
    if (!a && (a = mesh.find_cell_attribute(name))) cell = true;
    if (!a) fail_input(where, "no attribute \"" + name + "\" (available: " + attribute_list(mesh) + ")");
  }

  int c = 0;
  if (!component.empty()) {
    if (component == "magnitude") {
      c = -1;
    } else {
      char* end = nullptr;
      const long v = std::strtol(component.c_str(), &end, 10);
      if (*end || v < 0 || v >= a->components)
        fail_input(where, "attribute " + a->name + ": component \"" + component + "\" is not 'magnitude' or an index below " + std::to_string(a->components));
      c = int(v);
    }
  } else if (a->components != 1) {
    fail_input(where, "attribute " + a->name + " has " + std::to_string(a->components) + " components: name one, e.g. " + a->name + "[0] or " + a->name + "[magnitude]");
  }

  ScalarPoints out;
  out.name = mesh.name + ":" + a->name + (component.empty() ? "" : "[" + component + "]");
  out.values = scalar_of(*a, c);
  out.positions = cell ? cell_centroids(mesh) : mesh.points;
  if (out.positions.size() != out.values.size())
    fail_input(where, "attribute " + a->name + ": " + std::to_string(out.values.size()) + " tuples for " + std::to_string(out.positions.size()) + (cell ? " cells" : " points"));
  out.source_bytes = out.values.size() * sizeof(float) + mesh.points.size() * 3 * sizeof(float) +
                     mesh.connectivity.size() * sizeof(std::int32_t);
  out.update_extent();
  return out;
}

ScalarPoints points_from_dataset(const Dataset& dataset, const std::string& attribute) {
  ScalarPoints out;
  if (const auto* v = dataset.volume()) {
    if (!attribute.empty()) fail_input(dataset.name, "--attribute applies to meshes; this data set is a scalar volume");
    out = points_from_volume(*v);
  } else if (const auto* m = dataset.mesh()) {
    out = points_from_mesh(*m, attribute, dataset.name);
  } else {
    fail_input(dataset.name, std::string("cannot RBF-encode a data set of kind '") + dataset.kind() + "': expected a scalar volume or a mesh");
  }
  if (out.name.empty() || out.name[0] == ':') out.name = dataset.name + out.name;
  out.validate(dataset.name);
  return out;
}

void sort_canonically(ScalarPoints& points) {
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  auto key = [&](std::size_t p) {
    const auto& x = points.positions[p];
    return std::array<double, 4>{x.x(), x.y(), x.z(), points.values[p]};
  };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  std::vector<Eigen::Vector3d> positions(order.size());
  std::vector<double> values(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    positions[i] = points.positions[order[i]];
    values[i] = points.values[order[i]];
  }
  points.positions = std::move(positions);
  points.values = std::move(values);
}

}  // namespace fcv::rbf
