// Interest-dependent streamlines (streamlines.h; thesis §4.4.3, Jobard & Lefer 1997 in 3D): the
// "streamlines" field's parser, the velocity in a cell, the two point locations (exact, table),
// the Dormand–Prince integrator with the stopping tests, the Jobard–Lefer placement, traced
// seeds, the distances to the analytic paths, and the modes' conformance cases.
#include "reference/flowfc/streamlines.h"

#include "core/error.h"
#include "core/json_fields.h"
#include "core/parallel.h"
#include "datasets/flow_fields.h"
#include "reference/flowfc/flow_cells.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <deque>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <unordered_map>

namespace fcv::flowfc {

namespace streamlines_detail {

using Vec = Eigen::Vector3d;
Vec to_vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }
std::array<double, 3> to_array(const Vec& v) { return {v.x(), v.y(), v.z()}; }

double longest_extent(const Mesh& mesh) {
  const auto b = mesh.bounds();
  return (b[1] - b[0]).maxCoeff();
}

double positive(const JsonFields& f, const std::string& key, double fallback) {
  if (!f.has(key)) return fallback;
  const double x = f.number(key);
  if (!(x > 0)) f.fail(key, "expected a number > 0, got " + f.json().at(key).dump());
  return x;
}

}  // namespace streamlines_detail

StreamlineSettings parse_streamline_settings(const Scene& scene, const FlowScene& flow) {
  using namespace streamlines_detail;
  StreamlineSettings s;
  const nlohmann::json empty = nlohmann::json::object();
  const JsonFields root = scene.fields();
  if (root.has("streamlines") && !root.json().at("streamlines").is_object()) root.fail("streamlines", "expected an object");
  const JsonFields f = root.has("streamlines") ? root.child("streamlines") : JsonFields(empty, flow.file, "streamlines");
  f.warn_unknown({"velocity", "separation", "test_ratio", "step", "max_length", "tolerance", "min_speed", "max_lines", "seeds",
                  "lattice", "width"});
  const Mesh& mesh = *flow.mesh;
  s.velocity = f.string("velocity", "velocity");
  const Attribute* v = mesh.find_point_attribute(s.velocity);
  s.velocity_at_points = v != nullptr;
  if (!v) v = mesh.find_cell_attribute(s.velocity);
  if (!v) f.fail("velocity", "the mesh has no point or cell attribute '" + s.velocity + "'");
  if (v->components != 3)
    f.fail("velocity", "'" + s.velocity + "' has " + std::to_string(v->components) + " components, a velocity needs 3");

  const double extent = longest_extent(mesh);
  const double voxel = extent / double(std::max(flow.longest_side, 1));
  s.separation = positive(f, "separation", extent / 20);
  s.test_ratio = f.has("test_ratio") ? f.number("test_ratio", std::nullopt, std::nullopt, 1.0) : 0.5;
  if (!(s.test_ratio > 0)) f.fail("test_ratio", "expected a number in (0, 1], got " + f.json().at("test_ratio").dump());
  s.step = positive(f, "step", 0.5 * voxel);
  s.max_length = positive(f, "max_length", 4 * extent);
  s.tolerance = positive(f, "tolerance", 1e-8);
  double max_speed = 0;
  for (std::size_t t = 0; t < v->tuples(); ++t)
    max_speed = std::max(max_speed, std::sqrt(v->get(t, 0) * v->get(t, 0) + v->get(t, 1) * v->get(t, 1) + v->get(t, 2) * v->get(t, 2)));
  s.min_speed = f.number("min_speed", 1e-6 * max_speed, 0.0);
  s.max_lines = int(f.integer("max_lines", 100000, 1, 100000000));
  s.width = positive(f, "width", 1.0);
  s.lattice = int(f.integer("lattice", 0, 1, 4096));
  if (f.has("seeds")) {
    const nlohmann::json& j = f.json().at("seeds");
    if (!j.is_array()) f.fail("seeds", "expected an array of [x, y, z] points");
    const auto b = mesh.bounds();
    const double slack = 1e-9 * extent;
    for (std::size_t i = 0; i < j.size(); ++i) {
      const std::string key = "seeds[" + std::to_string(i) + "]";
      if (!j[i].is_array() || j[i].size() != 3 || !j[i][0].is_number() || !j[i][1].is_number() || !j[i][2].is_number())
        f.fail(key, "expected [x, y, z], got " + j[i].dump());
      const std::array<double, 3> p{j[i][0].get<double>(), j[i][1].get<double>(), j[i][2].get<double>()};
      for (int a = 0; a < 3; ++a)
        if (!std::isfinite(p[std::size_t(a)]) || p[std::size_t(a)] < b[0][a] - slack || p[std::size_t(a)] > b[1][a] + slack)
          f.fail(key, "the seed " + j[i].dump() + " lies outside the domain [" + std::to_string(b[0].x()) + ", " +
                          std::to_string(b[1].x()) + "] x [" + std::to_string(b[0].y()) + ", " + std::to_string(b[1].y()) + "] x [" +
                          std::to_string(b[0].z()) + ", " + std::to_string(b[1].z()) + "]");
      s.seeds.push_back(p);
    }
  }
  if (flow.mode == "trace" && s.seeds.empty() && s.lattice == 0) s.lattice = 8;
  return s;
}

double streamline_max_step(const VoxelGrid& grid, const StreamlineSettings& s, bool evenly_spaced) {
  const double voxel = std::min({grid.spacing[0], grid.spacing[1], grid.spacing[2]});
  return evenly_spaced ? std::min(voxel, 0.5 * s.d_test()) : voxel;
}

