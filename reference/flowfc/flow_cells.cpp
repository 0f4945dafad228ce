// Cell geometry for resampling (flow_cells.h; thesis §4.3, TECHNIQUES.md §3): the points of a
// cell, its conforming decomposition into tetrahedra, and the exact point-in-cell tests
// (barycentric coordinates for tetrahedra, Newton's method on the isoparametric map otherwise).
#include "reference/flowfc/flow_cells.h"

#include "core/error.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace fcv::flowfc {

namespace cells_detail {

// Local corner indices of a hexahedron's faces in VTK's hexahedron order (0-3 bottom, 4-7 top).
constexpr int kHexFaces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
// Hexahedron corner h is voxel corner kHexToVoxel[h] (a voxel's points are x fastest).
constexpr int kHexToVoxel[8] = {0, 1, 3, 2, 4, 5, 7, 6};
// Parametric corners (r, s, t) of the hexahedron order.
constexpr int kHexCorner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
// Wedge (VTK order: triangle 0-1-2 at t = 0, 3-4-5 above it) and pyramid (base 0-3, apex 4) faces;
// -1 pads a triangle.
constexpr int kWedgeFaces[5][4] = {{0, 1, 2, -1}, {3, 4, 5, -1}, {0, 1, 4, 3}, {1, 2, 5, 4}, {2, 0, 3, 5}};
constexpr int kPyramidFaces[5][4] = {{0, 1, 2, 3}, {0, 1, 4, -1}, {1, 2, 4, -1}, {2, 3, 4, -1}, {3, 0, 4, -1}};

}  // namespace cells_detail

// The global point indices of a cell (a curvilinear grid's implied hexahedron in hexahedron order).
std::vector<std::int64_t> cell_point_ids(const Mesh& mesh, std::size_t cell) {
  if (mesh.is_structured()) {
    const auto& d = mesh.structured_dims;
    const std::size_t ci = std::size_t(std::max(d[0] - 1, 1)), cj = std::size_t(std::max(d[1] - 1, 1));
    const int i = int(cell % ci), j = int((cell / ci) % cj), k = int(cell / (ci * cj));
    std::vector<std::int64_t> ids(8);
    for (int h = 0; h < 8; ++h) {
      const int x = std::min(i + cells_detail::kHexCorner[h][0], d[0] - 1), y = std::min(j + cells_detail::kHexCorner[h][1], d[1] - 1),
                z = std::min(k + cells_detail::kHexCorner[h][2], d[2] - 1);
      ids[std::size_t(h)] = std::int64_t(x) + std::int64_t(d[0]) * (std::int64_t(y) + std::int64_t(d[1]) * z);
    }
    return ids;
  }
  return {mesh.connectivity.begin() + mesh.cell_offsets[cell], mesh.connectivity.begin() + mesh.cell_offsets[cell + 1]};
}

