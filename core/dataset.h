// A loaded data set: one of fcv's data types plus where it came from.
#pragma once
#include "core/image.h"
#include "core/mesh.h"
#include "core/table.h"
#include "core/volume.h"

#include <string>
#include <variant>

namespace fcv {

// A 2D image read as data (semantic depth of field blurs photographs and drawings): float RGBA,
// premultiplied (core/image.h).
struct Picture {
  std::string name;
  Image image;
};

using Data = std::variant<Volume, LabelVolume, Mesh, Table, Picture>;

struct Dataset {
  std::string name;    // registry name (with parameters) or file path
  std::string format;  // "nrrd", "metaimage", "nifti", "vtk-legacy", "vtk-xml", "plot3d", "exodus", "csv", "image", "procedural"
  std::string source;  // file path, or the generator's parameter string
  Data data;

  const Volume* volume() const { return std::get_if<Volume>(&data); }
  const LabelVolume* label_volume() const { return std::get_if<LabelVolume>(&data); }
  const Mesh* mesh() const { return std::get_if<Mesh>(&data); }
  const Table* table() const { return std::get_if<Table>(&data); }
  const Picture* picture() const { return std::get_if<Picture>(&data); }
  const char* kind() const;  // "volume", "labels", "mesh", "curvilinear", "table", "image"
};

}  // namespace fcv
