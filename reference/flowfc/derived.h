// Derived attributes of a flow mesh on request (thesis §4.1, TECHNIQUES.md §3: "derived
// attributes: |v|, components, vorticity magnitude, lambda2, gradient magnitude of any scalar").
// |v| and the components already come with every vector attribute in the cells' table
// (core/attribute_table.h); what needs the mesh's geometry is computed here, at the points:
//   "vorticity(V)"  the curl of the 3-vector point attribute V -> point attribute "vorticity"
//                   (a 3-vector: the table then has |vorticity|)
//   "lambda2(V)"    Jeong & Hussain's lambda2 of V -> "lambda2" (datasets/flow_fields.h
//                   lambda2_of_gradient: the middle eigenvalue of S^2 + Omega^2)
//   "gradient(S)"   the gradient of the scalar point attribute S -> "grad S" (a 3-vector: the
//                   table then has |grad S|)
// Gradients at a point: the volume-weighted mean of the linear gradients of the tetrahedra of
// the cells around it (each cell's decomposition, flow_cells.h cell_tet_indices; the centroid
// carries the mean of its cell's point values). Exact for linear fields on any mesh; first order
// otherwise. Zero-volume tetrahedra and cells with repeated points add nothing.
#pragma once
#include "core/mesh.h"

#include <string>
#include <vector>

namespace fcv::flowfc {

// The gradient of every component of a point attribute at every point: values[(p * k + c) * 3 + a]
// = d(component c) / d(axis a) at point p, k = the attribute's components. Points in no volume
// cell get 0. Threaded; the same result for any thread count.
std::vector<double> point_gradients(const Mesh& mesh, const Attribute& attribute, int threads);

// The name of the attribute a request adds ("vorticity", "lambda2", "grad pressure").
// InputError naming `where` ("<file>: derived[i]") for a malformed request, an unknown or
// cell-only source attribute, or one with the wrong number of components.
std::string derived_attribute_name(const std::string& request, const Mesh& mesh, const std::string& where);

// Adds every requested attribute to the mesh's point data, in order (a later request may use an
// earlier one's result, e.g. "gradient(lambda2)"). InputError as above; also when the name it
// would add exists already.
void add_derived_attributes(Mesh& mesh, const std::vector<std::string>& requests, const std::string& where, int threads);

}  // namespace fcv::flowfc