namespace cells_detail {

bool repeated(const std::vector<std::int64_t>& ids) {
  for (std::size_t a = 0; a < ids.size(); ++a)
    for (std::size_t b = a + 1; b < ids.size(); ++b)
      if (ids[a] == ids[b]) return true;
  return false;
}

// Appends the tetrahedra joining the centroid (local index `centroid`) to a face: a triangle
// as it is, a quadrilateral split along the diagonal through its smallest global index.
void face_tets(const int* face, const std::vector<std::int64_t>& ids, int centroid, std::vector<std::array<int, 4>>& out) {
  if (face[3] < 0) {
    out.push_back({face[0], face[1], face[2], centroid});
    return;
  }
  int smallest = 0;
  for (int v = 1; v < 4; ++v)
    if (ids[std::size_t(face[v])] < ids[std::size_t(face[smallest])]) smallest = v;
  const int a = face[smallest % 2], b = face[smallest % 2 + 1], c = face[(smallest % 2 + 2) % 4], d = face[(smallest % 2 + 3) % 4];
  out.push_back({a, b, c, centroid});
  out.push_back({a, c, d, centroid});
}

// The isoparametric map of a cell at parametric point xi: position and Jacobian (columns d/dr,
// d/ds, d/dt). `pts` in the cell's own order.
void isoparametric(CellType type, const Eigen::Vector3d* pts, const Eigen::Vector3d& xi, Eigen::Vector3d& x,
                   Eigen::Matrix3d& jac) {
  const double r = xi[0], s = xi[1], t = xi[2];
  x.setZero();
  jac.setZero();
  auto add = [&](const Eigen::Vector3d& p, double n, double dr, double ds, double dt) {
    x += n * p;
    jac.col(0) += dr * p;
    jac.col(1) += ds * p;
    jac.col(2) += dt * p;
  };
  switch (type) {
    case CellType::Hexahedron:
    case CellType::Voxel:
      for (int h = 0; h < 8; ++h) {
        const int* c = kHexCorner[h];
        const double fr = c[0] ? r : 1 - r, fs = c[1] ? s : 1 - s, ft = c[2] ? t : 1 - t;
        const double gr = c[0] ? 1 : -1, gs = c[1] ? 1 : -1, gt = c[2] ? 1 : -1;
        const Eigen::Vector3d& p = pts[std::size_t(type == CellType::Voxel ? kHexToVoxel[h] : h)];
        add(p, fr * fs * ft, gr * fs * ft, fr * gs * ft, fr * fs * gt);
      }
      break;
    case CellType::Wedge: {
      const double tri[3] = {1 - r - s, r, s}, dtr[3] = {-1, 1, 0}, dts[3] = {-1, 0, 1};
      for (int v = 0; v < 3; ++v) {
        add(pts[std::size_t(v)], tri[v] * (1 - t), dtr[v] * (1 - t), dts[v] * (1 - t), -tri[v]);
        add(pts[std::size_t(v + 3)], tri[v] * t, dtr[v] * t, dts[v] * t, tri[v]);
      }
      break;
    }
    case CellType::Pyramid: {
      // The collapsed hexahedron: the bilinear base scaled towards the apex.
      for (int v = 0; v < 4; ++v) {
        const int* c = kHexCorner[v];
        const double fr = c[0] ? r : 1 - r, fs = c[1] ? s : 1 - s, gr = c[0] ? 1 : -1, gs = c[1] ? 1 : -1;
        add(pts[std::size_t(v)], fr * fs * (1 - t), gr * fs * (1 - t), fr * gs * (1 - t), -fr * fs);
      }
      add(pts[4], t, 0, 0, 1);
      break;
    }
    default:
      break;
  }
}

// Signed distance (in parametric units) of xi inside the reference cell: >= 0 inside, the
// smallest margin to any of its bounding planes.
double parametric_margin(CellType type, const Eigen::Vector3d& xi) {
  const double r = xi[0], s = xi[1], t = xi[2];
  double m = std::min({t, 1 - t});
  switch (type) {
    case CellType::Wedge:
      return std::min({m, r, s, 1 - r - s});
    default:  // hexahedron, voxel, pyramid: the unit cube
      return std::min({m, r, 1 - r, s, 1 - s});
  }
}

// Newton's method on the isoparametric map from the reference cell's centre.
Containment newton_contains(CellType type, const Eigen::Vector3d* pts, const Eigen::Vector3d& p) {
  constexpr double kStepTolerance = 1e-12;
  Eigen::Vector3d xi = type == CellType::Wedge ? Eigen::Vector3d(1.0 / 3, 1.0 / 3, 0.5) : Eigen::Vector3d(0.5, 0.5, 0.5);
  if (type == CellType::Pyramid) xi[2] = 0.25;  // away from the apex, where the map is singular
  Eigen::Vector3d x;
  Eigen::Matrix3d jac;
  for (int step = 0; step < kMaxNewtonSteps; ++step) {
    isoparametric(type, pts, xi, x, jac);
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(jac);
    if (!lu.isInvertible()) return {};
    const Eigen::Vector3d delta = lu.solve(p - x);
    xi += delta;
    if (!xi.allFinite()) return {};
    if (delta.lpNorm<Eigen::Infinity>() < kStepTolerance) {
      const double margin = parametric_margin(type, xi);
      Containment c;
      c.inside = margin >= -kContainmentTolerance;
      c.on_boundary = c.inside && margin <= kContainmentTolerance;
      return c;
    }
  }
  return {};  // no convergence: outside
}

}  // namespace cells_detail

using namespace cells_detail;

std::array<double, 4> tet_barycentric(const std::array<Eigen::Vector3d, 4>& c, const Eigen::Vector3d& p) {
  const Eigen::Vector3d e1 = c[1] - c[0], e2 = c[2] - c[0], e3 = c[3] - c[0], q = p - c[0];
  const double det = e1.dot(e2.cross(e3));
  if (det == 0 || !std::isfinite(det)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan, nan, nan};
  }
  // Cramer's rule: l_k = det(e with column k replaced by q) / det.
  const double l1 = q.dot(e2.cross(e3)) / det, l2 = e1.dot(q.cross(e3)) / det, l3 = e1.dot(e2.cross(q)) / det;
  return {1 - l1 - l2 - l3, l1, l2, l3};
}

bool tet_contains(const std::array<Eigen::Vector3d, 4>& c, const Eigen::Vector3d& p, bool* on_boundary) {
  const std::array<double, 4> l = tet_barycentric(c, p);
  const double smallest = std::min({l[0], l[1], l[2], l[3]});
  const bool inside = smallest >= -kContainmentTolerance;  // false for NaN (zero volume)
  if (on_boundary) *on_boundary = inside && smallest <= kContainmentTolerance;
  return inside;
}

