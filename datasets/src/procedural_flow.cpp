// Placeholder until the flow generator lands (datasets/procedural_meshes.h): one unit tetrahedron.
#include "datasets/procedural_meshes.h"

namespace fcv {

Mesh make_procedural_flow(const ProceduralParams&, const std::string&, std::string* canonical) {
  if (canonical) *canonical = "placeholder=1";
  Mesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.cell_types = {CellType::Tetra};
  m.cell_offsets = {0, 4};
  m.connectivity = {0, 1, 2, 3};
  return m;
}

}  // namespace fcv
