// The encoder's input: scalar samples at world positions, whatever grid they came from
// (seed paper §4: "the computational grid can be discarded"). Voxels, curvilinear and
// unstructured meshes, scattered points all become a ScalarPoints.
#pragma once
#include "core/dataset.h"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace fcv::rbf {

struct ScalarPoints {
  std::string name;                         // data set and attribute, e.g. "bluntfin:density"
  std::vector<Eigen::Vector3d> positions;   // world coordinates
  std::vector<double> values;
  std::array<Eigen::Vector3d, 2> bounds{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  // {min, max}
  std::array<double, 2> range{0, 0};        // {min, max} of values: errors are relative to it
  // Bytes the field takes in its source form, for "model bytes vs input bytes": values at their
  // source precision, plus float32 positions and 32-bit connectivity when the grid is not implicit.
  std::size_t source_bytes = 0;

  std::size_t size() const { return values.size(); }
  // Recomputes bounds and range.
  void update_extent();
  // InputError naming `where`: empty input, mismatched lengths, non-finite positions or values.
  void validate(const std::string& where) const;
};

// World position origin + (i, j, k) * spacing for every voxel, x fastest.
ScalarPoints points_from_volume(const Volume& volume);

// One scalar attribute of a mesh. `attribute` is a point or cell attribute name (point data
// first); cell data are placed at cell centroids (the mean of the cell's points; for a
// curvilinear grid the mean of the hexahedron's 8 corners). A multi-component attribute needs
// a component: "V[1]", or "V[magnitude]". Empty `attribute`: the first one-component point
// attribute. InputError (naming `where`, listing the attributes) when it does not exist.
ScalarPoints points_from_mesh(const Mesh& mesh, const std::string& attribute, const std::string& where);

// Volume or mesh data set (labels and tables are refused with an InputError).
ScalarPoints points_from_dataset(const Dataset& dataset, const std::string& attribute);

// Sorts the points by (x, y, z, value): the encoder's canonical order, so that the model does
// not depend on the order in which a file lists its points.
void sort_canonically(ScalarPoints& points);

}  // namespace fcv::rbf