bool is_volume_cell(CellType t) {
  return t == CellType::Tetra || t == CellType::Hexahedron || t == CellType::Voxel || t == CellType::Wedge || t == CellType::Pyramid;
}

CellType cell_type(const Mesh& mesh, std::size_t cell) {
  return mesh.is_structured() ? CellType::Hexahedron : mesh.cell_types[cell];
}

std::vector<Eigen::Vector3d> cell_points(const Mesh& mesh, std::size_t cell) {
  const std::vector<std::int64_t> ids = cell_point_ids(mesh, cell);
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(ids.size());
  for (std::int64_t id : ids) pts.push_back(mesh.points[std::size_t(id)]);
  return pts;
}

bool has_repeated_points(const Mesh& mesh, std::size_t cell) {
  return is_volume_cell(cell_type(mesh, cell)) && repeated(cell_point_ids(mesh, cell));
}

std::size_t degenerate_cell_count(const Mesh& mesh) {
  std::size_t n = 0;
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) n += has_repeated_points(mesh, c);
  return n;
}

std::vector<std::array<int, 4>> cell_tet_indices(const Mesh& mesh, std::size_t cell) {
  const CellType type = cell_type(mesh, cell);
  std::vector<std::array<int, 4>> out;
  if (!is_volume_cell(type)) return out;
  const std::vector<std::int64_t> ids = cell_point_ids(mesh, cell);
  if (ids.size() != std::size_t(points_per_cell(type)) || repeated(ids)) return out;
  const int centroid = int(ids.size());
  switch (type) {
    case CellType::Tetra:
      out.push_back({0, 1, 2, 3});
      break;
    case CellType::Hexahedron:
    case CellType::Voxel:
      for (const auto& f : kHexFaces) {
        int face[4];
        for (int v = 0; v < 4; ++v) face[v] = type == CellType::Voxel ? kHexToVoxel[f[v]] : f[v];
        face_tets(face, ids, centroid, out);
      }
      break;
    case CellType::Wedge:
      for (const auto& f : kWedgeFaces) face_tets(f, ids, centroid, out);
      break;
    case CellType::Pyramid:
      for (const auto& f : kPyramidFaces) face_tets(f, ids, centroid, out);
      break;
    default:
      break;
  }
  return out;
}

std::vector<CellTet> decompose_into_tets(const Mesh& mesh, const std::string& where) {
  const std::size_t cells = mesh.cell_count();
  const std::size_t points = mesh.points.size();
  std::vector<CellTet> out;
  out.reserve(cells);
  for (std::size_t c = 0; c < cells; ++c) {
    const std::vector<std::int64_t> ids = cell_point_ids(mesh, c);
    for (std::int64_t id : ids)
      if (id < 0 || std::size_t(id) >= points)
        fail_input(where, "cell " + std::to_string(c) + ": point index " + std::to_string(id) + " is outside [0, " +
                              std::to_string(points) + ")");
    const std::vector<std::array<int, 4>> tets = cell_tet_indices(mesh, c);
    if (tets.empty()) continue;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (std::int64_t id : ids) centroid += mesh.points[std::size_t(id)];
    centroid /= double(ids.size());
    for (const auto& t : tets) {
      CellTet ct;
      ct.cell = std::int32_t(c);
      for (int v = 0; v < 4; ++v)
        ct.corners[std::size_t(v)] = t[std::size_t(v)] == int(ids.size()) ? centroid : mesh.points[std::size_t(ids[std::size_t(t[std::size_t(v)])])];
      out.push_back(ct);
    }
  }
  return out;
}

Containment cell_contains(const Mesh& mesh, std::size_t cell, const Eigen::Vector3d& p) {
  // Called once per candidate per voxel by the reference: the points on the stack.
  constexpr int kMaxVolumeCellPoints = 8;
  const CellType type = cell_type(mesh, cell);
  if (!is_volume_cell(type)) return {};
  const int n = points_per_cell(type);
  std::int64_t ids[kMaxVolumeCellPoints];
  if (mesh.is_structured()) {
    const std::vector<std::int64_t> v = cell_point_ids(mesh, cell);
    std::copy(v.begin(), v.end(), ids);
  } else {
    if (mesh.cell_offsets[cell + 1] - mesh.cell_offsets[cell] != n) return {};
    std::copy(mesh.connectivity.begin() + mesh.cell_offsets[cell], mesh.connectivity.begin() + mesh.cell_offsets[cell + 1], ids);
  }
  Eigen::Vector3d pts[kMaxVolumeCellPoints];
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < i; ++j)
      if (ids[i] == ids[j]) return {};  // repeated points: never located
    pts[i] = mesh.points[std::size_t(ids[i])];
  }
  if (type == CellType::Tetra) {
    Containment c;
    c.inside = tet_contains({pts[0], pts[1], pts[2], pts[3]}, p, &c.on_boundary);
    return c;
  }
  return newton_contains(type, pts, p);
}

}  // namespace fcv::flowfc
