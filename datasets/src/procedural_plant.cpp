// The procedural process plant "plant:tanks=T,pumps=P,circle=C" (datasets/procedural_meshes.h;
// thesis ch. 7, TECHNIQUES.md §6): a wire-frame model made of Line cells only, in metres, z up:
//   tank k   (k < T)   a vertical cylinder of radius 1 and height 3 at (3 k, 0, 0): bottom and top
//                      circles of C segments and 4 vertical edges;
//   column0            a distillation column of radius 0.6 and height 8 at (3 T + 1, 0, 0): circles
//                      at every 2 m and 4 vertical edges;
//   pump p   (p < P)   a 0.8 m cube centred at (x_p, -3, 0.4), x_p = 3 (T - 1) (p + 1) / (P + 1);
//   pipe k   (k < T)   from tank k's side (3 k, -1, 0.4) to y = -2.2, along y = -2.2 to the nearest
//                      pump's x, and into that pump's back face (y = -2.6);
//   pipe T             the header: up from tank 0's top (0, 0, 3) to z = 3.6, along x to the column's
//                      side (3 T + 0.4, 0, 3.6).
// Cell attributes (processvis' anchoring.h names parts with them): "part" = the part's index in
// the order tanks, column, pumps, pipes; "part_kind" = 0 tank, 1 column, 2 pump, 3 pipe. So the
// named parts are tank0..tank{T-1}, column0, pump0..pump{P-1}, pipe0..pipe{T}; a part's anchor
// is the centre of its points' bounding box.
#include "core/error.h"
#include "datasets/param_reader.h"
#include "datasets/procedural_meshes.h"

#include <cmath>
#include <numbers>

namespace fcv {

namespace procedural_plant_detail {

constexpr long kDefaultTanks = 4, kMaxTanks = 64, kDefaultPumps = 2, kMaxPumps = 64, kDefaultCircle = 16, kMaxCircle = 256;
constexpr double kTankSpacing = 3, kTankRadius = 1, kTankHeight = 3;
constexpr double kColumnGap = 1, kColumnRadius = 0.6, kColumnHeight = 8, kColumnRingStep = 2;
constexpr double kPumpY = -3, kPumpSize = 0.8;
constexpr double kPipeZ = 0.4, kPipeRunY = -2.2, kHeaderZ = 3.6;
enum PartKind { kTank = 0, kColumn = 1, kPump = 2, kPipe = 3 };

// Appends Line cells to the mesh, each tagged with its part.
struct PlantBuilder {
  Mesh mesh;
  std::vector<double> part, kind;
  int next_part = 0;

  void segment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, int part_index, PartKind k) {
    const auto i = std::int64_t(mesh.points.size());
    mesh.points.push_back(a);
    mesh.points.push_back(b);
    mesh.connectivity.push_back(i);
    mesh.connectivity.push_back(i + 1);
    mesh.cell_types.push_back(CellType::Line);
    mesh.cell_offsets.push_back(std::int64_t(mesh.connectivity.size()));
    part.push_back(part_index);
    kind.push_back(k);
  }
  void path(const std::vector<Eigen::Vector3d>& pts, int part_index, PartKind k) {
    for (std::size_t i = 1; i < pts.size(); ++i) segment(pts[i - 1], pts[i], part_index, k);
  }
  void circle(const Eigen::Vector3d& c, double r, int segments, int part_index, PartKind k) {
    std::vector<Eigen::Vector3d> pts;
    for (int s = 0; s <= segments; ++s) {
      const double a = 2 * std::numbers::pi * s / segments;
      pts.push_back(c + Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0));
    }
    path(pts, part_index, k);
  }
  // A vertical cylinder: circles at z0 + every `ring_step` up to the top, four vertical edges.
  void cylinder(const Eigen::Vector3d& base, double r, double height, double ring_step, int segments, PartKind k) {
    const int p = next_part++;
    for (double z = 0; z <= height + 1e-9; z += ring_step) circle(base + Eigen::Vector3d(0, 0, z), r, segments, p, k);
    for (int q = 0; q < 4; ++q) {
      const double a = 0.5 * std::numbers::pi * q;
      const Eigen::Vector3d o(r * std::cos(a), r * std::sin(a), 0);
      segment(base + o, base + o + Eigen::Vector3d(0, 0, height), p, k);
    }
  }
  void cube(const Eigen::Vector3d& c, double size) {
    const int p = next_part++;
    const double h = 0.5 * size;
    auto corner = [&](int i) -> Eigen::Vector3d { return c + Eigen::Vector3d(i & 1 ? h : -h, i & 2 ? h : -h, i & 4 ? h : -h); };
    for (int i = 0; i < 8; ++i)
      for (int bit : {1, 2, 4})
        if (!(i & bit)) segment(corner(i), corner(i | bit), p, kPump);
  }
};

}  // namespace procedural_plant_detail

Mesh make_procedural_plant(const ProceduralParams& params, const std::string& where, std::string* canonical) {
  using namespace procedural_plant_detail;
  ParamReader r(params, "plant", where);
  const int tanks = int(r.integer("tanks", kDefaultTanks, 1, kMaxTanks));
  const int pumps = int(r.integer("pumps", kDefaultPumps, 1, kMaxPumps));
  const int circle = int(r.integer("circle", kDefaultCircle, 3, kMaxCircle));
  const std::string parameters = r.finish();
  if (canonical) *canonical = parameters;

  PlantBuilder b;
  for (int k = 0; k < tanks; ++k) b.cylinder({kTankSpacing * k, 0, 0}, kTankRadius, kTankHeight, kTankHeight, circle, kTank);
  const double column_x = kTankSpacing * tanks + kColumnGap;
  b.cylinder({column_x, 0, 0}, kColumnRadius, kColumnHeight, kColumnRingStep, circle, kColumn);
  std::vector<double> pump_x;
  for (int p = 0; p < pumps; ++p) {
    pump_x.push_back(kTankSpacing * (tanks - 1) * (p + 1) / (pumps + 1));
    b.cube({pump_x.back(), kPumpY, 0.5 * kPumpSize}, kPumpSize);
  }
  for (int k = 0; k < tanks; ++k) {
    const double x = kTankSpacing * k;
    double nearest = pump_x.front();
    for (double px : pump_x)
      if (std::abs(px - x) < std::abs(nearest - x)) nearest = px;
    b.path({{x, -kTankRadius, kPipeZ}, {x, kPipeRunY, kPipeZ}, {nearest, kPipeRunY, kPipeZ}, {nearest, kPumpY + 0.5 * kPumpSize, kPipeZ}},
           b.next_part++, kPipe);
  }
  b.path({{0, 0, kTankHeight}, {0, 0, kHeaderZ}, {column_x - kColumnRadius, 0, kHeaderZ}}, b.next_part++, kPipe);
  b.mesh.name = "plant";
  b.mesh.cell_data.push_back({"part", 1, std::move(b.part)});
  b.mesh.cell_data.push_back({"part_kind", 1, std::move(b.kind)});
  b.mesh.validate(where);
  return std::move(b.mesh);
}

}  // namespace fcv
