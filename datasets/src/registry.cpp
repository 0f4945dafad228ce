// The data set registry: bundled files by name (datasets/<folder>/PROVENANCE.md says what each
// holds), the procedural data sets (datasets/procedural.h), name parsing, and the process cache.
#include "datasets/registry.h"

#include "core/error.h"
#include "datasets/procedural.h"
#include "datasets/readers.h"

#include <algorithm>
#include <future>
#include <map>
#include <mutex>

namespace fcv {
namespace {

namespace fs = std::filesystem;

// A bundled entry plus what its reader needs to know beyond the file name.
struct Bundled {
  DatasetEntry entry;
  std::vector<std::string> numeric_columns;  // tables: columns that must be numeric
  EmptyField empty = EmptyField::Error;       // tables: what an empty numeric field means
};

std::vector<Bundled> bundled_entries() {
  auto e = [](std::string name, std::string kind, std::string format, std::string file, std::string description) {
    Bundled b;
    b.entry.name = std::move(name);
    b.entry.kind = std::move(kind);
    b.entry.format = std::move(format);
    b.entry.file = std::move(file);
    b.entry.description = std::move(description);
    return b;
  };
  std::vector<Bundled> out = {
      e("neghip", "volume", "nrrd", "neghip/neghip_64x64x64_uint8.nhdr",
        "VolVis negative potential of a high-potential iron protein, 64^3 uint8, range 0-255"),
      e("bluntfin", "curvilinear", "plot3d", "bluntfin_plot3d/bluntfinxyz.bin",
        "NASA blunt fin CFD, 40x32x32 curvilinear PLOT3D grid; point attributes density, momentum (3), energy"),
      e("tooth", "volume", "nrrd", "tooth_ct/tooth_103x94x161_uint8.nhdr", "tooth CT, 103x94x161 uint8"),
      e("headsq", "volume", "nrrd", "headsq_vtk/headsq_64x64x93_int16le.nhdr",
        "VTK quarter-resolution head CT, 64x64x93 int16, spacing 3.2 3.2 1.5, range 0-3926"),
      e("headmr", "volume", "metaimage", "headmr_vtk/HeadMRVolume.mhd", "VTK MR head, 48x62x42 uint8, spacing 4"),
      e("mri-t1", "volume", "nrrd", "mri_t1_kmeans_seg_itk/t1_128x128x62_int16le.nhdr",
        "ITK T1 MRI head, 128x128x62 int16 (values 0-255), spacing 2 2 3; labels: mri-t1-labels"),
      e("mri-t1-labels", "labels", "nrrd", "mri_t1_kmeans_seg_itk/kmeans_labels_128x128x62_uint8.nhdr",
        "k-means segmentation of mri-t1, 7 classes (labels 0-6), same grid"),
      e("mri-t1-nifti", "volume", "nifti", "mri_t1_kmeans_seg_itk/KmeansTest_T1UCharRaw.nii.gz",
        "mri-t1 read from its NIfTI original (.nii.gz, orientation not applied)"),
      e("frog-labels", "labels", "metaimage", "frog_tissue_labels_vtk/frogtissue.mhd",
        "LBNL whole frog, 15 tissue labels, 500x470x136 uint8, spacing 1 1 1.5 (zlib MetaImage)"),
      e("disk-out-ref", "mesh", "exodus", "disk_out_ref/disk_out_ref.ex2",
        "rotating-disk reactor CFD (ExodusII): 8499 nodes, 7472 hexahedra; Temp, V (3), Pres, AsH3, GaMe3, CH4, H2"),
      e("disk-out-ref-hex", "mesh", "vtk-legacy", "disk_out_ref/disk_out_ref_hex.vtk",
        "disk-out-ref as a legacy VTK unstructured grid, 7472 hexahedra"),
      e("disk-out-ref-tet", "mesh", "vtk-legacy", "disk_out_ref/disk_out_ref_tet.vtk",
        "disk-out-ref split into 44832 tetrahedra (legacy VTK)"),
      e("office", "curvilinear", "vtk-legacy", "office_flow/office.binary.vtk",
        "office room air flow, 21x20x20 structured grid; point attributes scalars, vectors (3)"),
      e("tetramesh", "mesh", "vtk-legacy", "tetramesh_vtk/tetraMesh.vtk", "tiny tetrahedral mesh, 55 points, 160 tetrahedra"),
      e("cars", "table", "csv", "cars/cars_statlib_406.csv",
        "StatLib cars, 406 rows: 7 numeric columns (14 missing values as NaN), text Name and Origin"),
      e("flights-200k", "table", "csv", "flights_200k/flights_200k.csv", "BTS flight delays, 200000 rows: delay, distance, time"),
  };
  for (auto& b : out) {
    if (b.entry.name == "cars") {
      b.numeric_columns = {"Miles_per_Gallon", "Cylinders", "Displacement", "Horsepower", "Weight_in_lbs", "Acceleration", "Year"};
      b.empty = EmptyField::Missing;  // 8 unknown MPG and 6 unknown horsepower (PROVENANCE.md)
    } else if (b.entry.name == "flights-200k") {
      b.numeric_columns = {"delay", "distance", "time"};
    }
  }
  return out;
}

const std::vector<Bundled>& bundled() {
  static const std::vector<Bundled> entries = bundled_entries();
  return entries;
}

const Bundled* find_bundled(const std::string& name) {
  for (const auto& b : bundled())
    if (b.entry.name == name) return &b;
  return nullptr;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

[[noreturn]] void fail_unknown_name(const std::string& name) {
  std::vector<std::pair<std::size_t, std::string>> close;
  for (const auto& e : dataset_entries()) {
    const std::size_t d = edit_distance(name, e.name);
    const bool contains = name.size() >= 3 && e.name.find(name) != std::string::npos;
    if (d <= std::max<std::size_t>(2, name.size() / 3) || contains) close.emplace_back(contains ? std::min<std::size_t>(d, 1) : d, e.name);
  }
  std::sort(close.begin(), close.end());
  std::string message = "unknown data set name (and no such file)";
  if (!close.empty()) {
    message += "; close matches: ";
    for (std::size_t i = 0; i < close.size() && i < 5; ++i) message += (i ? ", " : "") + close[i].second;
  } else {
    message += "; known names: ";
    bool first = true;
    for (const auto& e : dataset_entries()) {
      message += (first ? "" : ", ") + e.name;
      first = false;
    }
  }
  fail_input(name, message + " (see 'fcv list datasets')");
}

// "a=1,b=2" -> {a: 1, b: 2}; `where` names the reference in errors.
ProceduralParams parse_parameters(const std::string& text, const std::string& where) {
  ProceduralParams params;
  if (text.empty()) return params;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, comma - pos);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0) fail_input(where, "parameter '" + item + "': expected key=value");
    if (!params.emplace(item.substr(0, eq), item.substr(eq + 1)).second) fail_input(where, "parameter '" + item.substr(0, eq) + "' given twice");
    pos = comma + 1;
  }
  return params;
}

