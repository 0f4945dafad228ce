// The VTK-family formats, read and written through VTK 9.1: MetaImage, NIfTI, legacy .vtk,
// XML .vti/.vts/.vtr/.vtu/.vtp, PLOT3D and ExodusII.
//
// VTK readers print their errors and carry on with whatever they got; here every reader gets an
// ErrorEvent observer, and any error becomes an InputError naming the file. What VTK returns is
// then checked again (sizes, NaN/Inf, mesh indices) before it lands in fcv's types.
#include "core/error.h"
#include "core/files.h"
#include "core/text.h"
#include "datasets/readers.h"
#include "datasets/vtk_mesh.h"

#include <vtkAOSDataArrayTemplate.h>
#include <vtkAlgorithm.h>
#include <vtkAppendFilter.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkCompositeDataIterator.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataArray.h>
#include <vtkDataReader.h>
#include <vtkDataSetReader.h>
#include <vtkDoubleArray.h>
#include <vtkErrorCode.h>
#include <vtkExecutive.h>
#include <vtkExodusIIReader.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkFloatArray.h>
#include <vtkIntArray.h>
#include <vtkImageData.h>
#include <vtkMetaImageReader.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkMultiBlockPLOT3DReader.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNew.h>
#include <vtkOutputWindow.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataReader.h>
#include <vtkRectilinearGridReader.h>
#include <vtkStructuredGridReader.h>
#include <vtkStructuredPointsReader.h>
#include <vtkUnstructuredGridReader.h>
#include <vtkRectilinearGrid.h>
#include <vtkSmartPointer.h>
#include <vtkStructuredGrid.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLGenericDataObjectReader.h>
#include <vtkXMLImageDataWriter.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLStructuredGridWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>
#include <vtkZLibDataCompressor.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>

namespace fcv {
namespace {

namespace fs = std::filesystem;

// Collects the ErrorEvents of a VTK object (which also keeps VTK from printing them).
class ErrorCollector : public vtkCommand {
 public:
  static ErrorCollector* New() { return new ErrorCollector; }
  bool warnings_are_errors = false;
  void Execute(vtkObject*, unsigned long event, void* call_data) override {
    if (event != vtkCommand::ErrorEvent && !warnings_are_errors) return;  // other warnings are dropped
    std::string message = call_data ? static_cast<const char*>(call_data) : "unknown VTK error";
    // "ERROR: In .../vtkDataReader.cxx, line 123\nvtkDataSetReader (0x...): text" -> "text"
    if (const auto p = message.find("): "); p != std::string::npos) message = message.substr(p + 3);
    while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
    if (messages.size() < 3) messages.push_back(message);
  }
  std::vector<std::string> messages;
};

// Observes `object` and (for algorithms) its executive while alive.
class VtkErrors {
 public:
  enum Warnings { WarningsIgnored, WarningsAreErrors };
  explicit VtkErrors(vtkObject* object, Warnings warnings = WarningsIgnored) {
    collector_->warnings_are_errors = warnings == WarningsAreErrors;
    watch(object);
  }
  void watch(vtkObject* object) {
    if (!object) return;
    object->AddObserver(vtkCommand::ErrorEvent, collector_);
    object->AddObserver(vtkCommand::WarningEvent, collector_);
    if (auto* algorithm = vtkAlgorithm::SafeDownCast(object)) {
      algorithm->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, collector_);
    }
  }
  // Throws InputError naming `file` if VTK reported an error.
  void check(const fs::path& file, const char* what) const {
    if (collector_->messages.empty()) return;
    std::string all;
    for (const auto& m : collector_->messages) all += (all.empty() ? "" : "; ") + m;
    fail_input(file.string(), std::string(what) + " failed: " + all);
  }

 private:
  vtkNew<ErrorCollector> collector_;
};

// VTK's generic warnings (vtkGenericWarningMacro: no object to observe) go to the output
// window; the legacy readers report short ASCII data that way. While one of these is alive, the
// output window collects those messages instead of printing them (one at a time: it is global).
class CapturingOutputWindow : public vtkOutputWindow {
 public:
  static CapturingOutputWindow* New() { return new CapturingOutputWindow; }
  void DisplayText(const char* text) override { keep(text); }
  void DisplayErrorText(const char* text) override { keep(text); }
  void DisplayWarningText(const char* text) override { keep(text); }
  void DisplayGenericWarningText(const char* text) override { keep(text); }
  void DisplayDebugText(const char*) override {}
  std::vector<std::string> messages;

