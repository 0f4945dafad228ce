// A flowfc scene (scenes/flowfc/README.md; thesis ch. 4, TECHNIQUES.md §3): a mesh with its
// attributes and the derived ones asked for, the cells' attribute table the brushes read (one
// brush language with parcoords: core/brush.h), and what the mode needs:
//   "resample"     the grid (resample.h): cell per voxel, the "lookup" attributes and the DOI;
//   "brush"        the DOI per cell (rows, written as .csv or on the mesh as .vtu);
//   "scatterplot"  the linked view of two attributes with the DOI as colour (scatterplot.h);
//   part 2 ("streamlines", "trace", "isosurface", "render"; reference_modes.h): the grid as for
//   "resample", and the mode's own fields ("streamlines", "mappings", "render"), which the
//   mode's files parse.
#pragma once
#include "core/brush.h"
#include "core/mesh.h"
#include "core/scene.h"
#include "core/table.h"
#include "reference/flowfc/resample.h"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace fcv::flowfc {

struct FlowScene {
  std::string file;                       // the scene file, for messages
  std::string mode;                       // "resample", "brush", "scatterplot", or a part-2 mode
  std::shared_ptr<const Mesh> mesh;       // the data set with its derived attributes added
  std::shared_ptr<const Table> cells;     // attribute_table(*mesh, AttributeSite::Cells)
  AxisView view;                          // default_axis_view(*cells): the brushes' columns
  std::optional<BrushSet> brushes;        // "brushes": a brush file or an inline brush document
  int longest_side = 512;                 // "grid": voxels along the longest side (resample)
  std::vector<std::string> lookup;        // "lookup": attributes looked up into the grid
  std::vector<CellArray> lookup_cells;    // ... their values per cell (every mode but brush and scatterplot; computed while loading)
  std::string analytic_field;             // the procedural flow's field ("rotation", ...); empty otherwise
};

// Parses the technique fields ("derived", "grid", "lookup", "brushes", "doi", "scatterplot") and
// loads the data set (a mesh, or a curvilinear grid). Throws InputError naming the scene file and
// the field: a data set that is not a mesh, an unknown attribute in "lookup" or "derived", a brush
// on an unknown attribute, a grid size below 1 or beyond memory.
FlowScene load_flow_scene(const Scene& scene);

// The DOI per cell of the scene's brushes, by the row-wise reference (brush_doi_of_row) or the
// block evaluator (brush_doi); all 1 when the scene has no brushes.
std::vector<double> doi_per_cell_reference(const FlowScene& scene);
std::vector<double> doi_per_cell_blocked(const FlowScene& scene, int threads);

}  // namespace fcv::flowfc
