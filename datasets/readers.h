// Readers and writers of data files, landing in fcv's own types (core/dataset.h).
//
// Every reader is strict: whatever does not match what the file says (short or long raw data,
// zero sizes, unknown types, NaN/Inf samples, out-of-range mesh indices, ragged CSV rows) is an
// InputError naming the file and the field or line. VTK does the work for the VTK-family formats
// (MetaImage, NIfTI, legacy and XML VTK, PLOT3D, ExodusII); its errors become InputErrors too.
// VTK headers stay inside datasets/src/*.cpp.
#pragma once
#include "core/dataset.h"
#include "core/geometry.h"
#include "core/voxel_grid.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace fcv {

// What a volume file's samples are read as: scalar values (Volume) or integer labels
// (LabelVolume; every sample must be an integer in [0, 65535]).
enum class VoxelKind { Scalars, Labels };

// ---- volumes ------------------------------------------------------------------------------
// NRRD, detached header (.nhdr) or attached (.nrrd); 3-D, encodings raw and gzip.
Data read_nrrd(const std::filesystem::path& path, VoxelKind kind = VoxelKind::Scalars);
// MetaImage .mhd (raw or zlib-compressed data file) and .mha.
Data read_metaimage(const std::filesystem::path& path, VoxelKind kind = VoxelKind::Scalars);
// NIfTI-1/2 .nii and .nii.gz (orientation matrices are not applied: index space × pixdim).
Data read_nifti(const std::filesystem::path& path, VoxelKind kind = VoxelKind::Scalars);

// ---- VTK files: image data -> Volume (or LabelVolume), structured/rectilinear grid ->
// curvilinear Mesh, unstructured grid and poly data -> Mesh ---------------------------------
Data read_vtk_legacy(const std::filesystem::path& path, VoxelKind kind = VoxelKind::Scalars);
Data read_vtk_xml(const std::filesystem::path& path, VoxelKind kind = VoxelKind::Scalars);  // .vti .vts .vtr .vtu .vtp

// ---- meshes -------------------------------------------------------------------------------
// PLOT3D, single grid, 3-D, binary big-endian without record markers or IBLANK (the bundled
// blunt fin). The q file (empty: geometry only) adds point attributes density, momentum (3
// components) and energy.
Mesh read_plot3d(const std::filesystem::path& xyz, const std::filesystem::path& q);
// The q file belonging to an xyz file: "bluntfinxyz.bin" -> "bluntfinq.bin", "a.xyz" -> "a.q";
// empty if there is none beside it.
std::filesystem::path plot3d_q_file(const std::filesystem::path& xyz);
// ExodusII: all element blocks merged into one Mesh, with every point and cell variable of the
// first time step.
Mesh read_exodus(const std::filesystem::path& path);

// ---- tables -------------------------------------------------------------------------------
// What an empty field in a numeric column means.
enum class EmptyField {
  Error,    // InputError naming the line and column
  Missing,  // a missing value, stored as NaN
};
// CSV with a header row (RFC 4180 quoting). A column is numeric if every value parses as a
// finite number, else text. Columns named in `numeric_columns` must be numeric: a value that
// does not parse there is an error naming the line, column and value.
Table read_csv(const std::filesystem::path& path, const std::vector<std::string>& numeric_columns = {},
               EmptyField empty = EmptyField::Error);

// ---- any file, by extension (see datasets/registry.h read_data_file) --------------------------
// The format name stored in Dataset::format for a file ("nrrd", "metaimage", ...); InputError
// listing the supported extensions for anything else.
std::string format_of_file(const std::filesystem::path& path);
Data read_file_as(const std::filesystem::path& path, VoxelKind kind);

// ---- writers (fcv convert). Each writes `path` atomically (core/files.h): nothing is left
// behind on error. ------------------------------------------------------------------------
// VTK XML image data; the array is named after the volume and kept in its source type.
void write_vti(const Volume& volume, const std::filesystem::path& path);
void write_vti(const LabelVolume& labels, const std::filesystem::path& path);
// A mesh resampled to voxels (core/voxel_grid.h) as VTK XML image data: "cell_id" (Int32, -1
// outside) and every array of the grid (Float32), at the voxel centres (point data).
void write_vti(const VoxelGrid& grid, const std::filesystem::path& path);
// Detached NRRD header plus "<stem>.raw" beside it, in the source value type, little-endian.
void write_nhdr(const Volume& volume, const std::filesystem::path& path);
void write_nhdr(const LabelVolume& labels, const std::filesystem::path& path);
// VTK XML structured grid (curvilinear meshes only) or unstructured grid (any mesh), with
// every point and cell attribute.
void write_vts(const Mesh& mesh, const std::filesystem::path& path);
void write_vtu(const Mesh& mesh, const std::filesystem::path& path);
// CSV with a header row; missing (NaN) numbers are written as empty fields.
void write_csv(const Table& table, const std::filesystem::path& path);
// Polylines with their per-point attributes (core/geometry.h) as VTK XML PolyData, for ParaView.
void write_vtp(const std::vector<Polyline>& lines, const std::filesystem::path& path);
// Picks the writer by the extension of `path`; InputError (exit 2) when the extension does not
// suit the kind of data, saying which ones do.
void write_data_file(const Dataset& dataset, const std::filesystem::path& path);

// ---- shared checks --------------------------------------------------------------------------
// Throws InputError naming `where` when `values` hold NaN/Inf: how many, and the first's voxel
// index and (i, j, k).
void check_finite_samples(const std::vector<float>& values, const std::array<int, 3>& dims, const std::string& where);
// Physical memory of this machine in bytes (sysconf), the ceiling for any one allocation.
std::uint64_t physical_memory_bytes();

}  // namespace fcv