 private:
  void keep(const char* text) {
    std::string m = text ? text : "";
    if (const auto p = m.find("\n"); p != std::string::npos && m.rfind("Generic Warning", 0) == 0) m = m.substr(p + 1);
    while (!m.empty() && (m.back() == '\n' || m.back() == ' ')) m.pop_back();
    if (messages.size() < 3) messages.push_back(m);
  }
};

class CapturedOutput {
 public:
  CapturedOutput() : lock_(mutex()), previous_(vtkOutputWindow::GetInstance()) { vtkOutputWindow::SetInstance(window_); }
  ~CapturedOutput() { vtkOutputWindow::SetInstance(previous_); }
  const std::vector<std::string>& messages() const { return window_->messages; }

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  vtkSmartPointer<vtkOutputWindow> previous_;
  vtkNew<CapturingOutputWindow> window_;
};

void require_file(const fs::path& path) {
  std::error_code exists_error;  // non-throwing: an over-long path is "no such file", not a filesystem_error
  if (!fs::exists(path, exists_error)) fail_input(path.string(), "no such file");
  if (!fs::is_regular_file(path)) fail_input(path.string(), "not a regular file");
}

std::optional<ValueType> value_type_of(int vtk_type) {
  switch (vtk_type) {
    case VTK_UNSIGNED_CHAR: return ValueType::UInt8;
    case VTK_CHAR:
    case VTK_SIGNED_CHAR: return ValueType::Int8;
    case VTK_UNSIGNED_SHORT: return ValueType::UInt16;
    case VTK_SHORT: return ValueType::Int16;
    case VTK_UNSIGNED_INT: return ValueType::UInt32;
    case VTK_INT: return ValueType::Int32;
    case VTK_FLOAT: return ValueType::Float32;
    case VTK_DOUBLE: return ValueType::Float64;
    default: return std::nullopt;
  }
}

int vtk_type_of(ValueType t) {
  switch (t) {
    case ValueType::UInt8: return VTK_UNSIGNED_CHAR;
    case ValueType::Int8: return VTK_SIGNED_CHAR;
    case ValueType::UInt16: return VTK_UNSIGNED_SHORT;
    case ValueType::Int16: return VTK_SHORT;
    case ValueType::UInt32: return VTK_UNSIGNED_INT;
    case ValueType::Int32: return VTK_INT;
    case ValueType::Float32: return VTK_FLOAT;
    case ValueType::Float64: return VTK_DOUBLE;
  }
  return VTK_FLOAT;
}

// Copies a one-component array into `out`, converted by `convert` (which may throw).
template <typename Out, typename Convert>
void copy_samples(vtkDataArray* array, std::vector<Out>& out, Convert convert) {
  const vtkIdType n = array->GetNumberOfTuples();
  out.resize(std::size_t(n));
  switch (array->GetDataType()) {
    vtkTemplateMacro({
      const auto* p = static_cast<const VTK_TT*>(array->GetVoidPointer(0));
      for (vtkIdType i = 0; i < n; ++i) out[std::size_t(i)] = convert(double(p[i]), std::size_t(i));
    });
    default:
      for (vtkIdType i = 0; i < n; ++i) out[std::size_t(i)] = convert(array->GetComponent(i, 0), std::size_t(i));
  }
}

// The array a volume is made of: the active scalars, else the only point array.
vtkDataArray* volume_array(vtkDataSet* data, const fs::path& file) {
  vtkPointData* pd = data->GetPointData();
  vtkDataArray* array = pd->GetScalars();
  if (!array) {
    for (int i = 0; i < pd->GetNumberOfArrays() && !array; ++i) array = pd->GetArray(i);
  }
  if (!array) fail_input(file.string(), "the image has no point data array (expected one scalar value per voxel)");
  if (array->GetNumberOfComponents() != 1)
    fail_input(file.string(), "array '" + std::string(array->GetName() ? array->GetName() : "") + "' has " +
                                  std::to_string(array->GetNumberOfComponents()) + " components per voxel, expected 1");
  return array;
}

Data image_to_data(vtkImageData* image, VoxelKind kind, const fs::path& file) {
  const std::string where = file.string();
  int dims[3];
  image->GetDimensions(dims);
  int extent[6];
  image->GetExtent(extent);
  if (dims[0] <= 0 || dims[1] <= 0 || dims[2] <= 0)
    fail_input(where, "image dimensions " + std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" + std::to_string(dims[2]) +
                          " are empty; expected three positive sizes");
  Grid grid;
  grid.dims = {dims[0], dims[1], dims[2]};
  double spacing[3], origin[3];
  image->GetSpacing(spacing);
  image->GetOrigin(origin);
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(spacing[a]) || spacing[a] <= 0)
      fail_input(where, "spacing " + std::to_string(a) + " is " + std::to_string(spacing[a]) + ", expected a positive number");
    grid.spacing[a] = spacing[a];
    grid.origin[a] = origin[a] + extent[2 * a] * spacing[a];  // an extent not starting at 0 moves the origin
  }
  vtkDataArray* array = volume_array(image, file);
  if (std::size_t(array->GetNumberOfTuples()) != grid.voxel_count())
    fail_input(where, "array has " + std::to_string(array->GetNumberOfTuples()) + " values, the dimensions need " +
                          std::to_string(grid.voxel_count()));
  const auto type = value_type_of(array->GetDataType());
  if (!type)
    fail_input(where, std::string("value type '") + array->GetDataTypeAsString() +
                          "' is not supported (expected 8-, 16-, 32-bit integers, float or double)");
  const std::string name = file.stem().string();
  if (kind == VoxelKind::Labels) {
    LabelVolume labels;
    labels.name = name;
    labels.grid = grid;
    labels.source_type = *type;
    copy_samples(array, labels.labels, [&](double v, std::size_t i) {
      if (!(v >= 0) || v > 65535 || std::floor(v) != v)
        fail_input(where, "label value " + std::to_string(v) + " at voxel " + std::to_string(i) + " is not an integer label in [0, 65535]");
      return std::uint16_t(v);
    });
    return labels;
  }
  Volume volume;
  volume.name = name;
  volume.grid = grid;
  volume.source_type = *type;
  copy_samples(array, volume.values, [](double v, std::size_t) { return float(v); });
  check_finite_samples(volume.values, grid.dims, where);
  volume.update_range();
  return volume;
}

// Every numeric array of `data` as attributes (string arrays are skipped).
std::vector<Attribute> attributes_of(vtkFieldData* data) {
  std::vector<Attribute> out;
  for (int i = 0; i < data->GetNumberOfArrays(); ++i) {
    vtkDataArray* array = data->GetArray(i);
    if (!array) continue;
    Attribute a;
    a.name = array->GetName() ? array->GetName() : "array" + std::to_string(i);
    a.components = array->GetNumberOfComponents();
    const vtkIdType n = array->GetNumberOfTuples();
    a.values.resize(std::size_t(n) * std::size_t(a.components));
    for (vtkIdType t = 0; t < n; ++t)
      for (int c = 0; c < a.components; ++c) a.values[std::size_t(t) * std::size_t(a.components) + std::size_t(c)] = array->GetComponent(t, c);
    out.push_back(std::move(a));
  }
  return out;
}

bool is_supported_cell(int vtk_type) {
  switch (vtk_type) {
    case VTK_VERTEX: case VTK_LINE: case VTK_TRIANGLE: case VTK_POLYGON: case VTK_QUAD:
    case VTK_TETRA: case VTK_VOXEL: case VTK_HEXAHEDRON: case VTK_WEDGE: case VTK_PYRAMID: return true;
    default: return false;
  }
}

Mesh dataset_to_mesh(vtkDataSet* data, const fs::path& file) {
  const std::string where = file.string();
  Mesh mesh;
  mesh.name = file.stem().string();
  const vtkIdType n_points = data->GetNumberOfPoints();
  mesh.points.resize(std::size_t(n_points));
  for (vtkIdType i = 0; i < n_points; ++i) {
    double p[3];
    data->GetPoint(i, p);
    mesh.points[std::size_t(i)] = Eigen::Vector3d(p[0], p[1], p[2]);
  }
  int dims[3] = {0, 0, 0};
  if (auto* sg = vtkStructuredGrid::SafeDownCast(data)) sg->GetDimensions(dims);
  else if (auto* rg = vtkRectilinearGrid::SafeDownCast(data)) rg->GetDimensions(dims);
  if (dims[0] > 0) {
    mesh.structured_dims = {dims[0], dims[1], dims[2]};
  } else {
    const vtkIdType n_cells = data->GetNumberOfCells();
    vtkNew<vtkIdList> ids;
    mesh.cell_types.reserve(std::size_t(n_cells));
    for (vtkIdType c = 0; c < n_cells; ++c) {
      const int type = data->GetCellType(c);
      if (!is_supported_cell(type))
        fail_input(where, "cell " + std::to_string(c) + " has VTK cell type " + std::to_string(type) +
                              ", expected vertex, line, triangle, polygon, quad, tetra, voxel, hexahedron, wedge or pyramid");
      if (auto* ug = vtkUnstructuredGrid::SafeDownCast(data)) ug->GetCellPoints(c, ids);
      else data->GetCellPoints(c, ids);
      mesh.cell_types.push_back(CellType(type));
      for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k) mesh.connectivity.push_back(ids->GetId(k));
      mesh.cell_offsets.push_back(std::int64_t(mesh.connectivity.size()));
    }
  }
  mesh.point_data = attributes_of(data->GetPointData());
  mesh.cell_data = attributes_of(data->GetCellData());
  mesh.validate(where);
  return mesh;
}