namespace streamlines_detail {

// ---- the velocity in a cell

// The velocity attribute over the mesh's cells (streamlines.h "Velocity").
class CellVelocity {
 public:
  CellVelocity(const Mesh& mesh, const Attribute& velocity, bool at_points) : mesh_(mesh), v_(velocity), at_points_(at_points) {}

  // The velocity at p interpolated in `cell`; with `require_inside`, false when the cell does not
  // contain p (flow_cells.h: within kContainmentTolerance).
  bool at(std::int32_t cell, const Vec& p, bool require_inside, Vec& out) const {
    const std::size_t c = std::size_t(cell);
    if (!mesh_.is_structured() && mesh_.cell_types[c] == CellType::Tetra && mesh_.cell_offsets[c + 1] - mesh_.cell_offsets[c] == 4) {
      const std::int64_t* ids = mesh_.connectivity.data() + mesh_.cell_offsets[c];
      const std::array<Vec, 4> corners{mesh_.points[std::size_t(ids[0])], mesh_.points[std::size_t(ids[1])],
                                       mesh_.points[std::size_t(ids[2])], mesh_.points[std::size_t(ids[3])]};
      const std::array<double, 4> l = tet_barycentric(corners, p);
      if (require_inside && !(std::min({l[0], l[1], l[2], l[3]}) >= -kContainmentTolerance)) return false;
      if (!at_points_) {
        out = value(c);
        return true;
      }
      out = l[0] * value(std::size_t(ids[0])) + l[1] * value(std::size_t(ids[1])) + l[2] * value(std::size_t(ids[2])) +
            l[3] * value(std::size_t(ids[3]));
      return out.allFinite();
    }
    if (require_inside && !cell_contains(mesh_, c, p).inside) return false;
    if (!at_points_) {
      out = value(c);
      return true;
    }
    // Piecewise linear on the cell's conforming decomposition, the centroid carrying the mean.
    const std::vector<std::int64_t> ids = cell_point_ids(mesh_, c);
    const std::vector<std::array<int, 4>> tets = cell_tet_indices(mesh_, c);
    if (tets.empty()) return false;
    const int centroid = int(ids.size());
    Vec centre = Vec::Zero(), centre_v = Vec::Zero();
    for (std::int64_t id : ids) {
      centre += mesh_.points[std::size_t(id)];
      centre_v += value(std::size_t(id));
    }
    centre /= double(ids.size());
    centre_v /= double(ids.size());
    auto corner = [&](int local) { return local == centroid ? centre : Vec(mesh_.points[std::size_t(ids[std::size_t(local)])]); };
    auto corner_v = [&](int local) { return local == centroid ? centre_v : value(std::size_t(ids[std::size_t(local)])); };
    double best = -std::numeric_limits<double>::infinity();
    for (const auto& t : tets) {
      const std::array<double, 4> l = tet_barycentric({corner(t[0]), corner(t[1]), corner(t[2]), corner(t[3])}, p);
      const double smallest = std::min({l[0], l[1], l[2], l[3]});
      if (!(smallest > best)) continue;
      best = smallest;
      out = l[0] * corner_v(t[0]) + l[1] * corner_v(t[1]) + l[2] * corner_v(t[2]) + l[3] * corner_v(t[3]);
    }
    return best > -std::numeric_limits<double>::infinity() && out.allFinite();
  }

 private:
  Vec value(std::size_t tuple) const { return {v_.get(tuple, 0), v_.get(tuple, 1), v_.get(tuple, 2)}; }
  const Mesh& mesh_;
  const Attribute& v_;
  bool at_points_;
};

// The settings' velocity attribute (parse_streamline_settings checked it; settings made by hand are checked here).
const Attribute& velocity_attribute(const FlowScene& scene, const StreamlineSettings& s) {
  const Mesh& mesh = *scene.mesh;
  const Attribute* va = s.velocity_at_points ? mesh.find_point_attribute(s.velocity) : mesh.find_cell_attribute(s.velocity);
  if (!va || va->components != 3) fail_input(scene.file + ": streamlines.velocity", "no 3-component attribute '" + s.velocity + "'");
  return *va;
}

// ---- point location

// Work of one line's velocity samples (summed in line order: integers, order-free).
struct SampleCounts {
  std::size_t samples = 0, neighbour_hits = 0, misses = 0, walk_steps = 0, walk_hits = 0;
  void add(const SampleCounts& o) {
    samples += o.samples;
    walk_steps += o.walk_steps;
    walk_hits += o.walk_hits;
    neighbour_hits += o.neighbour_hits;
    misses += o.misses;
  }
};

// The nearest voxel of p, or false beyond half a voxel outside the grid.
bool nearest_voxel(const VoxelGrid& g, const Vec& p, std::array<int, 3>& ijk) {
  for (int a = 0; a < 3; ++a) {
    const double u = (p[a] - g.origin[std::size_t(a)]) / g.spacing[std::size_t(a)];
    if (!(u >= -1.0 && u <= double(g.dims[std::size_t(a)]))) return false;
    ijk[std::size_t(a)] = std::clamp(int(std::floor(u + 0.5)), 0, g.dims[std::size_t(a)] - 1);
  }
  return true;
}

}  // namespace streamlines_detail

