// Procedural meshes with known answers (registered in datasets/procedural.h's registry):
//   flow    a jittered tetrahedral mesh of a box carrying an analytic velocity and scalars
//           (datasets/flow_fields.h; resampling and streamlines have analytic answers; thesis ch. 4)
//   plant   a wire-frame model of a process plant (tanks, pipes, a column) whose named parts are the
//           3D anchors of process instruments (thesis ch. 7)
// Each generator returns the mesh and writes its canonical parameter string ("cells=...,field=...")
// to `canonical`; unknown keys or bad values are InputErrors naming `where`.
#pragma once
#include "core/mesh.h"
#include "datasets/procedural.h"

#include <string>

namespace fcv {

Mesh make_procedural_flow(const ProceduralParams& params, const std::string& where, std::string* canonical);
Mesh make_procedural_plant(const ProceduralParams& params, const std::string& where, std::string* canonical);

}  // namespace fcv