Data dataset_to_data(vtkDataObject* object, VoxelKind kind, const fs::path& file) {
  if (auto* image = vtkImageData::SafeDownCast(object)) return image_to_data(image, kind, file);
  if (kind == VoxelKind::Labels) fail_input(file.string(), "expected image data for a label volume, found a mesh");
  if (auto* data = vtkDataSet::SafeDownCast(object)) return dataset_to_mesh(data, file);
  fail_input(file.string(), std::string("VTK data of type ") + (object ? object->GetClassName() : "(none)") +
                                " is not supported (expected image data, a structured grid or an unstructured grid)");
}

// ---- MetaImage: the header is checked here first, because MetaIO reads a short data file
// without complaint (and prints to std::cerr, out of reach of an observer).
struct MetaHeader {
  std::map<std::string, std::pair<std::string, int>> fields;  // key -> value, line
};

MetaHeader read_meta_header(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail_input(path.string(), "cannot read file");
  MetaHeader h;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = trim(line.substr(0, eq));
    h.fields[key] = {trim(line.substr(eq + 1)), line_no};
    if (key == "ElementDataFile") break;  // the last field; binary data may follow (.mha)
  }
  return h;
}

// What check_meta_header found: the zlib-compressed data file that fcv decompresses itself.
struct MetaCompressed {
  fs::path data_file;  // empty: VTK reads the data as they are
  bool big_endian = false;
};

MetaCompressed check_meta_header(const fs::path& path) {
  const MetaHeader h = read_meta_header(path);
  auto field = [&](const char* key) -> const std::pair<std::string, int>* {
    auto it = h.fields.find(key);
    return it == h.fields.end() ? nullptr : &it->second;
  };
  const auto* dim_size = field("DimSize");
  const auto* type = field("ElementType");
  const auto* data_file = field("ElementDataFile");
  if (!dim_size) fail_input(path.string(), "field 'DimSize' is missing");
  if (!type) fail_input(path.string(), "field 'ElementType' is missing");
  if (!data_file) fail_input(path.string(), "field 'ElementDataFile' is missing");
  std::istringstream ds(dim_size->first);
  std::uint64_t voxels = 1;
  int n_dims = 0;
  for (long long d; ds >> d; ++n_dims) {
    if (d <= 0)
      fail_input(path.string(), "field 'DimSize' (line " + std::to_string(dim_size->second) + "): size " + std::to_string(n_dims) + " is " +
                                    std::to_string(d) + ", expected a positive integer");
    if (__builtin_mul_overflow(voxels, std::uint64_t(d), &voxels))
      fail_input(path.string(), "field 'DimSize' (line " + std::to_string(dim_size->second) + "): the product of the sizes overflows");
  }
  if (n_dims != 3)
    fail_input(path.string(), "field 'DimSize' (line " + std::to_string(dim_size->second) + "): expected 3 sizes, found " + std::to_string(n_dims));
  static const std::map<std::string, int> type_bytes = {
      {"MET_UCHAR", 1}, {"MET_CHAR", 1}, {"MET_USHORT", 2}, {"MET_SHORT", 2}, {"MET_UINT", 4},
      {"MET_INT", 4}, {"MET_FLOAT", 4}, {"MET_DOUBLE", 8}};
  const auto tb = type_bytes.find(type->first);
  if (tb == type_bytes.end())
    fail_input(path.string(), "field 'ElementType' (line " + std::to_string(type->second) + "): '" + type->first +
                                  "' is not supported, expected MET_UCHAR, MET_CHAR, MET_USHORT, MET_SHORT, MET_UINT, MET_INT, MET_FLOAT or MET_DOUBLE");
  int channels = 1;
  if (const auto* ch = field("ElementNumberOfChannels")) channels = std::max(1, std::atoi(ch->first.c_str()));
  std::uint64_t need = 0, held = 0;
  // the samples are held as float too (as for NRRD, the larger of the two sizes counts)
  if (__builtin_mul_overflow(voxels, std::uint64_t(tb->second) * std::uint64_t(channels), &need) ||
      __builtin_mul_overflow(voxels, std::uint64_t(std::max(tb->second, 4)) * std::uint64_t(channels), &held) || held > physical_memory_bytes())
    fail_input(path.string(), "field 'DimSize' (line " + std::to_string(dim_size->second) + "): " + std::to_string(voxels) +
                                  " voxels need more than this machine's memory of " + std::to_string(physical_memory_bytes()) + " bytes");
  const std::string& name = data_file->first;
  if (name == "LOCAL" || name.rfind("LIST", 0) == 0 || name.find('%') != std::string::npos) return {};
  const fs::path raw = fs::path(name).is_absolute() ? fs::path(name) : path.parent_path() / name;
  std::error_code exists_error;
  if (!fs::exists(raw, exists_error))
    fail_input(path.string(), "field 'ElementDataFile' (line " + std::to_string(data_file->second) + "): data file '" + raw.string() +
                                  "' does not exist");
  if (!fs::is_regular_file(raw))  // "ElementDataFile =" (the folder) or a device: fs::file_size would throw filesystem_error
    fail_input(path.string(), "field 'ElementDataFile' (line " + std::to_string(data_file->second) + "): data file '" + raw.string() +
                                  "' is not a regular file");
  const auto* compressed = field("CompressedData");
  if (compressed && (compressed->first == "True" || compressed->first == "true")) {
    MetaCompressed out;
    out.data_file = raw;
    for (const char* key : {"BinaryDataByteOrderMSB", "ElementByteOrderMSB"})
      if (const auto* msb = field(key)) out.big_endian = msb->first == "True" || msb->first == "true";
    return out;
  }
  std::uint64_t skip = 0;
  const std::uint64_t have = fs::file_size(raw);
  if (const auto* hs = field("HeaderSize")) {
    const long long v = std::atoll(hs->first.c_str());
    skip = v == -1 ? (have > need ? have - need : 0) : std::uint64_t(std::max(0LL, v));
  }
  const std::uint64_t data_bytes = have > skip ? have - skip : 0;
  if (data_bytes != need)
    fail_input(raw.string() + " (data file of " + path.string() + ")",
               std::string(data_bytes < need ? "is too short" : "is too long") + ": it has " + std::to_string(data_bytes) +
                   " data bytes, DimSize × ElementType (" + dim_size->first + " × " + type->first + ") need exactly " + std::to_string(need) +
                   " bytes");
  return {};
}