// Splits "name:params" at the first ':'.
std::pair<std::string, std::string> split_reference(const std::string& reference) {
  const std::size_t colon = reference.find(':');
  if (colon == std::string::npos) return {reference, ""};
  return {reference.substr(0, colon), reference.substr(colon + 1)};
}

Dataset load_bundled(const Bundled& b) {
  const fs::path file = datasets_dir() / b.entry.file;
  Dataset d;
  d.name = b.entry.name;
  d.format = b.entry.format;
  d.source = file.string();
  if (b.entry.format == "csv") {
    d.data = read_csv(file, b.numeric_columns, b.empty);
  } else if (b.entry.format == "plot3d") {
    d.data = read_plot3d(file, plot3d_q_file(file));
  } else if (b.entry.format == "exodus") {
    d.data = read_exodus(file);
  } else {
    d.data = read_file_as(file, b.entry.kind == "labels" ? VoxelKind::Labels : VoxelKind::Scalars);
  }
  // The data carry the registry name (a converted .vti names its array after it).
  std::visit([&](auto& x) { x.name = b.entry.name; }, d.data);
  return d;
}

// The reference as a name that is the same for the same data: parameters merged with the
// defaults and sorted; files by absolute path, size and time (a rewritten file is new data).
std::string cache_key(const DatasetRef& ref) {
  if (ref.is_path()) {
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(ref.path, ec);
    const auto size = fs::file_size(ref.path, ec);
    const auto time = fs::last_write_time(ref.path, ec).time_since_epoch().count();
    return "file:" + (p.empty() ? ref.path.string() : p.string()) + ":" + std::to_string(size) + ":" + std::to_string(time);
  }
  const auto [base, given] = split_reference(ref.name);
  const DatasetEntry* entry = find_dataset_entry(base);
  if (!entry) {
    std::error_code ec;  // a name too long for a path ("File name too long") is no file, not a filesystem_error
    if (fs::exists(ref.name, ec)) return cache_key(DatasetRef{"", ref.name});
    return "name:" + ref.name;  // fails on load with the proper message
  }
  ProceduralParams merged = parse_parameters(given, ref.name);
  for (const auto& [k, v] : parse_parameters(entry->parameters, entry->name)) merged.emplace(k, v);
  std::string key = "name:" + base;
  for (const auto& [k, v] : merged) key += "," + k + "=" + v;
  return key;
}

}  // namespace