PointCells point_cells(const Mesh& mesh) {
  PointCells pc;
  std::vector<std::vector<std::int64_t>> ids(mesh.is_structured() ? mesh.cell_count() : 0);
  for (std::size_t c = 0; c < ids.size(); ++c) ids[c] = cell_point_ids(mesh, c);
  auto for_each = [&](auto&& f) {
    for (std::size_t c = 0; c < mesh.cell_count(); ++c)
      if (mesh.is_structured())
        for (std::int64_t id : ids[c]) f(c, id);
      else
        for (std::int64_t k = mesh.cell_offsets[c]; k < mesh.cell_offsets[c + 1]; ++k) f(c, mesh.connectivity[std::size_t(k)]);
  };
  pc.start.assign(mesh.points.size() + 1, 0);
  for_each([&](std::size_t, std::int64_t id) { ++pc.start[std::size_t(id) + 1]; });
  for (std::size_t i = 1; i < pc.start.size(); ++i) pc.start[i] += pc.start[i - 1];
  pc.cells.resize(std::size_t(pc.start.back()));
  std::vector<std::int64_t> fill(pc.start.begin(), pc.start.end() - 1);
  for_each([&](std::size_t c, std::int64_t id) { pc.cells[std::size_t(fill[std::size_t(id)]++)] = std::int32_t(c); });
  return pc;
}

namespace streamlines_detail {

bool all_tetrahedra(const Mesh& mesh) {
  if (mesh.is_structured()) return false;
  for (std::size_t c = 0; c < mesh.cell_count(); ++c)
    if (mesh.cell_types[c] != CellType::Tetra || mesh.cell_offsets[c + 1] - mesh.cell_offsets[c] != 4) return false;
  return true;
}

// Steps of a walk through the tetrahedra before the lookup gives up on it.
constexpr int kMaxWalkSteps = 64;

// The velocity at p by exact location or through the grid's cell IDs (streamlines.h
// "Location"); `hint` is the line's previous cell (Table only).
class VelocitySampler {
 public:
  // `links`: point_cells(mesh) (Table only).
  VelocitySampler(const Mesh& mesh, const CellVelocity& field, const VoxelGrid& grid, VelocityLookup lookup,
                  const ReferenceLocator* locator, const PointCells* links)
      : mesh_(mesh), field_(field), grid_(grid), lookup_(lookup), locator_(locator), links_(*links) {
    if (lookup == VelocityLookup::Table) tets_ = all_tetrahedra(mesh);
  }

  bool sample(const Vec& p, Vec& v, std::int32_t& hint, SampleCounts& n) const {
    ++n.samples;
    if (lookup_ == VelocityLookup::Exact) {
      const std::int32_t cell = locator_->locate(p);
      if (cell == kOutsideCell) return false;
      return field_.at(cell, p, false, v);
    }
    if (hint != kOutsideCell && field_.at(hint, p, true, v)) return true;
    std::array<int, 3> ijk{};
    if (!nearest_voxel(grid_, p, ijk)) return false;
    const std::int32_t first = grid_.cell[grid_.index(ijk[0], ijk[1], ijk[2])];
    if (first != kOutsideCell && first != hint && field_.at(first, p, true, v)) {
      hint = first;
      return true;
    }
    // A walk across the tetrahedra's faces from the nearer of the guesses (a cell too small to
    // hold a voxel centre is in no voxel of the table).
    const std::int32_t from = first != kOutsideCell ? first : hint;
    if (tets_ && from != kOutsideCell && walk(from, p, v, hint, n)) return true;
    std::int32_t tried[27];
    int count = 0;
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int i = ijk[0] + di, j = ijk[1] + dj, k = ijk[2] + dk;
          if (i < 0 || j < 0 || k < 0 || i >= grid_.dims[0] || j >= grid_.dims[1] || k >= grid_.dims[2]) continue;
          const std::int32_t c = grid_.cell[grid_.index(i, j, k)];
          if (c == kOutsideCell || c == first || c == hint || std::find(tried, tried + count, c) != tried + count) continue;
          tried[count++] = c;
          if (field_.at(c, p, true, v)) {
            hint = c;
            ++n.neighbour_hits;
            return true;
          }
        }
    // Other cells (no walk): the cells sharing a point with the guess.
    if (!tets_ && from != kOutsideCell)
      for (std::int64_t id : cell_point_ids(mesh_, std::size_t(from)))
        for (std::int64_t k = links_.start[std::size_t(id)]; k < links_.start[std::size_t(id) + 1]; ++k) {
          const std::int32_t c = links_.cells[std::size_t(k)];
          if (c == first || c == hint || std::find(tried, tried + count, c) != tried + count) continue;
          if (field_.at(c, p, true, v)) {
            hint = c;
            ++n.neighbour_hits;
            return true;
          }
        }
    ++n.misses;
    return false;
  }

 private:
  // The visibility walk (Devillers, Pion & Teillaud 2002): from `cell` across the face opposite
  // its most negative barycentric coordinate of p, until a tetrahedron contains p; false at the
  // mesh's boundary or after kMaxWalkSteps.
  bool walk(std::int32_t cell, const Vec& p, Vec& v, std::int32_t& hint, SampleCounts& n) const {
    for (int step = 0; step < kMaxWalkSteps; ++step) {
      ++n.walk_steps;
      const std::int64_t* ids = mesh_.connectivity.data() + mesh_.cell_offsets[std::size_t(cell)];
      const std::array<double, 4> l = tet_barycentric({mesh_.points[std::size_t(ids[0])], mesh_.points[std::size_t(ids[1])],
                                                       mesh_.points[std::size_t(ids[2])], mesh_.points[std::size_t(ids[3])]},
                                                      p);
      const int m = int(std::min_element(l.begin(), l.end()) - l.begin());
      if (!std::isfinite(l[std::size_t(m)])) return false;
      if (l[std::size_t(m)] >= -kContainmentTolerance) {
        hint = cell;
        ++n.walk_hits;
        return field_.at(cell, p, false, v);
      }
      std::int64_t face[3];
      for (int a = 0, f = 0; a < 4; ++a)
        if (a != m) face[f++] = ids[a];
      cell = across(cell, face);
      if (cell == kOutsideCell) return false;
    }
    return false;
  }
  // The other tetrahedron of a face, or kOutsideCell on the boundary.
  std::int32_t across(std::int32_t cell, const std::int64_t* face) const {
    for (std::int64_t k = links_.start[std::size_t(face[0])]; k < links_.start[std::size_t(face[0]) + 1]; ++k) {
      const std::int32_t c = links_.cells[std::size_t(k)];
      if (c == cell) continue;
      const std::int64_t* ids = mesh_.connectivity.data() + mesh_.cell_offsets[std::size_t(c)];
      int shared = 0;
      for (int a = 0; a < 4; ++a) shared += ids[a] == face[1] || ids[a] == face[2];
      if (shared == 2) return c;
    }
    return kOutsideCell;
  }