// Decompresses a MetaImage zlib data file over the samples VTK read. VTK's MetaIO reads only
// CompressedDataSize bytes of the stream and leaves the remaining voxels as they were: the
// bundled frog's header says 260020 for a 262087-byte stream, which lost its last 3% of voxels.
// Here the whole file is decompressed and must give exactly DimSize × ElementType bytes.
void decompress_meta_data(const MetaCompressed& compressed, vtkDataArray* array, const fs::path& header) {
  const std::string where = compressed.data_file.string() + " (data file of " + header.string() + ")";
  const std::string stream = read_text_file(compressed.data_file);
  const std::size_t need = std::size_t(array->GetNumberOfValues()) * std::size_t(array->GetDataTypeSize());
  vtkNew<vtkZLibDataCompressor> zlib;
  VtkErrors errors(zlib);
  const std::size_t got = zlib->Uncompress(reinterpret_cast<const unsigned char*>(stream.data()), stream.size(),
                                           static_cast<unsigned char*>(array->GetVoidPointer(0)), need);
  if (got != need)
    fail_input(where, "zlib data do not decompress to exactly the " + std::to_string(need) + " bytes DimSize × ElementType need (" +
                          std::to_string(stream.size()) + " compressed bytes)");
  const int size = array->GetDataTypeSize();
  if (compressed.big_endian && size > 1) {
    auto* p = static_cast<unsigned char*>(array->GetVoidPointer(0));
    for (std::size_t i = 0; i < need; i += std::size_t(size)) std::reverse(p + i, p + i + size);
  }
}

// ---- header claims, checked before VTK allocates (issue 14): VTK's readers allocate what a
// header's counts say before reading the values, so a few bytes claiming 10^12 points would
// allocate terabytes (or die in bad_alloc). fcv rejects a count that the file cannot hold.

// Parses a non-negative integer token; nullopt for anything else (VTK then reports its own error).
std::optional<std::uint64_t> count_token(const std::string& s) {
  if (s.empty() || s.size() > 20 || s.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  try {
    return std::stoull(s);
  } catch (const std::out_of_range&) {
    return std::numeric_limits<std::uint64_t>::max();
  }
}

std::uint64_t saturating_mul(std::uint64_t a, std::uint64_t b) {
  std::uint64_t r = 0;
  return __builtin_mul_overflow(a, b, &r) ? std::numeric_limits<std::uint64_t>::max() : r;
}

std::uint64_t saturating_add(std::uint64_t a, std::uint64_t b) {
  std::uint64_t r = 0;
  return __builtin_add_overflow(a, b, &r) ? std::numeric_limits<std::uint64_t>::max() : r;
}

// Throws when `values` (of 8 bytes at most each, as VTK holds them) exceed `max_values` or this machine's memory.
void check_claim(const fs::path& path, const std::string& where, const std::string& what, std::uint64_t values, std::uint64_t max_values,
                 const std::string& why) {
  const std::uint64_t memory = physical_memory_bytes();
  if (values > max_values || saturating_mul(values, 8) > memory)
    fail_input(path.string(), where + ": " + what + " claims " + std::to_string(values) + " values, more than " +
                                  (values > max_values ? why : "this machine's memory of " + std::to_string(memory) + " bytes holds"));
}

// Legacy VTK: every count of the header lines (DIMENSIONS, POINTS, CELLS, CELL_TYPES, *_COORDINATES,
// VERTICES/LINES/POLYGONS/TRIANGLE_STRIPS, POINT_DATA, CELL_DATA, LOOKUP_TABLE, FIELD and its
// arrays) must fit in the file: at most 8 values per byte (a bit array), plus a little.
void check_legacy_counts(const fs::path& path) {
  const std::string text = read_text_file(path);
  const std::uint64_t max_values = std::uint64_t(text.size()) * 8 + 64;
  const std::string why = "a file of " + std::to_string(text.size()) + " bytes holds";
  static const std::map<std::string, std::vector<int>> count_tokens = {
      // keyword -> tokens that are counts; a negative index marks a count of 3-vectors (POINTS)
      {"DIMENSIONS", {1, 2, 3}}, {"POINTS", {-1}}, {"CELLS", {1, 2}}, {"CELL_TYPES", {1}}, {"X_COORDINATES", {1}},
      {"Y_COORDINATES", {1}}, {"Z_COORDINATES", {1}}, {"VERTICES", {1, 2}}, {"LINES", {1, 2}}, {"POLYGONS", {1, 2}},
      {"TRIANGLE_STRIPS", {1, 2}}, {"POINT_DATA", {1}}, {"CELL_DATA", {1}}, {"LOOKUP_TABLE", {2}}, {"FIELD", {2}},
      {"COLOR_SCALARS", {2}}, {"INFORMATION", {1}}};
  static const char* const types[] = {"bit", "char", "unsigned_char", "short", "unsigned_short", "int", "unsigned_int", "long",
                                      "unsigned_long", "float", "double", "vtkIdType", "vtktypeint64", "vtktypeuint64",
                                      "vtktypeint32", "vtktypeuint32", "string", "utf8_string", "variant"};
  std::size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    ++line_no;
    const std::size_t len = end - pos;
    if (len > 0 && len < 512 && std::isalpha(static_cast<unsigned char>(text[pos]))) {
      std::istringstream ls(text.substr(pos, len));
      std::vector<std::string> tok;
      for (std::string t; tok.size() < 6 && ls >> t;) tok.push_back(t);
      const std::string where = "line " + std::to_string(line_no);
      if (auto it = count_tokens.find(tok[0]); it != count_tokens.end()) {
        std::uint64_t product = 1;
        for (int index : it->second) {
          const std::size_t i = std::size_t(index < 0 ? -index : index);
          if (i >= tok.size()) break;
          const auto n = count_token(tok[i]);
          if (!n) break;
          if (tok[0] == "DIMENSIONS") product = saturating_mul(product, *n);
          else check_claim(path, where, tok[0], index < 0 ? saturating_mul(*n, 3) : *n, max_values, why);
        }
        if (tok[0] == "DIMENSIONS") check_claim(path, where, "DIMENSIONS", product, max_values, why);
      } else if (tok.size() == 4 && std::find_if(std::begin(types), std::end(types), [&](const char* t) { return tok[3] == t; }) != std::end(types)) {
        // a FIELD array: "name components tuples type"
        const auto c = count_token(tok[1]), n = count_token(tok[2]);
        if (c && n) check_claim(path, where, "field array '" + tok[0] + "'", saturating_mul(*c, *n), max_values, why);
      }
    }
    pos = end + 1;
  }
}

