// 3D anchoring (thesis §7, TECHNIQUES.md §6): the wire-frame model an instrument's sensor sits on,
// its named parts (the anchors), and the projection of anchors with fcv's camera (core/camera.h;
// the model's bounding box is centred at the origin as the contract's camera expects). The
// instruments themselves are never projected: they are drawn flat at their anchors' projections.
//
// Named parts: a mesh cell attribute "part" (the part index of each cell) and optionally
// "part_kind" (0 tank, 1 column, 2 pump, 3 pipe, datasets/src/procedural_plant.cpp); a part is
// named after its kind and its ordinal among the parts of that kind in index order ("tank0",
// "tank1", "column0", "pump0", "pipe3"), or "part<index>" without "part_kind". Its centre is the
// centre of the bounding box of its cells' points.
#pragma once
#include "core/camera.h"
#include "core/mesh.h"
#include "reference/processvis/process_model.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace fcv::processvis {

inline constexpr const char* kPartAttribute = "part";
inline constexpr const char* kPartKindAttribute = "part_kind";
// The names of the part kinds, indexed by the "part_kind" value.
const std::vector<std::string>& part_kind_names();

// The segments of every Line cell and the edges of every Triangle/Quad/Polygon cell (other cell
// types: their consecutive point pairs), the parts and the bounds. InputError naming `where` for a
// mesh without points or a negative / non-integer part attribute.
WireFrame wire_frame_of(const Mesh& mesh, const std::string& where);

// Index of a part name in wire.part_names, -1 when unknown.
int find_part(const WireFrame& wire, const std::string& name);

// Resolves every sensor's anchor (a named part becomes its centre; InputError naming the file
// and field for an unknown part), each group's anchor (the mean of its sensors'), and warns on
// stderr about anchors outside the model's bounds (more than kAnchorBoundsTolerance of the
// bounding radius outside).
inline constexpr double kAnchorBoundsTolerance = 0.05;
void resolve_anchors(ProcessDescription& description, const WireFrame& wire);
bool anchor_outside_bounds(const WireFrame& wire, const Eigen::Vector3d& p);

// The camera of a frame (the scene's, rotated by rotate_deg_per_frame per frame).
Camera frame_camera(const ProcessScene& scene, int frame);
// A world point on the screen, px.
Eigen::Vector2d project_point(const Camera& camera, const WireFrame& wire, const Eigen::Vector3d& p);

}  // namespace fcv::processvis
