// The procedural unstructured flow (datasets/procedural_meshes.h, datasets/flow_fields.h: the mesh
// and the fields are defined there): a box of jittered tetrahedra (or hexahedra) carrying an
// analytic velocity, pressure and temperature at its points, so that resampling, derived
// attributes and streamlines have analytic answers (thesis ch. 4, TECHNIQUES.md §3). Points and
// cells are generated in parallel, each from its own index (the same mesh for any thread count).
#include "datasets/flow_fields.h"
#include "datasets/param_reader.h"
#include "datasets/procedural_meshes.h"

#include "core/parallel.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace fcv {

namespace procedural_flow_detail {

constexpr long kMaxCells = 2000000;
constexpr long kDefaultCells = 10000;  // small: `fcv list datasets` generates the defaults
constexpr double kDefaultJitter = 0.3;
constexpr double kMaxJitter = 0.49;    // below 1/2: no tetrahedron inverts (flow_fields.h)
constexpr std::uint64_t kJitterStream = 3;
constexpr std::size_t kBlock = 1 << 14;

// Hexahedron corners (VTK order) as cube offsets (di, dj, dk).
constexpr int kHexOffsets[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
// The Freudenthal/Kuhn split: one tetrahedron per order of the three axes, walking from corner
// (0, 0, 0) to (1, 1, 1) one axis at a time.
constexpr int kAxisOrders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};

// Removes the cells whose centroid lies within `radius` of the box's centre (a hole in the mesh:
// its voxels are outside every cell); the points stay.
void cut_hole(Mesh& mesh, double radius) {
  std::vector<std::int64_t> connectivity;
  std::vector<CellType> types;
  std::vector<std::int64_t> offsets{0};
  for (std::size_t c = 0; c < mesh.cell_types.size(); ++c) {
    const auto b = mesh.connectivity.begin() + mesh.cell_offsets[c], e = mesh.connectivity.begin() + mesh.cell_offsets[c + 1];
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (auto it = b; it != e; ++it) centroid += mesh.points[std::size_t(*it)];
    centroid /= double(e - b);
    if ((centroid - flow::box_centre()).norm() < radius) continue;
    connectivity.insert(connectivity.end(), b, e);
    types.push_back(mesh.cell_types[c]);
    offsets.push_back(std::int64_t(connectivity.size()));
  }
  mesh.connectivity = std::move(connectivity);
  mesh.cell_types = std::move(types);
  mesh.cell_offsets = std::move(offsets);
}

}  // namespace procedural_flow_detail

Mesh make_procedural_flow(const ProceduralParams& params, const std::string& where, std::string* canonical) {
  using namespace procedural_flow_detail;
  ParamReader r(params, "flow", where);
  const long requested = r.integer("cells", kDefaultCells, 1, kMaxCells);
  const bool tets = r.choice("cell", "tet", {"tet", "hex"}) == "tet";
  const flow::FlowField field = *flow::flow_field_from_name(r.choice("field", "rotation", {"rotation", "abc", "uniform", "saddle"}));
  const std::uint64_t seed = std::uint64_t(r.integer("seed", 1, 0, 1000000000));
  const double jitter = r.number("jitter", kDefaultJitter, 0, kMaxJitter);
  const double hole = r.number("hole", 0, 0, 1);
  const std::string parameters = r.finish();
  if (canonical) *canonical = parameters;

  const int per_cube = tets ? 6 : 1;
  const Eigen::Vector3d lo = flow::box_lo(), extent = flow::box_hi() - flow::box_lo();
  const int m = std::max(1, int(std::lround(std::cbrt(double(requested) / (2.0 * per_cube)))));
  const std::array<int, 3> n{int(std::lround(extent.x() * m)), int(std::lround(extent.y() * m)), int(std::lround(extent.z() * m))};
  const double h = 1.0 / m;
  const std::size_t px = std::size_t(n[0]) + 1, py = std::size_t(n[1]) + 1, pz = std::size_t(n[2]) + 1;
  const std::size_t cubes = std::size_t(n[0]) * std::size_t(n[1]) * std::size_t(n[2]);
  auto point_index = [&](std::size_t i, std::size_t j, std::size_t k) { return i + px * (j + py * k); };

  Mesh mesh;
  mesh.points.resize(px * py * pz);
  Attribute velocity{"velocity", 3, std::vector<double>(mesh.points.size() * 3)};
  Attribute pressure{"pressure", 1, std::vector<double>(mesh.points.size())};
  Attribute temperature{"temperature", 1, std::vector<double>(mesh.points.size())};
  parallel_for(0, (mesh.points.size() + kBlock - 1) / kBlock, 0, [&](std::size_t b) {
    for (std::size_t p = b * kBlock; p < std::min(mesh.points.size(), (b + 1) * kBlock); ++p) {
      const std::array<std::size_t, 3> g{p % px, (p / px) % py, p / (px * py)};
      Eigen::Vector3d x;
      for (int a = 0; a < 3; ++a) {
        const bool on_face = g[std::size_t(a)] == 0 || g[std::size_t(a)] == std::size_t(n[std::size_t(a)]);
        const double offset = on_face ? 0.0 : jitter * h * (procedural_uniform(seed, kJitterStream, std::uint64_t(a), p) - 0.5);
        x[a] = lo[a] + double(g[std::size_t(a)]) * h + offset;
      }
      mesh.points[p] = x;
      const Eigen::Vector3d v = flow::velocity(field, x);
      for (int c = 0; c < 3; ++c) velocity.values[p * 3 + std::size_t(c)] = v[c];
      pressure.values[p] = flow::pressure(x);
      temperature.values[p] = flow::temperature(x);
    }
  });

  const std::size_t cells = cubes * std::size_t(per_cube), per_cell = tets ? 4 : 8;
  mesh.cell_types.assign(cells, tets ? CellType::Tetra : CellType::Hexahedron);
  mesh.cell_offsets.resize(cells + 1);
  mesh.connectivity.resize(cells * per_cell);
  parallel_for(0, (cubes + kBlock - 1) / kBlock, 0, [&](std::size_t b) {
    for (std::size_t q = b * kBlock; q < std::min(cubes, (b + 1) * kBlock); ++q) {
      const std::size_t i = q % std::size_t(n[0]), j = (q / std::size_t(n[0])) % std::size_t(n[1]),
                        k = q / (std::size_t(n[0]) * std::size_t(n[1]));
      std::int64_t* out = mesh.connectivity.data() + q * std::size_t(per_cube) * per_cell;
      if (tets) {
        for (const auto& order : kAxisOrders) {
          std::array<std::size_t, 3> at{i, j, k};
          *out++ = std::int64_t(point_index(at[0], at[1], at[2]));
          for (int step : order) {
            ++at[std::size_t(step)];
            *out++ = std::int64_t(point_index(at[0], at[1], at[2]));
          }
        }
      } else {
        for (const auto& o : kHexOffsets) *out++ = std::int64_t(point_index(i + std::size_t(o[0]), j + std::size_t(o[1]), k + std::size_t(o[2])));
      }
      for (std::size_t c = q * std::size_t(per_cube); c < (q + 1) * std::size_t(per_cube); ++c)
        mesh.cell_offsets[c + 1] = std::int64_t((c + 1) * per_cell);
    }
  });
  mesh.point_data = {std::move(velocity), std::move(pressure), std::move(temperature)};
  if (hole > 0) cut_hole(mesh, hole);
  return mesh;
}

}  // namespace fcv
