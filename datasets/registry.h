// The data set registry: bundled files (datasets/<folder>/, each with PROVENANCE.md) and
// procedural data sets with known answers, by name. A name may carry parameters:
// "gaussian-blob:size=64,sigma=6". Anything else is treated as a file path.
#pragma once
#include "core/dataset.h"
#include "core/scene.h"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace fcv {

struct DatasetEntry {
  std::string name;              // "neghip", "mri-t1-labels", "phantom-spheres", ...
  std::string kind;              // "volume", "labels", "mesh", "curvilinear", "table"
  std::string format;            // "nrrd", "metaimage", ..., "procedural"
  std::string description;
  std::filesystem::path file;    // relative to datasets_dir(); empty for procedural
  std::string parameters;        // procedural: "size=64,sigma=8" (the defaults), documented in `description`
};

// Every registered data set, bundled ones first.
const std::vector<DatasetEntry>& dataset_entries();
const DatasetEntry* find_dataset_entry(const std::string& name);  // name without parameters

// Folder of the bundled data ($FCV_ROOT/datasets).
std::filesystem::path datasets_dir();

// Loads a registry name (with parameters) or a file. Unknown names: InputError listing close matches.
Dataset load_dataset(const DatasetRef& ref);
Dataset load_dataset(const std::string& name_or_path);
// Same, cached for the process (the harness renders one scene with many variants).
std::shared_ptr<const Dataset> load_dataset_cached(const DatasetRef& ref);

// Reads a file by its extension: .nhdr .mhd .nii .nii.gz .vtk .vti .vts .vtu .vtr .xyz/.bin (PLOT3D
// needs its q file: see readers.h) .ex2/.exo/.e .csv.
Dataset read_data_file(const std::filesystem::path& path);

}  // namespace fcv