  const Mesh& mesh_;
  const CellVelocity& field_;
  const VoxelGrid& grid_;
  VelocityLookup lookup_;
  const ReferenceLocator* locator_;
  const PointCells& links_;
  bool tets_ = false;  // every cell a tetrahedron: the walk
};

// ---- a uniform hash grid of points

class PointHash {
 public:
  explicit PointHash(double cell) : inv_(1.0 / cell) {}
  void insert(const Vec& p, double arc) { cells_[key(p, 0, 0, 0)].push_back({p, arc}); }
  // Whether a point within r (<= the cell size) of p has |arc - its arc| > min_arc_gap.
  bool any_within(const Vec& p, double r, double arc = 0, double min_arc_gap = -1) const {
    const double r2 = r * r;
    // The cells the ball's box overlaps (r <= the cell size: at most 2 per axis).
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      const double c = std::floor(p[a] * inv_);
      lo[a] = int(std::floor((p[a] - r) * inv_) - c);
      hi[a] = int(std::floor((p[a] + r) * inv_) - c);
    }
    for (int dk = lo[2]; dk <= hi[2]; ++dk)
      for (int dj = lo[1]; dj <= hi[1]; ++dj)
        for (int di = lo[0]; di <= hi[0]; ++di) {
          const auto it = cells_.find(key(p, di, dj, dk));
          if (it == cells_.end()) continue;
          for (const Entry& e : it->second)
            if ((e.p - p).squaredNorm() <= r2 && std::abs(e.arc - arc) > min_arc_gap) return true;
        }
    return false;
  }

 private:
  struct Entry {
    Vec p;
    double arc;
  };
  std::uint64_t key(const Vec& p, int di, int dj, int dk) const {
    const std::int64_t i = std::int64_t(std::floor(p.x() * inv_)) + di, j = std::int64_t(std::floor(p.y() * inv_)) + dj,
                       k = std::int64_t(std::floor(p.z() * inv_)) + dk;
    constexpr std::int64_t kOffset = std::int64_t(1) << 20, kMask = (std::int64_t(1) << 21) - 1;
    return std::uint64_t((i + kOffset) & kMask) | (std::uint64_t((j + kOffset) & kMask) << 21) |
           (std::uint64_t((k + kOffset) & kMask) << 42);
  }
  double inv_;
  std::unordered_map<std::uint64_t, std::vector<Entry>> cells_;
};

// ---- Dormand–Prince RK5(4) (Dormand & Prince 1980; the coefficients of Hairer, Nørsett & Wanner, table 5.2)

enum class End { None, Domain, Separation, Length, Critical, Loop, StepCap };

struct IntegratorSettings {
  double h0 = 0, h_max = 0, h_min = 0;  // initial, largest and smallest step (world)
  double abs_tolerance = 0;             // per step
  double length = 0;                    // this direction's arc length
  double min_speed = 0;
  int max_steps = kMaxStepsPerDirection;
};

struct StepCounts {
  std::size_t steps = 0, rejected = 0;
  void add(const StepCounts& o) {
    steps += o.steps;
    rejected += o.rejected;
  }
};

// Integrates dx/ds = sign v(x) / |v(x)| from x0 (v0 = v(x0)) in arc length s: `sample(x, v)` the
// velocity (false outside the domain), `accept(x, v, arc)` called on every accepted point,
// returning End::None to go on. Returns why it stopped.
template <class Sample, class Accept>
End integrate(Vec x, Vec v, double sign, const IntegratorSettings& is, const Sample& sample, Accept&& accept, StepCounts& counts) {
  static constexpr double a21 = 1.0 / 5, a31 = 3.0 / 40, a32 = 9.0 / 40, a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9,
                          a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729,
                          a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176, a65 = -5103.0 / 18656,
                          b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84,
                          e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200, e6 = 22.0 / 525,
                          e7 = -1.0 / 40;
  auto direction = [sign](const Vec& u) {
    const double n = u.norm();
    return n > 0 ? Vec(sign * u / n) : Vec::Zero();
  };
  if (v.norm() < is.min_speed) return End::Critical;
  Vec k1 = direction(v);
  double h = std::min(is.h0, is.h_max), arc = 0;
  int steps = 0;
  while (true) {
    if (steps >= is.max_steps) return End::StepCap;
    const double remaining = is.length - arc;
    if (remaining <= 0) return End::Length;
    h = std::min({h, is.h_max, remaining});
    Vec u, k2, k3, k4, k5, k6, k7, x5, v7;
    const bool inside = sample(x + h * a21 * k1, u) && (k2 = direction(u), sample(x + h * (a31 * k1 + a32 * k2), u)) &&
                        (k3 = direction(u), sample(x + h * (a41 * k1 + a42 * k2 + a43 * k3), u)) &&
                        (k4 = direction(u), sample(x + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4), u)) &&
                        (k5 = direction(u), sample(x + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5), u)) &&
                        (k6 = direction(u), x5 = x + h * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6), sample(x5, v7));
    if (!inside) {  // a stage left the domain: shorter steps up to the boundary
      ++counts.rejected;
      h *= 0.5;
      if (h < is.h_min) return End::Domain;
      continue;
    }
    k7 = direction(v7);
    const double err = (h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7)).lpNorm<Eigen::Infinity>() / is.abs_tolerance;
    const double factor = err > 0 ? 0.9 * std::pow(err, -0.2) : 5.0;
    if (err > 1) {
      ++counts.rejected;
      h *= std::max(0.2, factor);
      if (h < is.h_min) return End::StepCap;  // the tolerance cannot be met
      continue;
    }
    arc += h;
    x = x5;
    ++steps;
    ++counts.steps;
    const End end = accept(x, v7, arc);
    if (end != End::None) return end;
    if (v7.norm() < is.min_speed) return End::Critical;
    k1 = k7;
    h *= std::min(5.0, factor);
  }
}

