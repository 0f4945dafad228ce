// Derived attributes (derived.h; thesis §4.1, TECHNIQUES.md §3): point gradients as the
// volume-weighted mean of the per-tetrahedron linear gradients around each point, and from the
// velocity gradient the vorticity and lambda2 (datasets/flow_fields.h: the formulas shared with
// the analytic answers).
#include "reference/flowfc/derived.h"

#include "core/error.h"
#include "core/parallel.h"
#include "datasets/flow_fields.h"
#include "reference/flowfc/flow_cells.h"

#include <Eigen/Dense>

#include <cmath>

namespace fcv::flowfc {

namespace derived_detail {

enum class DerivedKind { Vorticity, Lambda2, Gradient };

struct DerivedRequest {
  DerivedKind kind = DerivedKind::Gradient;
  std::string source;  // the point attribute it is computed from
  std::string name;    // the attribute it adds
};

DerivedRequest parse_request(const std::string& text, const Mesh& mesh, const std::string& where) {
  const std::size_t open = text.find('('), close = text.rfind(')');
  if (open == std::string::npos || close != text.size() - 1 || close <= open + 1)
    fail_input(where, "expected vorticity(V), lambda2(V) or gradient(S), got '" + text + "'");
  DerivedRequest r;
  const std::string fn = text.substr(0, open);
  r.source = text.substr(open + 1, close - open - 1);
  if (fn == "vorticity") r.kind = DerivedKind::Vorticity, r.name = "vorticity";
  else if (fn == "lambda2") r.kind = DerivedKind::Lambda2, r.name = "lambda2";
  else if (fn == "gradient") r.kind = DerivedKind::Gradient, r.name = "grad " + r.source;
  else fail_input(where, "unknown derived attribute '" + fn + "' (expected vorticity, lambda2 or gradient)");
  const Attribute* a = mesh.find_point_attribute(r.source);
  if (!a) {
    if (mesh.find_cell_attribute(r.source))
      fail_input(where, "'" + r.source + "' is a cell attribute: " + fn + " needs values at the points");
    fail_input(where, "the mesh has no point attribute '" + r.source + "'");
  }
  const int needed = r.kind == DerivedKind::Gradient ? 1 : 3;
  if (a->components != needed)
    fail_input(where, fn + " needs a " + (needed == 1 ? std::string("scalar") : std::string("3-vector")) + ", '" + r.source + "' has " +
                          std::to_string(a->components) + " components");
  return r;
}

constexpr std::size_t kCellBlock = 1 << 12;

}  // namespace derived_detail

using namespace derived_detail;

std::vector<double> point_gradients(const Mesh& mesh, const Attribute& attribute, int threads) {
  const std::size_t cells = mesh.cell_count(), points = mesh.points.size(), k = std::size_t(attribute.components);
  // Per cell: the sum over its tetrahedra of volume x gradient (k x 3) and the sum of volumes.
  std::vector<double> cell_sum(cells * k * 3, 0.0), cell_volume(cells, 0.0);
  parallel_for(0, (cells + kCellBlock - 1) / kCellBlock, threads, [&](std::size_t b) {
    for (std::size_t c = b * kCellBlock; c < std::min(cells, (b + 1) * kCellBlock); ++c) {
      const std::vector<std::array<int, 4>> tets = cell_tet_indices(mesh, c);
      if (tets.empty()) continue;
      const std::vector<std::int64_t> ids = cell_point_ids(mesh, c);
      const std::size_t n = ids.size();
      std::vector<Eigen::Vector3d> x(n + 1, Eigen::Vector3d::Zero());
      std::vector<double> v((n + 1) * k, 0.0);
      for (std::size_t i = 0; i < n; ++i) {
        x[i] = mesh.points[std::size_t(ids[i])];
        x[n] += x[i] / double(n);
        for (std::size_t comp = 0; comp < k; ++comp) {
          v[i * k + comp] = attribute.get(std::size_t(ids[i]), int(comp));
          v[n * k + comp] += v[i * k + comp] / double(n);
        }
      }
      for (const auto& t : tets) {
        Eigen::Matrix3d e;  // rows: edge vectors from corner 0
        for (int r = 0; r < 3; ++r) e.row(r) = (x[std::size_t(t[std::size_t(r + 1)])] - x[std::size_t(t[0])]).transpose();
        const double volume = std::abs(e.determinant()) / 6.0;
        if (!(volume > 0)) continue;
        const Eigen::PartialPivLU<Eigen::Matrix3d> lu(e);
        for (std::size_t comp = 0; comp < k; ++comp) {
          Eigen::Vector3d dv;
          for (int r = 0; r < 3; ++r) dv[r] = v[std::size_t(t[std::size_t(r + 1)]) * k + comp] - v[std::size_t(t[0]) * k + comp];
          const Eigen::Vector3d g = lu.solve(dv);  // e g = dv: the linear interpolant's gradient
          for (int a = 0; a < 3; ++a) cell_sum[(c * k + comp) * 3 + std::size_t(a)] += volume * g[a];
        }
        cell_volume[c] += volume;
      }
    }
  });
  // The cells around each point (CSR, cells in increasing order: a fixed summation order).
  std::vector<std::size_t> start(points + 1, 0);
  for (std::size_t c = 0; c < cells; ++c)
    if (cell_volume[c] > 0)
      for (std::int64_t id : cell_point_ids(mesh, c)) ++start[std::size_t(id) + 1];
  for (std::size_t p = 0; p < points; ++p) start[p + 1] += start[p];
  std::vector<std::uint32_t> around(start[points]);
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t c = 0; c < cells; ++c)
      if (cell_volume[c] > 0)
        for (std::int64_t id : cell_point_ids(mesh, c)) around[fill[std::size_t(id)]++] = std::uint32_t(c);
  }
  std::vector<double> out(points * k * 3, 0.0);
  parallel_for(0, (points + kCellBlock - 1) / kCellBlock, threads, [&](std::size_t b) {
    for (std::size_t p = b * kCellBlock; p < std::min(points, (b + 1) * kCellBlock); ++p) {
      double volume = 0;
      for (std::size_t i = start[p]; i < start[p + 1]; ++i) volume += cell_volume[around[i]];
      if (!(volume > 0)) continue;
      for (std::size_t j = 0; j < k * 3; ++j) {
        double sum = 0;
        for (std::size_t i = start[p]; i < start[p + 1]; ++i) sum += cell_sum[std::size_t(around[i]) * k * 3 + j];
        out[p * k * 3 + j] = sum / volume;
      }
    }
  });
  return out;
}