// VTK XML: the counts of the XML part (NumberOfPoints, NumberOfCells, ..., the extents,
// NumberOfTuples x NumberOfComponents) must fit in the file, allowing for zlib's ~1032:1 (1100 here)
// on top of 8 values per byte.
void check_xml_counts(const fs::path& path) {
  const std::string text = read_text_file(path);
  const std::uint64_t max_values = saturating_mul(std::uint64_t(text.size()) * 8, 1100) + 4096;
  const std::string why = "a file of " + std::to_string(text.size()) + " bytes holds, even compressed";
  const std::size_t xml_end = std::min(text.size(), text.find("<AppendedData"));
  auto attribute_values = [&](const std::string& name, auto&& each) {
    const std::string key = " " + name + "=\"";
    for (std::size_t p = text.find(key); p < xml_end; p = text.find(key, p + 1)) {
      const std::size_t start = p + key.size(), close = text.find('"', start);
      if (close == std::string::npos || close - start > 256) continue;
      each(text.substr(start, close - start));
    }
  };
  for (const char* name : {"NumberOfPoints", "NumberOfCells", "NumberOfVerts", "NumberOfLines", "NumberOfStrips", "NumberOfPolys", "NumberOfTuples"})
    attribute_values(name, [&](const std::string& v) {
      if (const auto n = count_token(v)) check_claim(path, std::string("attribute ") + name, name, saturating_mul(*n, 3), max_values, why);
    });
  for (const char* name : {"WholeExtent", "Extent"})
    attribute_values(name, [&](const std::string& v) {
      std::istringstream es(v);
      long long e[6];
      for (int i = 0; i < 6; ++i)
        if (!(es >> e[i])) return;
      std::uint64_t points = 1;
      for (int a = 0; a < 3; ++a) {
        if (e[2 * a + 1] < e[2 * a]) return;  // empty: nothing is allocated
        std::uint64_t d = 0;
        if (__builtin_sub_overflow(std::uint64_t(e[2 * a + 1]), std::uint64_t(e[2 * a]), &d)) return;
        points = saturating_mul(points, d + 1);
      }
      check_claim(path, std::string("attribute ") + name, name, points, max_values, why);
    });
}

// PLOT3D, the layout fcv reads (single grid, 3-D, binary big-endian, float, no IBLANK, no record
// markers): the xyz file is ni nj nk (int32) then x, y, z of every point; the q file repeats the
// sizes, then 4 floats (Mach, alpha, Re, time) and 5 values per point.
std::array<std::uint64_t, 3> plot3d_dims(const fs::path& file, const std::string& which) {
  std::ifstream in(file, std::ios::binary);
  unsigned char b[12];
  if (!in.read(reinterpret_cast<char*>(b), 12))
    fail_input(file.string(), which + " file: " + std::to_string(fs::file_size(file)) + " bytes, expected at least the 12 of the grid sizes ni nj nk");
  std::array<std::uint64_t, 3> dims{};
  for (int a = 0; a < 3; ++a) {
    const std::int32_t v = std::int32_t(std::uint32_t(b[4 * a]) << 24 | std::uint32_t(b[4 * a + 1]) << 16 | std::uint32_t(b[4 * a + 2]) << 8 | b[4 * a + 3]);
    if (v <= 0)
      fail_input(file.string(), which + " file: grid size " + std::to_string(a) + " is " + std::to_string(v) +
                                    ", expected a positive integer (single grid, binary, big-endian, no record markers)");
    dims[a] = std::uint64_t(v);
  }
  return dims;
}

void check_plot3d_sizes(const fs::path& xyz, const fs::path& q) {
  const auto dims = plot3d_dims(xyz, "xyz");
  const std::uint64_t n = saturating_mul(saturating_mul(dims[0], dims[1]), dims[2]);  // < 2^93: saturates, never wraps
  const std::uint64_t need = saturating_add(12, saturating_mul(n, 12)), have = fs::file_size(xyz);
  const std::string grid = std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" + std::to_string(dims[2]);
  if (have < need)
    fail_input(xyz.string(), "xyz file: " + std::to_string(have) + " bytes, a single-precision grid of " + grid + " points needs " +
                                 std::to_string(need));
  if (q.empty()) return;
  const auto qdims = plot3d_dims(q, "q");
  if (qdims != dims)
    fail_input(q.string(), "q file: grid sizes " + std::to_string(qdims[0]) + "x" + std::to_string(qdims[1]) + "x" + std::to_string(qdims[2]) +
                               " differ from the xyz file's " + grid);
  const std::uint64_t qneed = saturating_add(12 + 16, saturating_mul(n, 20)), qhave = fs::file_size(q);
  if (qhave < qneed)
    fail_input(q.string(), "q file: " + std::to_string(qhave) + " bytes, the 5 values per point of a " + grid + " grid need " + std::to_string(qneed));
}

// Runs a VTK reader's Update(): a C++ exception escaping VTK on a malformed file (std::length_error
// from a std::vector VTK sizes from the file, std::bad_alloc; found by fuzz/targets/vtk_xml) is an
// InputError naming the file.
template <typename Algorithm>
void vtk_update(Algorithm* algorithm, const fs::path& path, const char* what) {
  try {
    algorithm->Update();
  } catch (const std::exception& e) {
    fail_input(path.string(), std::string(what) + " failed: " + e.what());
  }
}

template <typename Reader>
void update_reader(Reader* reader, const fs::path& path, const char* what) {
  VtkErrors errors(reader);
  vtk_update(reader, path, what);
  errors.check(path, what);
  if (reader->GetErrorCode() != 0)
    fail_input(path.string(), std::string(what) + " failed: " + vtkErrorCode::GetStringFromErrorCode(reader->GetErrorCode()));
}