// ---- one line

struct TracedLine {
  std::vector<Vec> points;
  std::vector<double> speed;
  std::vector<End> ends;  // one per direction traced
  StepCounts steps;
  SampleCounts samples;
};

// Traces the line through `seed` (velocity v0 there) forward, then backward unless the forward
// half closed a loop; `others` (evenly spaced only) holds the other lines' points.
TracedLine trace_line(const Vec& seed, const Vec& v0, const VelocitySampler& sampler, const IntegratorSettings& base,
                      const PointHash* others, double d_test) {
  TracedLine line;
  const double h_max = base.h_max;
  PointHash own(h_max);
  own.insert(seed, 0);
  std::vector<Vec> half[2];
  std::vector<double> half_speed[2];
  for (int d = 0; d < 2; ++d) {
    const double sign = d == 0 ? 1.0 : -1.0;
    std::int32_t hint = kOutsideCell;
    auto sample = [&](const Vec& p, Vec& v) { return sampler.sample(p, v, hint, line.samples); };
    auto accept = [&](const Vec& x, const Vec& v, double arc) {
      if (others && others->any_within(x, d_test)) return End::Separation;  // the point is dropped
      half[d].push_back(x);
      half_speed[d].push_back(v.norm());
      if (arc > kLoopArcSteps * h_max && own.any_within(x, h_max, sign * arc, kLoopArcSteps * h_max)) return End::Loop;
      own.insert(x, sign * arc);
      return End::None;
    };
    IntegratorSettings is = base;
    is.length = 0.5 * base.length;
    const End end = integrate(seed, v0, sign, is, sample, accept, line.steps);
    line.ends.push_back(end);
    if (end == End::Loop) break;
  }
  line.points.assign(half[1].rbegin(), half[1].rend());
  line.speed.assign(half_speed[1].rbegin(), half_speed[1].rend());
  line.points.push_back(seed);
  line.speed.push_back(v0.norm());
  line.points.insert(line.points.end(), half[0].begin(), half[0].end());
  line.speed.insert(line.speed.end(), half_speed[0].begin(), half_speed[0].end());
  return line;
}

// The grid's DOI at p's nearest voxel (NaN outside; 1 when the grid has no DOI).
double doi_at(const VoxelGrid& g, const GridArray* doi, const Vec& p) {
  std::array<int, 3> ijk{};
  if (!nearest_voxel(g, p, ijk)) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t v = g.index(ijk[0], ijk[1], ijk[2]);
  if (g.cell[v] == kOutsideCell) return std::numeric_limits<double>::quiet_NaN();
  return doi ? double(doi->values[v]) : 1.0;
}

Polyline to_polyline(const TracedLine& t, const VoxelGrid& g, const GridArray* doi) {
  Polyline p;
  p.points.reserve(t.points.size());
  std::vector<double> d;
  d.reserve(t.points.size());
  for (const Vec& x : t.points) {
    p.points.push_back(to_array(x));
    const double value = doi_at(g, doi, x);
    d.push_back(std::isnan(value) ? 0.0 : value);
  }
  p.attributes["doi"] = std::move(d);
  p.attributes["speed"] = t.speed;
  return p;
}

// Candidate seeds at d_sep from a line (Jobard & Lefer): at arc spacing d_sep / 2, four points
// perpendicular to the tangent.
void append_candidates(const std::vector<Vec>& pts, double d_sep, std::deque<Vec>& out) {
  double since = 0.5 * d_sep;  // the first point gets candidates
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i > 0) since += (pts[i] - pts[i - 1]).norm();
    if (since < 0.5 * d_sep) continue;
    since = 0;
    const Vec t = (pts[std::min(i + 1, pts.size() - 1)] - pts[i > 0 ? i - 1 : 0]).normalized();
    if (!t.allFinite()) continue;
    int least = 0;
    for (int a = 1; a < 3; ++a)
      if (std::abs(t[a]) < std::abs(t[least])) least = a;
    const Vec n1 = t.cross(Vec::Unit(least)).normalized(), n2 = t.cross(n1);
    for (const Vec& n : {n1, Vec(-n1), n2, Vec(-n2)}) out.push_back(pts[i] + d_sep * n);
  }
}

const char* end_counter(End e) {
  switch (e) {
    case End::Domain: return "ends_domain";
    case End::Separation: return "ends_separation";
    case End::Length: return "ends_length";
    case End::Critical: return "ends_critical";
    case End::Loop: return "ends_loop";
    case End::StepCap: return "ends_step_cap";
    case End::None: break;
  }
  return "ends_none";
}

