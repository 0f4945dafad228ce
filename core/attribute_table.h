// A mesh's attributes as a table (parallel coordinates and scatterplots of CFD data, thesis ch. 4
// and 5): one row per point or per cell.
#pragma once
#include "core/mesh.h"
#include "core/table.h"

namespace fcv {

enum class AttributeSite { Points, Cells };

// Columns: x, y, z (the point, or the cell's centroid: the mean of its points), then each
// attribute of the site: a scalar under its name, a k-vector as name[0] .. name[k-1] and its
// magnitude |name|. At the cells, an attribute given at the points is averaged over each cell's
// points (the rule of VTK's vtkPointDataToCellData); at the points, cell attributes are left out
// (a point has no single value of them). Curvilinear grids have their implied hexahedra.
Table attribute_table(const Mesh& mesh, AttributeSite site);

}  // namespace fcv