// vtkDataArray with the values of `values` in `type`.
template <typename T>
vtkSmartPointer<vtkDataArray> typed_array(const std::vector<T>& values, ValueType type, const std::string& name) {
  vtkSmartPointer<vtkDataArray> array = vtkSmartPointer<vtkDataArray>::Take(vtkDataArray::CreateDataArray(vtk_type_of(type)));
  array->SetName(name.c_str());
  array->SetNumberOfComponents(1);
  array->SetNumberOfTuples(vtkIdType(values.size()));
  switch (array->GetDataType()) {
    vtkTemplateMacro({
      auto* p = static_cast<VTK_TT*>(array->GetVoidPointer(0));
      for (std::size_t i = 0; i < values.size(); ++i) p[i] = static_cast<VTK_TT>(values[i]);
    });
  }
  return array;
}

vtkSmartPointer<vtkImageData> make_image(const Grid& grid) {
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(grid.dims[0], grid.dims[1], grid.dims[2]);
  image->SetSpacing(grid.spacing.x(), grid.spacing.y(), grid.spacing.z());
  image->SetOrigin(grid.origin.x(), grid.origin.y(), grid.origin.z());
  return image;
}

// Writes `data` with the XML writer `Writer` to `path`, atomically.
template <typename Writer>
void write_xml(vtkDataObject* data, const fs::path& path) {
  write_atomically(path, [&](const fs::path& tmp) {
    vtkNew<Writer> writer;
    VtkErrors errors(writer);
    writer->SetInputData(data);
    writer->SetFileName(tmp.c_str());
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();  // raw binary, zlib-compressed blocks (the default compressor)
    const int ok = writer->Write();
    errors.check(path, "writing");
    if (!ok) fail_input(path.string(), "cannot write file");
  });
}

vtkSmartPointer<vtkDoubleArray> attribute_array(const Attribute& a) {
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(a.name.c_str());
  array->SetNumberOfComponents(a.components);
  array->SetNumberOfTuples(vtkIdType(a.tuples()));
  std::copy(a.values.begin(), a.values.end(), array->GetPointer(0));
  return array;
}

vtkSmartPointer<vtkPoints> points_of(const Mesh& mesh) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(vtkIdType(mesh.points.size()));
  for (std::size_t i = 0; i < mesh.points.size(); ++i)
    points->SetPoint(vtkIdType(i), mesh.points[i].x(), mesh.points[i].y(), mesh.points[i].z());
  return points;
}

void add_attributes(const Mesh& mesh, vtkDataSet* data) {
  for (const auto& a : mesh.point_data) data->GetPointData()->AddArray(attribute_array(a));
  for (const auto& a : mesh.cell_data) data->GetCellData()->AddArray(attribute_array(a));
}

// A label volume's values in a type that holds them: its source type if it fits.
ValueType label_storage_type(const LabelVolume& labels) {
  std::uint16_t max_label = 0;
  for (auto l : labels.labels) max_label = std::max(max_label, l);
  const ValueType t = labels.source_type;
  const double max_of_type = t == ValueType::UInt8 ? 255 : t == ValueType::Int8 ? 127 : t == ValueType::Int16 ? 32767 : 65535;
  if (!is_floating(t) && max_label <= max_of_type) return t;
  return max_label > 255 ? ValueType::UInt16 : ValueType::UInt8;
}

}  // namespace

Data read_metaimage(const fs::path& path, VoxelKind kind) {
  require_file(path);
  const MetaCompressed compressed = check_meta_header(path);
  vtkNew<vtkMetaImageReader> reader;
  reader->SetFileName(path.c_str());
  update_reader(reader.Get(), path, "reading MetaImage");
  if (!compressed.data_file.empty()) decompress_meta_data(compressed, volume_array(reader->GetOutput(), path), path);
  return image_to_data(reader->GetOutput(), kind, path);
}

Data read_nifti(const fs::path& path, VoxelKind kind) {
  require_file(path);
  vtkNew<vtkNIFTIImageReader> reader;
  if (!reader->CanReadFile(path.c_str())) fail_input(path.string(), "not a NIfTI-1/2 file (bad header or magic)");
  reader->SetFileName(path.c_str());
  update_reader(reader.Get(), path, "reading NIfTI");
  if (reader->GetTimeDimension() > 1)
    fail_input(path.string(), "field 'dim': " + std::to_string(reader->GetTimeDimension()) + " time points, expected a single 3-D volume");
  Data data = image_to_data(reader->GetOutput(), kind, path);
  // scl_slope / scl_inter: stored values are rescaled (slope 0 means "not set").
  const double slope = reader->GetRescaleSlope(), intercept = reader->GetRescaleIntercept();
  if (auto* volume = std::get_if<Volume>(&data); volume && slope != 0 && (slope != 1 || intercept != 0)) {
    for (auto& v : volume->values) v = float(v * slope + intercept);
    volume->source_type = ValueType::Float32;
    volume->update_range();
  }
  return data;
}

Data read_vtk_legacy(const fs::path& path, VoxelKind kind) {
  require_file(path);
  {
    // VTK only logs a warning for a file that is not VTK at all; say so here, naming the line.
    std::ifstream in(path, std::ios::binary);
    std::string first;
    std::getline(in, first);
    if (first.rfind("# vtk DataFile Version", 0) != 0)
      fail_input(path.string(), "line 1: expected '# vtk DataFile Version x.y' (a legacy VTK file), found '" + first.substr(0, 40) + "'");
  }
  check_legacy_counts(path);
  // The reader for the DATASET type, used directly: vtkDataSetReader would hide the inner reader,
  // whose complaints about short data ("Error reading ascii data") are warnings, errors here.
  vtkNew<vtkDataSetReader> probe;
  probe->SetFileName(path.c_str());
  VtkErrors probe_errors(probe);
  vtkSmartPointer<vtkDataReader> reader;
  switch (probe->ReadOutputType()) {
    case VTK_STRUCTURED_POINTS:
    case VTK_IMAGE_DATA: reader = vtkSmartPointer<vtkStructuredPointsReader>::New(); break;
    case VTK_STRUCTURED_GRID: reader = vtkSmartPointer<vtkStructuredGridReader>::New(); break;
    case VTK_RECTILINEAR_GRID: reader = vtkSmartPointer<vtkRectilinearGridReader>::New(); break;
    case VTK_UNSTRUCTURED_GRID: reader = vtkSmartPointer<vtkUnstructuredGridReader>::New(); break;
    case VTK_POLY_DATA: reader = vtkSmartPointer<vtkPolyDataReader>::New(); break;
    default:
      fail_input(path.string(), "DATASET: expected STRUCTURED_POINTS, STRUCTURED_GRID, RECTILINEAR_GRID, UNSTRUCTURED_GRID or POLYDATA");
  }
  reader->SetFileName(path.c_str());
  reader->ReadAllScalarsOn();
  reader->ReadAllVectorsOn();
  reader->ReadAllNormalsOn();
  reader->ReadAllTensorsOn();
  reader->ReadAllColorScalarsOn();
  reader->ReadAllTCoordsOn();
  reader->ReadAllFieldsOn();
  VtkErrors errors(reader, VtkErrors::WarningsAreErrors);
  {
    CapturedOutput output;
    vtk_update(reader.Get(), path, "reading legacy VTK");
    if (!output.messages().empty()) fail_input(path.string(), "reading legacy VTK failed: " + output.messages().front());
  }
  errors.check(path, "reading legacy VTK");
  vtkDataObject* output = reader->GetOutputDataObject(0);
  if (!output) fail_input(path.string(), "not a legacy VTK data set (expected '# vtk DataFile Version' and a DATASET line)");
  return dataset_to_data(output, kind, path);
}