// The velocity sampler of a scene's lookup, with what it locates with built here when the caller
// passes none: the exact locator (Exact) or the cells of every point (Table).
struct SceneSampler {
  std::unique_ptr<ReferenceLocator> own_locator;
  PointCells own_links;
  CellVelocity field;
  VelocitySampler sampler;
  SceneSampler(const FlowScene& scene, const VoxelGrid& grid, const StreamlineSettings& s, VelocityLookup lookup,
               const ReferenceLocator* locator, const PointCells* links)
      : own_locator(lookup == VelocityLookup::Exact && !locator
                        ? std::make_unique<ReferenceLocator>(*scene.mesh, scene.file + ": dataset")
                        : nullptr),
        own_links(lookup == VelocityLookup::Table && !links ? point_cells(*scene.mesh) : PointCells{}),
        field(*scene.mesh, velocity_attribute(scene, s), s.velocity_at_points),
        sampler(*scene.mesh, field, grid, lookup, own_locator ? own_locator.get() : locator, links ? links : &own_links) {}
};

}  // namespace streamlines_detail

std::optional<std::array<double, 3>> velocity_at(const FlowScene& scene, const VoxelGrid& grid, const StreamlineSettings& s,
                                                 VelocityLookup lookup, const std::array<double, 3>& p, const ReferenceLocator* locator) {
  using namespace streamlines_detail;
  const SceneSampler scene_sampler(scene, grid, s, lookup, locator, nullptr);
  Vec v;
  std::int32_t hint = kOutsideCell;
  SampleCounts n;
  if (!scene_sampler.sampler.sample(to_vec(p), v, hint, n)) return std::nullopt;
  return to_array(v);
}

StreamlineResult compute_streamlines(const FlowScene& scene, const VoxelGrid& grid, const StreamlineSettings& s,
                                     VelocityLookup lookup, bool evenly_spaced, int threads, const ReferenceLocator* locator,
                                     const PointCells* links) {
  using namespace streamlines_detail;
  const Mesh& mesh = *scene.mesh;
  const SceneSampler scene_sampler(scene, grid, s, lookup, locator, links);
  const VelocitySampler& sampler = scene_sampler.sampler;
  const GridArray* doi = grid.find("doi");
  const auto bounds = mesh.bounds();
  const double voxel = std::min({grid.spacing[0], grid.spacing[1], grid.spacing[2]});

  IntegratorSettings is;
  is.h_max = streamline_max_step(grid, s, evenly_spaced);
  is.h0 = std::min(s.step, is.h_max);
  is.h_min = kMinStepVoxels * voxel;
  is.abs_tolerance = (lookup == VelocityLookup::Exact ? s.tolerance : std::max(s.tolerance, kTableTolerance)) * (bounds[1] - bounds[0]).norm();
  is.length = s.max_length;
  is.min_speed = s.min_speed;

  StreamlineResult r;
  std::map<std::string, double>& c = r.counters;
  for (const char* k : {"lines", "points", "steps", "rejected_steps", "velocity_samples", "seeds_tried", "seeds_accepted", "seeds_outside",
                        "no_doi_seeds", "ends_domain", "ends_separation", "ends_length", "ends_critical", "ends_loop", "ends_step_cap"})
    c[k] = 0;
  StepCounts steps;
  SampleCounts samples;
  auto keep = [&](const TracedLine& t, const Vec& seed) {
    for (End e : t.ends) c[end_counter(e)] += 1;
    r.lines.push_back(to_polyline(t, grid, doi));
    r.seeds.push_back(to_array(seed));
  };
  bool any_doi = false;
  for (std::size_t v = 0; v < grid.voxels() && !any_doi; ++v) any_doi = grid.cell[v] != kOutsideCell && (!doi || doi->values[v] >= 1.0f);

  if (!evenly_spaced) {
    // Trace: the given seeds, or the DOI = 1 centres of the lattice; lines in parallel.
    std::vector<Vec> seeds;
    for (const auto& p : s.seeds) seeds.push_back(to_vec(p));
    if (s.lattice > 0) {
      const VoxelGrid lattice = grid_over(mesh, s.lattice, scene.file);
      for (int k = 0; k < lattice.dims[2]; ++k)
        for (int j = 0; j < lattice.dims[1]; ++j)
          for (int i = 0; i < lattice.dims[0]; ++i) {
            const Vec p = to_vec(lattice.centre(i, j, k));
            if (doi_at(grid, doi, p) >= 1.0) seeds.push_back(p);
          }
      if (seeds.empty()) c["no_doi_seeds"] = 1;
    }
    std::vector<TracedLine> traced(seeds.size());
    std::vector<char> valid(seeds.size(), 0);
    parallel_for(0, seeds.size(), threads, [&](std::size_t i) {
      Vec v0;
      std::int32_t hint = kOutsideCell;
      SampleCounts n;
      if (!sampler.sample(seeds[i], v0, hint, n)) return;
      traced[i] = trace_line(seeds[i], v0, sampler, is, nullptr, 0);
      traced[i].samples.add(n);
      valid[i] = 1;
    });
    for (std::size_t i = 0; i < seeds.size(); ++i) {
      c["seeds_tried"] += 1;
      steps.add(traced[i].steps);
      samples.add(traced[i].samples);
      if (!valid[i]) {
        c["seeds_outside"] += 1;
        continue;
      }
      if (traced[i].points.size() < 2 || int(r.lines.size()) >= s.max_lines) continue;
      c["seeds_accepted"] += 1;
      keep(traced[i], seeds[i]);
    }
  } else if (!any_doi) {
    c["no_doi_seeds"] = 1;
  } else {
    // Jobard–Lefer: candidates from the lines made, in order, then the DOI = 1 lattice.
    const double d_sep = s.separation, d_test = s.d_test();
    PointHash placed(d_sep);
    std::deque<Vec> candidates;
    const int stride = std::max(1, int(std::lround(d_sep / voxel)));
    std::array<int, 3> cursor{stride / 2, stride / 2, stride / 2};
    auto next_lattice = [&](Vec& p) {
      while (cursor[2] < grid.dims[2]) {
        const std::array<int, 3> at = cursor;
        if ((cursor[0] += stride) >= grid.dims[0]) {
          cursor[0] = stride / 2;
          if ((cursor[1] += stride) >= grid.dims[1]) {
            cursor[1] = stride / 2;
            cursor[2] += stride;
          }
        }
        if (at[0] >= grid.dims[0] || at[1] >= grid.dims[1]) continue;
        const std::size_t v = grid.index(at[0], at[1], at[2]);
        if (grid.cell[v] == kOutsideCell || (doi && !(doi->values[v] >= 1.0f))) continue;
        p = to_vec(grid.centre(at[0], at[1], at[2]));
        return true;
      }
      return false;
    };
    while (int(r.lines.size()) < s.max_lines) {
      Vec seed;
      if (!candidates.empty()) {
        seed = candidates.front();
        candidates.pop_front();
      } else if (!next_lattice(seed)) {
        break;
      }
      c["seeds_tried"] += 1;
      if (!(doi_at(grid, doi, seed) >= 1.0) || placed.any_within(seed, d_sep)) continue;
      Vec v0;
      std::int32_t hint = kOutsideCell;
      if (!sampler.sample(seed, v0, hint, samples)) {
        c["seeds_outside"] += 1;
        continue;
      }
      if (v0.norm() < s.min_speed) continue;
      TracedLine t = trace_line(seed, v0, sampler, is, &placed, d_test);
      steps.add(t.steps);
      samples.add(t.samples);
      if (t.points.size() < 2) continue;
      c["seeds_accepted"] += 1;
      for (const Vec& p : t.points) placed.insert(p, 0);
      append_candidates(t.points, d_sep, candidates);
      keep(t, seed);
    }
  }
  if (c["no_doi_seeds"] > 0)
    std::cerr << "warning: " << scene.file << ": streamlines: the DOI is 1 nowhere: no seeds, no lines\n";

  double points = 0, length = 0;
  for (const Polyline& l : r.lines) {
    points += double(l.points.size());
    for (std::size_t i = 1; i < l.points.size(); ++i) length += (to_vec(l.points[i]) - to_vec(l.points[i - 1])).norm();
  }
  c["lines"] = double(r.lines.size());
  c["points"] = points;
  c["steps"] = double(steps.steps);
  c["rejected_steps"] = double(steps.rejected);
  c["velocity_samples"] = double(samples.samples);
  c["mean_line_length"] = r.lines.empty() ? 0.0 : length / double(r.lines.size());
  c["h_max"] = is.h_max;
  if (lookup == VelocityLookup::Table) {
    c["locate_neighbour_hits"] = double(samples.neighbour_hits);
    c["locate_misses"] = double(samples.misses);
    c["locate_walk_steps"] = double(samples.walk_steps);
    c["locate_walk_hits"] = double(samples.walk_hits);
  }
  return r;
}

