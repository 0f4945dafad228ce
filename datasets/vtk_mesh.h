// fcv meshes as VTK data sets, for the peers that run VTK's filters on fcv's data (the flowfc
// resampling peers). The one conversion write_vtu uses too (datasets/src/vtk_io.cpp).
#pragma once
#include "core/mesh.h"

#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

namespace fcv {

// Points (double), cells (VTK types and node order; a curvilinear grid's implied hexahedra) and
// every point and cell attribute.
vtkSmartPointer<vtkUnstructuredGrid> mesh_to_vtk(const Mesh& mesh);

}  // namespace fcv
