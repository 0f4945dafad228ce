// 3D anchoring: the wire frame of a model mesh, its named parts and the anchors' projections
// (anchoring.h; thesis §7, TECHNIQUES.md §6).
#include "reference/processvis/anchoring.h"

#include "core/error.h"

#include <cmath>
#include <iostream>
#include <limits>
#include <map>

namespace fcv::processvis {

const std::vector<std::string>& part_kind_names() {
  static const std::vector<std::string> names = {"tank", "column", "pump", "pipe"};
  return names;
}

namespace {

// A non-negative integer attribute value, or InputError naming the attribute.
int anchoring_part_value(const Attribute& a, std::size_t cell, const std::string& where) {
  const double v = a.get(cell);
  if (!(v >= 0) || v != std::floor(v) || v > double(std::numeric_limits<int>::max()))
    fail_input(where, "cell attribute '" + a.name + "' of cell " + std::to_string(cell) + ": expected an integer >= 0, got " +
                          std::to_string(v));
  return int(v);
}

}  // namespace

WireFrame wire_frame_of(const Mesh& mesh, const std::string& where) {
  if (mesh.points.empty()) fail_input(where, "the model has no points");
  WireFrame w;
  w.bounds = mesh.bounds();
  w.centre = 0.5 * (w.bounds[0] + w.bounds[1]);
  w.radius = std::max(0.5 * (w.bounds[1] - w.bounds[0]).norm(), 1e-9);
  const std::size_t cells = mesh.is_structured() ? 0 : mesh.cell_count();
  for (std::size_t c = 0; c < cells; ++c) {
    const auto b = std::size_t(mesh.cell_offsets[c]), e = std::size_t(mesh.cell_offsets[c + 1]);
    const std::size_t n = e - b;
    if (n < 2) continue;
    const bool closed = mesh.cell_types[c] == CellType::Triangle || mesh.cell_types[c] == CellType::Quad ||
                        mesh.cell_types[c] == CellType::Polygon;
    const std::size_t edges = closed ? n : n - 1;
    for (std::size_t i = 0; i < edges; ++i)
      w.segments.push_back({mesh.points[std::size_t(mesh.connectivity[b + i])],
                            mesh.points[std::size_t(mesh.connectivity[b + (i + 1) % n])]});
  }
  const Attribute* part = mesh.find_cell_attribute(kPartAttribute);
  if (!part || cells == 0) return w;
  const Attribute* kind = mesh.find_cell_attribute(kPartKindAttribute);
  // Per part index: its kind and its points' bounds, in index order.
  struct PartInfo {
    int kind = -1;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = -Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  };
  std::map<int, PartInfo> parts;
  for (std::size_t c = 0; c < cells; ++c) {
    PartInfo& p = parts[anchoring_part_value(*part, c, where)];
    if (kind) {
      const int k = anchoring_part_value(*kind, c, where);
      if (k >= int(part_kind_names().size()))
        fail_input(where, "cell attribute 'part_kind' of cell " + std::to_string(c) + ": expected 0.." +
                              std::to_string(part_kind_names().size() - 1));
      p.kind = k;
    }
    for (auto i = mesh.cell_offsets[c]; i < mesh.cell_offsets[c + 1]; ++i) {
      const Eigen::Vector3d& q = mesh.points[std::size_t(mesh.connectivity[std::size_t(i)])];
      p.lo = p.lo.cwiseMin(q);
      p.hi = p.hi.cwiseMax(q);
    }
  }
  std::vector<int> ordinal(part_kind_names().size(), 0);
  for (const auto& [index, p] : parts) {
    w.part_names.push_back(p.kind >= 0 ? part_kind_names()[std::size_t(p.kind)] + std::to_string(ordinal[std::size_t(p.kind)]++)
                                       : "part" + std::to_string(index));
    w.part_centres.push_back(0.5 * (p.lo + p.hi));
  }
  return w;
}

int find_part(const WireFrame& wire, const std::string& name) {
  for (std::size_t i = 0; i < wire.part_names.size(); ++i)
    if (wire.part_names[i] == name) return int(i);
  return -1;
}

bool anchor_outside_bounds(const WireFrame& wire, const Eigen::Vector3d& p) {
  const double slack = kAnchorBoundsTolerance * wire.radius;
  for (int k = 0; k < 3; ++k)
    if (p[k] < wire.bounds[0][k] - slack || p[k] > wire.bounds[1][k] + slack) return true;
  return false;
}

void resolve_anchors(ProcessDescription& d, const WireFrame& wire) {
  for (std::size_t s = 0; s < d.sensors.size(); ++s) {
    SensorSpec& sensor = d.sensors[s];
    const std::string field = d.file + ": sensors[" + std::to_string(s) + "].anchor";
    if (!sensor.anchor_part.empty()) {
      const int p = find_part(wire, sensor.anchor_part);
      if (p < 0) {
        std::string known;
        for (const auto& n : wire.part_names) known += (known.empty() ? "" : ", ") + n;
        throw InputError(field + ": the model has no part '" + sensor.anchor_part + "' (parts: " +
                         (known.empty() ? "none" : known) + ")");
      }
      sensor.anchor = wire.part_centres[std::size_t(p)];
    } else if (anchor_outside_bounds(wire, sensor.anchor)) {
      std::cerr << "warning: " << field << ": anchor (" << sensor.anchor.x() << ", " << sensor.anchor.y() << ", "
                << sensor.anchor.z() << ") lies outside the model's bounds\n";
    }
  }
  for (SensorGroup& g : d.groups) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int s : g.sensors) sum += d.sensors[std::size_t(s)].anchor;
    g.anchor = g.sensors.empty() ? wire.centre : Eigen::Vector3d(sum / double(g.sensors.size()));
  }
}

Camera frame_camera(const ProcessScene& scene, int frame) {
  return Camera(scene.frame_camera(frame), scene.wire.radius, scene.width, scene.height);
}

Eigen::Vector2d project_point(const Camera& camera, const WireFrame& wire, const Eigen::Vector3d& p) {
  return camera.project(p - wire.centre);
}

}  // namespace fcv::processvis
