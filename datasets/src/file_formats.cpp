// Which reader or writer a file name calls for.
#include "core/error.h"
#include "core/text.h"
#include "datasets/readers.h"
#include "datasets/registry.h"

#include <algorithm>
#include <cmath>

namespace fcv {
namespace {

namespace fs = std::filesystem;

// ".nii.gz" counts as one extension.
std::string extension_of(const fs::path& path) {
  const std::string name = lower(path.filename().string());
  if (name.size() > 7 && name.ends_with(".nii.gz")) return ".nii.gz";
  return lower(path.extension().string());
}

bool is_plot3d(const fs::path& path) {
  const std::string ext = extension_of(path);
  if (ext == ".xyz" || ext == ".x") return true;
  // A generic ".bin" is PLOT3D when it is the xyz file of a pair ("bluntfinxyz.bin").
  return ext == ".bin" && lower(path.stem().string()).find("xyz") != std::string::npos;
}

const char* const kReadable = ".nhdr .nrrd .mhd .mha .nii .nii.gz .vtk .vti .vts .vtr .vtu .vtp .xyz/.x/*xyz.bin (PLOT3D) .ex2 .exo .e .csv .png .jpg .jpeg .tif .tiff .exr";

// A 2D image through OpenImageIO (core/image.h), its values checked: an EXR may hold NaN or inf.
Picture read_picture(const fs::path& path) {
  Picture p;
  p.name = path.stem().string();
  p.image = read_image(path);
  std::size_t bad = 0, first = 0;
  for (std::size_t i = 0; i < p.image.pixels.size(); ++i)
    if (!std::isfinite(p.image.pixels[i]) && bad++ == 0) first = i;
  if (bad) {
    const std::size_t px = first / 4;
    fail_input(path.string(), std::to_string(bad) + " NaN/Inf values, the first at pixel (" + std::to_string(px % std::size_t(p.image.width)) +
                                  ", " + std::to_string(px / std::size_t(p.image.width)) + "): expected finite colours");
  }
  return p;
}

}  // namespace

std::string format_of_file(const fs::path& path) {
  const std::string ext = extension_of(path);
  if (ext == ".nhdr" || ext == ".nrrd") return "nrrd";
  if (ext == ".mhd" || ext == ".mha") return "metaimage";
  if (ext == ".nii" || ext == ".nii.gz") return "nifti";
  if (ext == ".vtk") return "vtk-legacy";
  if (ext == ".vti" || ext == ".vts" || ext == ".vtr" || ext == ".vtu" || ext == ".vtp") return "vtk-xml";
  if (is_plot3d(path)) return "plot3d";
  if (ext == ".ex2" || ext == ".exo" || ext == ".e" || ext == ".exii") return "exodus";
  if (ext == ".csv") return "csv";
  if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tif" || ext == ".tiff" || ext == ".exr") return "image";
  fail_input(path.string(), "unknown file type '" + (ext.empty() ? path.filename().string() : ext) + "', expected one of " + kReadable);
}

Data read_file_as(const fs::path& path, VoxelKind kind) {
  const std::string format = format_of_file(path);
  std::error_code ec;
  if (!fs::exists(path, ec)) fail_input(path.string(), ec ? "cannot access: " + ec.message() : std::string("no such file"));
  if (format == "nrrd") return read_nrrd(path, kind);
  if (format == "metaimage") return read_metaimage(path, kind);
  if (format == "nifti") return read_nifti(path, kind);
  if (format == "vtk-legacy") return read_vtk_legacy(path, kind);
  if (format == "vtk-xml") return read_vtk_xml(path, kind);
  if (kind == VoxelKind::Labels) fail_input(path.string(), "a " + format + " file holds a mesh, table or image, expected a label volume");
  if (format == "image") return read_picture(path);
  if (format == "plot3d") return read_plot3d(path, plot3d_q_file(path));
  if (format == "exodus") return read_exodus(path);
  return read_csv(path);
}

Dataset read_data_file(const fs::path& path) {
  Dataset d;
  d.name = path.string();
  d.format = format_of_file(path);
  d.source = path.string();
  d.data = read_file_as(path, VoxelKind::Scalars);
  return d;
}

void write_data_file(const Dataset& dataset, const fs::path& path) {
  const std::string ext = extension_of(path);
  const std::string kind = dataset.kind();
  auto wrong = [&](const std::string& suitable) {
    fail_input(path.string(), "cannot write " + std::string(kind == "labels" ? "a label volume" : kind == "volume" ? "a volume" : kind == "table" ? "a table" : kind == "image" ? "an image" : "a " + kind + " mesh") +
                                  " as '" + (ext.empty() ? path.filename().string() : ext) + "', expected " + suitable);
  };
  if (const Volume* v = dataset.volume()) {
    if (ext == ".vti") return write_vti(*v, path);
    if (ext == ".nhdr") return write_nhdr(*v, path);
    wrong(".vti or .nhdr");
  }
  if (const LabelVolume* l = dataset.label_volume()) {
    if (ext == ".vti") return write_vti(*l, path);
    if (ext == ".nhdr") return write_nhdr(*l, path);
    wrong(".vti or .nhdr");
  }
  if (const Mesh* m = dataset.mesh()) {
    if (ext == ".vtu") return write_vtu(*m, path);
    if (ext == ".vts" && m->is_structured()) return write_vts(*m, path);
    wrong(m->is_structured() ? ".vts or .vtu" : ".vtu (a .vts holds curvilinear grids only)");
  }
  if (const Picture* p = dataset.picture()) {
    if (ext == ".png" || ext == ".exr") return write_image(p->image, path);
    wrong(".png or .exr");
  }
  if (ext == ".csv") return write_csv(*dataset.table(), path);
  wrong(".csv");
}

}  // namespace fcv