namespace streamlines_detail {

double point_segment(const Vec& p, const Vec& a, const Vec& b) {
  const Vec ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - a - t * ab).norm();
}

// One half of a line (from its seed outwards) against the analytic path from the same seed.
void half_against_analytic(const std::vector<Vec>& half, double sign, flow::FlowField field, double h_max, double& sum, double& worst,
                           std::size_t& n) {
  if (half.size() < 2) return;
  std::vector<double> arc(half.size(), 0.0);
  for (std::size_t i = 1; i < half.size(); ++i) arc[i] = arc[i - 1] + (half[i] - half[i - 1]).norm();
  const double window = 4 * h_max;
  IntegratorSettings is;
  is.h_max = h_max / 4;
  is.h0 = is.h_max;
  is.h_min = 1e-9;
  is.abs_tolerance = 1e-10;  // summed over a line: far below the distances measured (1e-5 and up)
  is.length = arc.back() + window;
  is.min_speed = 0;
  is.max_steps = 1 << 24;
  const Vec lo = flow::box_lo(), hi = flow::box_hi();
  auto sample = [&](const Vec& p, Vec& v) {
    if ((p.array() < lo.array() - 1e-9).any() || (p.array() > hi.array() + 1e-9).any()) return false;
    v = flow::velocity(field, p);
    return true;
  };
  std::vector<Vec> path{half[0]};
  std::vector<double> path_arc{0.0};
  StepCounts counts;
  integrate(half[0], flow::velocity(field, half[0]), sign, is, sample,
            [&](const Vec& x, const Vec&, double a) {
              path.push_back(x);
              path_arc.push_back(a);
              return End::None;
            },
            counts);
  std::size_t first = 0;
  for (std::size_t i = 1; i < half.size(); ++i) {
    while (first + 1 < path.size() && path_arc[first + 1] < arc[i] - window) ++first;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = first; k + 1 < path.size() && path_arc[k] <= arc[i] + window; ++k)
      best = std::min(best, point_segment(half[i], path[k], path[k + 1]));
    if (path.size() == 1) best = (half[i] - path[0]).norm();
    // The analytic path ended before this arc length (it crawls into a critical point, or leaves
    // the box where the line does not): the distance to the nearest point of the whole path.
    if (!std::isfinite(best)) {
      best = (half[i] - path.back()).norm();
      for (std::size_t k = 0; k + 1 < path.size(); ++k) best = std::min(best, point_segment(half[i], path[k], path[k + 1]));
    }
    sum += best;
    worst = std::max(worst, best);
    ++n;
  }
}

}  // namespace streamlines_detail