Data read_vtk_xml(const fs::path& path, VoxelKind kind) {
  require_file(path);
  check_xml_counts(path);
  vtkNew<vtkXMLGenericDataObjectReader> reader;
  reader->SetFileName(path.c_str());
  VtkErrors errors(reader);
  vtk_update(reader.Get(), path, "reading VTK XML");
  errors.check(path, "reading VTK XML");
  vtkDataObject* output = reader->GetOutputDataObject(0);
  if (!output) fail_input(path.string(), "not a VTK XML data set");
  return dataset_to_data(output, kind, path);
}

fs::path plot3d_q_file(const fs::path& xyz) {
  const std::string stem = xyz.stem().string();
  std::vector<fs::path> candidates;
  if (const auto p = stem.rfind("xyz"); p != std::string::npos) {
    const std::string q = stem.substr(0, p) + "q" + stem.substr(p + 3);
    fs::path file = xyz.parent_path() / q;
    file += xyz.extension();
    candidates.push_back(file);
  }
  candidates.push_back(fs::path(xyz).replace_extension(".q"));
  for (const auto& c : candidates)
    if (std::error_code ec; c != xyz && fs::exists(c, ec)) return c;
  return {};
}

Mesh read_plot3d(const fs::path& xyz, const fs::path& q) {
  require_file(xyz);
  if (!q.empty()) require_file(q);
  check_plot3d_sizes(xyz, q);
  vtkNew<vtkMultiBlockPLOT3DReader> reader;
  reader->SetXYZFileName(xyz.c_str());
  if (!q.empty()) reader->SetQFileName(q.c_str());
  // The bundled layout (PROVENANCE.md): binary, big-endian, one grid, no record markers, no IBLANK.
  reader->AutoDetectFormatOff();
  reader->BinaryFileOn();
  reader->MultiGridOff();
  reader->HasByteCountOff();
  reader->IBlankingOff();
  reader->TwoDimensionalGeometryOff();
  reader->DoublePrecisionOff();
  reader->SetByteOrderToBigEndian();
  update_reader(reader.Get(), q.empty() ? xyz : q, "reading PLOT3D");
  vtkMultiBlockDataSet* blocks = reader->GetOutput();
  auto* grid = blocks && blocks->GetNumberOfBlocks() > 0 ? vtkStructuredGrid::SafeDownCast(blocks->GetBlock(0)) : nullptr;
  if (!grid || grid->GetNumberOfPoints() == 0) fail_input(xyz.string(), "PLOT3D reader produced no grid (expected a single binary big-endian grid)");
  // VTK's names -> fcv's (PROVENANCE.md: q holds density, momentum (3), stagnation energy).
  const std::map<std::string, std::string> names = {{"Density", "density"}, {"Momentum", "momentum"}, {"StagnationEnergy", "energy"}};
  Mesh mesh = dataset_to_mesh(grid, xyz);
  for (auto& a : mesh.point_data)
    if (auto it = names.find(a.name); it != names.end()) a.name = it->second;
  if (!q.empty() && (!mesh.find_point_attribute("density") || !mesh.find_point_attribute("momentum") || !mesh.find_point_attribute("energy")))
    fail_input(q.string(), "q file did not give density, momentum and energy");
  mesh.name = xyz.stem().string();
  return mesh;
}