const std::vector<DatasetEntry>& dataset_entries() {
  static const std::vector<DatasetEntry> entries = [] {
    std::vector<DatasetEntry> out;
    for (const auto& b : bundled()) out.push_back(b.entry);
    for (auto& e : procedural_entries()) out.push_back(std::move(e));
    return out;
  }();
  return entries;
}

const DatasetEntry* find_dataset_entry(const std::string& name) {
  for (const auto& e : dataset_entries())
    if (e.name == name) return &e;
  return nullptr;
}

Dataset load_dataset(const std::string& reference) {
  const auto [base, parameters] = split_reference(reference);
  if (const DatasetEntry* entry = find_dataset_entry(base)) {
    if (is_procedural(base)) return make_procedural(base, parse_parameters(parameters, reference), reference);
    if (reference.find(':') != std::string::npos)
      fail_input(reference, "data set '" + base + "' takes no parameters (only procedural data sets do)");
    return load_bundled(*find_bundled(entry->name));
  }
  // Not a name: a file, if it exists or looks like a path.
  const fs::path path = reference;
  std::error_code ec;  // (the non-throwing overload: an over-long name is no file; found by fuzz/targets/scene)
  if (fs::exists(path, ec) || reference.find('/') != std::string::npos || path.has_extension()) return read_data_file(path);
  fail_unknown_name(reference);
}

Dataset load_dataset(const DatasetRef& ref) {
  if (ref.is_path()) return read_data_file(ref.path);
  return load_dataset(ref.name);
}

std::shared_ptr<const Dataset> load_dataset_cached(const DatasetRef& ref) {
  // One future per key: the first caller loads (outside the lock), later callers wait on it,
  // and loads of different data sets run side by side. A failed load is not kept.
  using Future = std::shared_future<std::shared_ptr<const Dataset>>;
  static std::mutex mutex;
  static std::map<std::string, Future> cache;
  const std::string key = cache_key(ref);
  std::promise<std::shared_ptr<const Dataset>> promise;
  Future future;
  bool load_here = false;
  {
    std::lock_guard lock(mutex);
    if (auto it = cache.find(key); it != cache.end()) {
      future = it->second;
    } else {
      future = promise.get_future().share();
      cache.emplace(key, future);
      load_here = true;
    }
  }
  if (load_here) {
    try {
      promise.set_value(std::make_shared<const Dataset>(load_dataset(ref)));
    } catch (...) {
      promise.set_exception(std::current_exception());
      std::lock_guard lock(mutex);
      cache.erase(key);
    }
  }
  return future.get();
}

}  // namespace fcv