std::string derived_attribute_name(const std::string& request, const Mesh& mesh, const std::string& where) {
  return parse_request(request, mesh, where).name;
}

void add_derived_attributes(Mesh& mesh, const std::vector<std::string>& requests, const std::string& where, int threads) {
  for (std::size_t i = 0; i < requests.size(); ++i) {
    const std::string at = where + "[" + std::to_string(i) + "]";
    const DerivedRequest r = parse_request(requests[i], mesh, at);
    if (mesh.find_point_attribute(r.name) || mesh.find_cell_attribute(r.name))
      fail_input(at, "the mesh already has an attribute '" + r.name + "'");
    const std::vector<double> grad = point_gradients(mesh, *mesh.find_point_attribute(r.source), threads);
    const std::size_t points = mesh.points.size();
    Attribute out;
    out.name = r.name;
    out.components = r.kind == DerivedKind::Lambda2 ? 1 : 3;
    out.values.resize(points * std::size_t(out.components));
    parallel_for(0, points, threads, [&](std::size_t p) {
      if (r.kind == DerivedKind::Gradient) {
        for (int a = 0; a < 3; ++a) out.values[p * 3 + std::size_t(a)] = grad[p * 3 + std::size_t(a)];
        return;
      }
      Eigen::Matrix3d j;  // j(i, a) = d v_i / d x_a
      for (int comp = 0; comp < 3; ++comp)
        for (int a = 0; a < 3; ++a) j(comp, a) = grad[(p * 3 + std::size_t(comp)) * 3 + std::size_t(a)];
      if (r.kind == DerivedKind::Lambda2) {
        out.values[p] = flow::lambda2_of_gradient(j);
      } else {
        const Eigen::Vector3d w = flow::curl_of_gradient(j);
        for (int a = 0; a < 3; ++a) out.values[p * 3 + std::size_t(a)] = w[a];
      }
    });
    mesh.point_data.push_back(std::move(out));
  }
}

}  // namespace fcv::flowfc