void add_analytic_distances(const StreamlineResult& r, const std::string& field_name, double h_max, std::map<std::string, double>& counters) {
  using namespace streamlines_detail;
  const auto field = flow::flow_field_from_name(field_name);
  if (!field) return;
  double sum = 0, worst = 0;
  std::size_t n = 0;
  for (std::size_t l = 0; l < r.lines.size(); ++l) {
    const Vec seed = to_vec(r.seeds[l]);
    const auto& pts = r.lines[l].points;
    if (*field == flow::FlowField::Rotation) {
      const Vec c = flow::box_centre();
      const double r0 = std::hypot(seed.x() - c.x(), seed.y() - c.y());
      for (const auto& p : pts) {
        const double d = std::hypot(std::hypot(p[0] - c.x(), p[1] - c.y()) - r0, p[2] - seed.z());
        sum += d;
        worst = std::max(worst, d);
        ++n;
      }
      continue;
    }
    std::size_t at = 0;
    while (at < pts.size() && to_vec(pts[at]) != seed) ++at;
    if (at == pts.size()) continue;
    std::vector<Vec> forward, backward;
    for (std::size_t i = at; i < pts.size(); ++i) forward.push_back(to_vec(pts[i]));
    for (std::size_t i = at + 1; i-- > 0;) backward.push_back(to_vec(pts[i]));
    half_against_analytic(forward, 1.0, *field, h_max, sum, worst, n);
    half_against_analytic(backward, -1.0, *field, h_max, sum, worst, n);
  }
  counters["analytic_mean_distance"] = n ? sum / double(n) : 0.0;
  counters["analytic_max_distance"] = worst;
}

RenderOutput streamline_output(StreamlineResult r, const FlowScene& scene, const VoxelGrid& grid, const StreamlineSettings& s,
                               bool evenly_spaced, double integrate_ms) {
  RenderOutput out;
  out.counters = r.counters;
  out.counters["integrate_ms"] = integrate_ms;
  add_analytic_distances(r, scene.analytic_field, streamline_max_step(grid, s, evenly_spaced), out.counters);
  out.polylines = std::move(r.lines);
  out.code_path = "cpu";
  return out;
}

// ---- conformance

std::vector<std::string> streamline_report_counters() {
  return {"lines", "points", "steps", "seeds_tried", "analytic_mean_distance", "analytic_max_distance", "ends_separation",
          "ends_loop", "ends_critical", "locate_misses"};
}

std::vector<ConformanceCase> streamline_conformance_cases() {
  using nlohmann::json;
  auto scene = [](const std::string& mode, const std::string& dataset, const json& streamlines) {
    return json{{"technique", "flowfc"}, {"mode", mode}, {"dataset", dataset}, {"grid", 24}, {"streamlines", streamlines}};
  };
  const std::string rotation = "flow:cells=3000,field=rotation,jitter=0.3,seed=3";
  const std::string abc = "flow:cells=3000,field=abc,jitter=0.3,seed=4";
  // Budgets against the reference, measured at grid 24 (table-streamlines: mean, Hausdorff, line
  // count). trace: the same seeds, so the lines differ by the integrators' tolerances only (1e-8
  // against 1e-5 of the diagonal per step): rotation is linear, both take the h_max steps and give
  // the same lines (0, 0); abc 4.1e-4 and 3.6e-3. streamlines: the placement depends on every
  // earlier line (a small path difference moves later seeds): rotation's concentric circles are
  // stable (1.7e-4, 5.8e-3, the same 24 lines); abc is chaotic (8.5e-2, 0.235 ~ d_sep, 51 against
  // 56 lines), so its budget is that of an evenly spaced set of the same density, not of the same
  // lines. A blank output (no lines) has infinite distances and fails every budget.
  const json trace_budget = {{"mean_distance_max", 1e-3}, {"hausdorff_max", 1e-2}, {"line_count_rel_max", 0.0}};
  const json stable_budget = {{"mean_distance_max", 5e-3}, {"hausdorff_max", 5e-2}, {"line_count_rel_max", 0.1}};
  const json chaotic_budget = {{"mean_distance_max", 0.15}, {"hausdorff_max", 0.4}, {"line_count_rel_max", 0.25}};
  // vtkStreamTracer (accelerated/flowfc/vtk_stream_peer.cpp) from the same seeds: single-precision
  // points and its own last step at a wall (it stops short of it); measured worst RK45 on abc,
  // mean 5.7e-3, Hausdorff 0.082.
  const json vtk_budget = {{"mean_distance_max", 0.01}, {"hausdorff_max", 0.1}, {"line_count_rel_max", 0.0}};
  const std::map<std::string, json> vtk_tracers = {{"vtk-stream-tracer-rk4", vtk_budget}, {"vtk-stream-tracer-rk45", vtk_budget}};
  return {
      {"flow-rotation-trace", scene("trace", rotation, {{"lattice", 4}, {"max_length", 4}}), trace_budget, {}, vtk_tracers},
      {"flow-abc-trace", scene("trace", abc, {{"seeds", {{0.3, 0.4, 0.5}, {1.2, 0.6, 0.3}, {1.7, 0.2, 0.8}}}, {"max_length", 2}}),
       trace_budget, {}, vtk_tracers},
      {"flow-rotation-streamlines", scene("streamlines", rotation, {{"separation", 0.25}, {"max_length", 4}}), stable_budget, {}, {}},
      {"flow-abc-streamlines", scene("streamlines", abc, {{"separation", 0.2}, {"max_length", 3}}), chaotic_budget, {}, {}},
  };
}

}  // namespace fcv::flowfc