Mesh read_exodus(const fs::path& path) {
  require_file(path);
  vtkNew<vtkExodusIIReader> reader;
  VtkErrors errors(reader);
  if (!reader->CanReadFile(path.c_str())) fail_input(path.string(), "not an ExodusII file");
  reader->SetFileName(path.c_str());
  reader->UpdateInformation();
  errors.check(path, "reading ExodusII");
  reader->SetAllArrayStatus(vtkExodusIIReader::NODAL, 1);
  reader->SetAllArrayStatus(vtkExodusIIReader::ELEM_BLOCK, 1);
  reader->GenerateObjectIdCellArrayOff();
  reader->GenerateGlobalElementIdArrayOff();
  reader->GenerateGlobalNodeIdArrayOff();
  reader->GenerateImplicitElementIdArrayOff();
  reader->GenerateImplicitNodeIdArrayOff();
  reader->GenerateFileIdArrayOff();
  vtk_update(reader.Get(), path, "reading ExodusII");
  errors.check(path, "reading ExodusII");
  // Element blocks are leaves of the multiblock output; several are merged (shared nodes joined).
  std::vector<vtkUnstructuredGrid*> blocks;
  auto* output = vtkCompositeDataSet::SafeDownCast(reader->GetOutputDataObject(0));
  if (output) {
    vtkSmartPointer<vtkCompositeDataIterator> it = vtkSmartPointer<vtkCompositeDataIterator>::Take(output->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
      if (auto* ug = vtkUnstructuredGrid::SafeDownCast(it->GetCurrentDataObject()); ug && ug->GetNumberOfCells() > 0) blocks.push_back(ug);
  }
  if (blocks.empty()) fail_input(path.string(), "no element blocks with cells");
  Mesh mesh;
  if (blocks.size() == 1) {
    mesh = dataset_to_mesh(blocks.front(), path);
  } else {
    vtkNew<vtkAppendFilter> append;
    append->MergePointsOn();
    for (auto* b : blocks) append->AddInputData(b);
    update_reader(append.Get(), path, "merging ExodusII blocks");
    mesh = dataset_to_mesh(append->GetOutput(), path);
  }
  mesh.name = path.stem().string();
  return mesh;
}

void write_vti(const Volume& volume, const fs::path& path) {
  if (path.extension() != ".vti") fail_input(path.string(), "expected a .vti file name");
  auto image = make_image(volume.grid);
  image->GetPointData()->SetScalars(typed_array(volume.values, volume.source_type, volume.name.empty() ? "values" : volume.name));
  write_xml<vtkXMLImageDataWriter>(image, path);
}

void write_vti(const LabelVolume& labels, const fs::path& path) {
  if (path.extension() != ".vti") fail_input(path.string(), "expected a .vti file name");
  auto image = make_image(labels.grid);
  image->GetPointData()->SetScalars(typed_array(labels.labels, label_storage_type(labels), labels.name.empty() ? "labels" : labels.name));
  write_xml<vtkXMLImageDataWriter>(image, path);
}

void write_vti(const VoxelGrid& grid, const fs::path& path) {
  if (path.extension() != ".vti") fail_input(path.string(), "expected a .vti file name");
  if (grid.cell.size() != grid.voxels() || grid.voxels() == 0) fail_input(path.string(), "the grid has no cell per voxel");
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(grid.dims[0], grid.dims[1], grid.dims[2]);
  image->SetSpacing(grid.spacing[0], grid.spacing[1], grid.spacing[2]);
  image->SetOrigin(grid.origin[0], grid.origin[1], grid.origin[2]);
  vtkNew<vtkIntArray> cells;
  cells->SetName("cell_id");
  cells->SetNumberOfValues(vtkIdType(grid.cell.size()));
  for (std::size_t v = 0; v < grid.cell.size(); ++v) cells->SetValue(vtkIdType(v), grid.cell[v]);
  image->GetPointData()->AddArray(cells);
  for (const auto& a : grid.arrays) {
    if (a.values.size() != grid.voxels() * std::size_t(std::max(a.components, 1)))
      fail_input(path.string(), "array '" + a.name + "' has " + std::to_string(a.values.size()) + " values for " +
                                    std::to_string(grid.voxels()) + " voxels");
    vtkNew<vtkFloatArray> array;
    array->SetName(a.name.c_str());
    array->SetNumberOfComponents(a.components);
    array->SetNumberOfTuples(vtkIdType(grid.voxels()));
    std::copy(a.values.begin(), a.values.end(), array->GetPointer(0));
    image->GetPointData()->AddArray(array);
  }
  write_xml<vtkXMLImageDataWriter>(image, path);
}

void write_vts(const Mesh& mesh, const fs::path& path) {
  if (path.extension() != ".vts") fail_input(path.string(), "expected a .vts file name");
  if (!mesh.is_structured()) fail_input(path.string(), "a .vts file holds a curvilinear (structured) grid; this mesh is unstructured: use .vtu");
  mesh.validate(path.string());
  vtkNew<vtkStructuredGrid> grid;
  grid->SetDimensions(mesh.structured_dims[0], mesh.structured_dims[1], mesh.structured_dims[2]);
  grid->SetPoints(points_of(mesh));
  add_attributes(mesh, grid);
  write_xml<vtkXMLStructuredGridWriter>(grid, path);
}

vtkSmartPointer<vtkUnstructuredGrid> mesh_to_vtk(const Mesh& mesh) {
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(points_of(mesh));
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  vtkNew<vtkUnsignedCharArray> types;
  if (mesh.is_structured()) {
    // A curvilinear grid becomes its implied hexahedra (VTK node order).
    const auto& d = mesh.structured_dims;
    auto node = [&](int i, int j, int k) { return vtkIdType(i + d[0] * (j + d[1] * std::int64_t(k))); };
    offsets->InsertNextValue(0);
    for (int k = 0; k + 1 < d[2]; ++k)
      for (int j = 0; j + 1 < d[1]; ++j)
        for (int i = 0; i + 1 < d[0]; ++i) {
          const vtkIdType hex[8] = {node(i, j, k),         node(i + 1, j, k),         node(i + 1, j + 1, k),     node(i, j + 1, k),
                                    node(i, j, k + 1),     node(i + 1, j, k + 1),     node(i + 1, j + 1, k + 1), node(i, j + 1, k + 1)};
          for (vtkIdType id : hex) connectivity->InsertNextValue(id);
          offsets->InsertNextValue(connectivity->GetNumberOfValues());
          types->InsertNextValue(VTK_HEXAHEDRON);
        }
  } else {
    for (auto o : mesh.cell_offsets) offsets->InsertNextValue(vtkIdType(o));
    for (auto c : mesh.connectivity) connectivity->InsertNextValue(vtkIdType(c));
    for (auto t : mesh.cell_types) types->InsertNextValue(static_cast<unsigned char>(t));
  }
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);
  grid->SetCells(types, cells);
  add_attributes(mesh, grid);
  return grid;
}

void write_vtu(const Mesh& mesh, const fs::path& path) {
  if (path.extension() != ".vtu") fail_input(path.string(), "expected a .vtu file name");
  mesh.validate(path.string());
  write_xml<vtkXMLUnstructuredGridWriter>(mesh_to_vtk(mesh), path);
}

void write_vtp(const std::vector<Polyline>& lines, const fs::path& path) {
  if (path.extension() != ".vtp") fail_input(path.string(), "expected a .vtp file name");
  vtkNew<vtkPolyData> poly;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> cells;
  std::map<std::string, vtkSmartPointer<vtkDoubleArray>> arrays;  // per-point attributes, by name
  for (const auto& l : lines)
    for (const auto& [name, values] : l.attributes) {
      if (values.size() != l.points.size())
        fail_input(path.string(), "polyline attribute '" + name + "': " + std::to_string(values.size()) + " values for " +
                                      std::to_string(l.points.size()) + " points");
      if (!arrays.count(name)) {
        arrays[name] = vtkSmartPointer<vtkDoubleArray>::New();
        arrays[name]->SetName(name.c_str());
      }
    }
  for (const auto& l : lines) {
    cells->InsertNextCell(vtkIdType(l.points.size()));
    for (std::size_t i = 0; i < l.points.size(); ++i) {
      cells->InsertCellPoint(points->InsertNextPoint(l.points[i].data()));
      for (auto& [name, array] : arrays) {
        auto it = l.attributes.find(name);
        array->InsertNextValue(it == l.attributes.end() ? std::nan("") : it->second[i]);  // a line without it: NaN
      }
    }
  }
  poly->SetPoints(points);
  poly->SetLines(cells);
  for (auto& [name, array] : arrays) poly->GetPointData()->AddArray(array);
  write_xml<vtkXMLPolyDataWriter>(poly, path);
}

}  // namespace fcv
