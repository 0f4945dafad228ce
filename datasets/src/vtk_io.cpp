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
#include "datasets/src/netcdf_header.h"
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
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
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

// VTK 9.1's XML readers hand over cell lists as the file gives them: offsets that do not match
// the connectivity, or cells too small for their kind, crash vtkPolyData::GetCellType (its
// BuildCells; fuzz/corpus/vtk_xml/reg-polys-offsets-short, reg-polys-ids-beyond-points). Checked
// before any cell is asked for.
void check_cell_arrays(vtkDataSet* data, const std::string& where) {
  // `min_points`: what vtkPolyData::BuildCells accepts per cell (a polygon of fewer than 3
  // points leaves it without a cell map: "Invalid cell size for polys")
  auto check = [&](vtkCellArray* cells, const char* name, vtkIdType min_points) {
    if (!cells || cells->GetNumberOfCells() == 0) return;
    if (!cells->IsValid())
      fail_input(where, std::string(name) + ": the cell offsets do not match the connectivity (expected increasing offsets from 0 to its " +
                            std::to_string(cells->GetNumberOfConnectivityIds()) + " point ids)");
    for (vtkIdType c = 0; c < cells->GetNumberOfCells(); ++c)
      if (cells->GetCellSize(c) < min_points)
        fail_input(where, std::string(name) + ": cell " + std::to_string(c) + " has " + std::to_string(cells->GetCellSize(c)) +
                              " points, expected at least " + std::to_string(min_points));
  };  // (point ids beyond the points are Mesh::validate's: it names the cell)
  if (auto* pd = vtkPolyData::SafeDownCast(data)) {
    check(pd->GetVerts(), "Verts", 1);
    check(pd->GetLines(), "Lines", 2);
    check(pd->GetPolys(), "Polys", 3);
    check(pd->GetStrips(), "Strips", 3);
  } else if (auto* ug = vtkUnstructuredGrid::SafeDownCast(data)) {
    check(ug->GetCells(), "Cells", 1);
    const vtkIdType cells = ug->GetCells() ? ug->GetCells()->GetNumberOfCells() : 0;
    const vtkIdType types = ug->GetCellTypesArray() ? ug->GetCellTypesArray()->GetNumberOfTuples() : 0;
    if (cells != types) fail_input(where, "Cells: " + std::to_string(cells) + " cells but " + std::to_string(types) + " cell types");
  }
}

Mesh dataset_to_mesh(vtkDataSet* data, const fs::path& file) {
  const std::string where = file.string();
  Mesh mesh;
  mesh.name = file.stem().string();
  int dims[3] = {0, 0, 0};
  if (auto* sg = vtkStructuredGrid::SafeDownCast(data)) sg->GetDimensions(dims);
  else if (auto* rg = vtkRectilinearGrid::SafeDownCast(data)) rg->GetDimensions(dims);
  const vtkIdType n_points = data->GetNumberOfPoints();
  // an extent whose end is before its start (WholeExtent="5 1 ..."; fuzz/corpus/vtk_xml/reg-inverted-extent)
  // gives negative sizes, and a negative count would reach std::vector::resize
  if (n_points < 0 || dims[0] < 0 || dims[1] < 0 || dims[2] < 0)
    fail_input(where, "the grid's extent gives dimensions " + std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" +
                          std::to_string(dims[2]) + " (" + std::to_string(n_points) + " points), expected sizes >= 0 (an extent's end before its start?)");
  mesh.points.resize(std::size_t(n_points));
  for (vtkIdType i = 0; i < n_points; ++i) {
    double p[3];
    data->GetPoint(i, p);
    mesh.points[std::size_t(i)] = Eigen::Vector3d(p[0], p[1], p[2]);
  }
  if (dims[0] > 0) {
    mesh.structured_dims = {dims[0], dims[1], dims[2]};
  } else {
    check_cell_arrays(data, where);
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
  std::uint64_t data_offset = 0;                              // the byte after the ElementDataFile line (.mha: the data)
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
    if (eq == std::string::npos) {
      // MetaIO reads a key's value on from there (it took "ElementDataFile" + newline + the next
      // line for a file name, opened nothing and leaked its stream; fuzz/corpus/metaimage/reg-key-without-value)
      if (trim(line).empty()) continue;
      fail_input(path.string(), "line " + std::to_string(line_no) + ": '" + trim(line).substr(0, 40) + "' has no '=' (expected 'Key = value')");
    }
    const std::string key = trim(line.substr(0, eq));
    h.fields[key] = {trim(line.substr(eq + 1)), line_no};
    if (key == "ElementDataFile") {  // the last field; binary data may follow (.mha)
      const std::streamoff after = in.tellg();
      h.data_offset = after < 0 ? fs::file_size(path) : std::uint64_t(after);
      break;
    }
  }
  return h;
}

// What check_meta_header found: the zlib-compressed data that fcv decompresses itself.
struct MetaCompressed {
  fs::path data_file;            // empty: VTK reads the data as they are
  std::uint64_t data_offset = 0;  // where the stream starts in it (LOCAL: after the header)
  bool big_endian = false;
};

// A MetaIO boolean (metaObject.cxx / metaImage.cxx M_Read): true when it starts with T, t or 1.
bool meta_true(const std::string& value) { return !value.empty() && (value[0] == 'T' || value[0] == 't' || value[0] == '1'); }

// A MetaImage file name pattern ("name%03d.raw min max step"): its first word holds exactly one
// printf conversion of an int (%d, %i, %u, %o, %x, %X, with flags and a width), "%%" aside.
bool meta_pattern_is_one_integer(const std::string& name) {
  const std::string pattern = name.substr(0, name.find_first_of(" \t"));
  int conversions = 0;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') continue;
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    while (j < pattern.size() && std::strchr("-+ #0", pattern[j])) ++j;
    while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j]))) ++j;
    if (j >= pattern.size() || !std::strchr("diuoxX", pattern[j])) return false;
    ++conversions;
    i = j;
  }
  return conversions == 1;
}

// ElementDataFile = LIST [d]: one slice file per line after the header, each of the first d axes'
// voxels (d: the second word, else NDims - 1), as MetaIO 9.1 reads them (metaImage.cxx
// ReadStream): an empty line makes it read before the name's first character (a SEGV found by
// fuzz/targets/metaimage, fuzz/corpus/metaimage/reg-list-empty-line), and a missing or short
// slice file leaves zeros. Each slice file must exist and hold exactly its voxels.
void check_meta_list(const fs::path& path, const MetaHeader& h, const std::string& name, int line, const std::array<std::uint64_t, 3>& sizes,
                     std::uint64_t voxel_bytes) {
  const std::string where = "field 'ElementDataFile' (line " + std::to_string(line) + ", '" + name + "')";
  std::istringstream words(name);
  std::string list_word, dim_word;
  words >> list_word >> dim_word;
  int slice_dims = dim_word.empty() ? 0 : int(std::atof(dim_word.c_str()));
  if (slice_dims <= 0 || slice_dims > 3) slice_dims = 2;  // MetaIO: 0 or more than NDims means NDims - 1 (NDims is 3 here)
  std::uint64_t files = 1, slice_voxels = 1;
  for (int a = 0; a < 3; ++a) (a < slice_dims ? slice_voxels : files) *= sizes[std::size_t(a)];
  const std::string text = read_text_file(path);
  std::istringstream lines(text.substr(std::min<std::size_t>(text.size(), h.data_offset)));
  std::uint64_t named = 0;
  for (std::string s; named < files && !lines.eof(); ) {
    std::getline(lines, s);
    if (lines.eof()) break;  // MetaIO skips a last line without its newline
    const std::string slice = "slice " + std::to_string(named) + " of " + std::to_string(files);
    if (s.empty()) fail_input(path.string(), where + ": " + slice + " has an empty file name (expected one slice file name per line)");
    while (s.size() > 1 && (std::isspace(static_cast<unsigned char>(s.back())) || !std::isprint(static_cast<unsigned char>(s.back())))) s.pop_back();
    const fs::path file = fs::path(s).is_absolute() ? fs::path(s) : path.parent_path() / s;
    std::error_code error;
    if (!fs::is_regular_file(file, error))
      fail_input(path.string(), where + ": " + slice + ": '" + file.string() + "' is no regular file");
    if (fs::file_size(file) != slice_voxels * voxel_bytes)
      fail_input(file.string() + " (" + slice + " of " + path.string() + ")",
                 "has " + std::to_string(fs::file_size(file)) + " bytes, its " + std::to_string(slice_voxels) + " voxels need exactly " +
                     std::to_string(slice_voxels * voxel_bytes));
    ++named;
  }
  if (named < files)
    fail_input(path.string(), where + ": names " + std::to_string(named) + " slice files, DimSize needs " + std::to_string(files) +
                                  " (one per line, each line ending in a newline)");
}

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
  std::array<std::uint64_t, 3> sizes{};
  for (long long d; ds >> d; ++n_dims) {
    if (n_dims < 3) sizes[std::size_t(n_dims)] = std::uint64_t(std::max(d, 0LL));
    if (d <= 0)
      fail_input(path.string(), "field 'DimSize' (line " + std::to_string(dim_size->second) + "): size " + std::to_string(n_dims) + " is " +
                                    std::to_string(d) + ", expected a positive integer");
    if (__builtin_mul_overflow(voxels, std::uint64_t(d), &voxels))
      fail_input(path.string(), "field 'DimSize' (line " + std::to_string(dim_size->second) + "): the product of the sizes overflows");
  }
  if (n_dims != 3)
    fail_input(path.string(), "field 'DimSize' (line " + std::to_string(dim_size->second) + "): expected 3 sizes, found " + std::to_string(n_dims));
  // MetaIO sizes its per-axis fields by NDims before reading them (NDims = -3 kept its header
  // parser busy for over a second; fuzz/corpus/metaimage/reg-ndims-negative)
  const auto* n_dims_field = field("NDims");
  if (!n_dims_field) fail_input(path.string(), "field 'NDims' is missing (expected NDims = 3)");
  if (std::atof(n_dims_field->first.c_str()) != 3)
    fail_input(path.string(), "field 'NDims' (line " + std::to_string(n_dims_field->second) + "): '" + n_dims_field->first.substr(0, 20) +
                                  "', expected 3 (a 3-D volume)");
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
  const auto* compressed_field = field("CompressedData");
  const bool compressed = compressed_field && meta_true(compressed_field->first);
  // Compressed data are decompressed by fcv, never by MetaIO (read_metaimage): MetaIO inflated a
  // fuzzed stream for over a second (fuzz/targets/metaimage) and reads only CompressedDataSize bytes.
  MetaCompressed out;
  // ElementByteOrderMSB, then BinaryDataByteOrderMSB (MetaIO reads them in this order; the last one counts)
  for (const char* key : {"ElementByteOrderMSB", "BinaryDataByteOrderMSB"})
    if (const auto* msb = field(key)) out.big_endian = meta_true(msb->first);
  if (name.find('%') != std::string::npos && name.rfind("LIST", 0) != 0 && !meta_pattern_is_one_integer(name))
    // MetaIO formats the pattern with snprintf and one int (metaImage.cxx ReadStream): "%s" or
    // "%n" read or write through that int (a SEGV found by fuzz/targets/metaimage,
    // fuzz/corpus/metaimage/reg-pattern-format)
    fail_input(path.string(), "field 'ElementDataFile' (line " + std::to_string(data_file->second) + "): the file name pattern '" + name.substr(0, 60) +
                                  "' must hold exactly one integer conversion (such as %03d; %% for a percent sign)");
  if (name.rfind("LIST", 0) == 0 && !compressed) {
    check_meta_list(path, h, name, data_file->second, sizes, std::uint64_t(tb->second) * std::uint64_t(channels));
    return {};
  }
  if (name == "LOCAL" || name.rfind("LIST", 0) == 0 || name.find('%') != std::string::npos) {
    if (!compressed) return {};
    if (name != "LOCAL")
      fail_input(path.string(), "field 'ElementDataFile' (line " + std::to_string(data_file->second) + "): '" + name +
                                    "' with CompressedData: compressed data in a list or pattern of files is not supported (expected one data file or LOCAL)");
    out.data_file = path;
    out.data_offset = h.data_offset;
    return out;
  }
  const fs::path raw = fs::path(name).is_absolute() ? fs::path(name) : path.parent_path() / name;
  std::error_code exists_error;
  if (!fs::exists(raw, exists_error))
    fail_input(path.string(), "field 'ElementDataFile' (line " + std::to_string(data_file->second) + "): data file '" + raw.string() +
                                  "' does not exist");
  if (!fs::is_regular_file(raw))  // "ElementDataFile =" (the folder) or a device: fs::file_size would throw filesystem_error
    fail_input(path.string(), "field 'ElementDataFile' (line " + std::to_string(data_file->second) + "): data file '" + raw.string() +
                                  "' is not a regular file");
  if (compressed) {
    out.data_file = raw;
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

// Decompresses a MetaImage zlib stream (the data file, or an .mha's data after its header) into
// the samples of `array`. VTK's MetaIO would read only CompressedDataSize bytes of the stream and
// leave the remaining voxels as they were: the bundled frog's header says 260020 for a
// 262087-byte stream, which lost its last 3% of voxels. Here the whole stream is decompressed and
// must give exactly DimSize × ElementType bytes.
void decompress_meta_data(const MetaCompressed& compressed, vtkDataArray* array, const fs::path& header) {
  const std::string where = compressed.data_file == header ? header.string() + " (its data after the header)"
                                                           : compressed.data_file.string() + " (data file of " + header.string() + ")";
  const std::string file = read_text_file(compressed.data_file);
  const std::string stream = file.substr(std::min<std::size_t>(file.size(), compressed.data_offset));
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

// Legacy VTK: the sections VTK 9.1's dataset readers read into a crash (fuzz/targets/vtk_legacy;
// VTK 9.1.0's IO/Legacy sources). In the geometry part of a file (before POINT_DATA / CELL_DATA):
//  - vtkPolyDataReader reads a cell list of a file before version 5 (VERTICES, LINES, POLYGONS or
//    TRIANGLE_STRIPS "ncells size", then `size` ints); when the ints are not all there it closes
//    the file and carries on reading from the closed (null) stream, a SEGV in ReadString
//    (ReadMeshSimple's readCellArray returns true after the failure; "return false" upstream since
//    VTK commit 79c8b833, 2022);
//  - every dataset reader calls Delete() on what ReadFieldData returned for a FIELD section, null
//    when the header or an array cannot be read (a null read; vtkStructuredGridReader's
//    information pass does so for every word of the file that starts with "field");
//  - vtkCellArray::ImportLegacyFormat walks a legacy cell list by its point counts, past the list's
//    end when a count is larger than what is left (the unstructured-grid reader's ASCII
//    ReadCellsLegacy writes past its buffer the same way); a negative count gives decreasing offsets;
//  - an array (POINTS, coordinates, a FIELD array) anywhere in a line escapes check_legacy_counts,
//    which reads counts at the start of a line only: its count is checked here.
// LegacyReplay reads the file as the 9.1 reader does, with the same istream operations on the same
// bytes (vtkDataReader's ReadLine, ReadString, Read, Peek and ReadArray), and throws an InputError
// where VTK would go wrong. Where VTK reports an error and stops reading (fcv rejects the file then
// anyway), or reaches what the replay does not model (string and variant arrays, an INFORMATION
// block of array metadata, version-5 cell arrays, BLANKING), the replay stops and leaves the rest to VTK.
class LegacyReplay {
 public:
  LegacyReplay(const fs::path& path, const std::string& text)
      : path_(path), text_(text), is_(text), max_values_(std::uint64_t(text.size()) * 8 + 64),
        why_("a file of " + std::to_string(text.size()) + " bytes holds") {
    is_.imbue(std::locale::classic());  // vtkDataReader::OpenVTKFile sets the classic locale
  }

  void run() {
    std::string dataset;
    // vtkStructuredGridReader::ReadMetaDataSimple (the information pass) first, then the reader's ReadMeshSimple
    if (header(dataset) && starts(dataset, "structured_grid")) {
      try {
        structured_grid_information();
      } catch (const Ends&) {
      }
    }
    is_.clear();
    is_.seekg(0);
    if (!header(dataset)) return;
    try {
      if (starts(dataset, "polydata")) geometry(Reader::PolyData);
      else if (starts(dataset, "structured_points")) geometry(Reader::StructuredPoints);
      else if (starts(dataset, "structured_grid")) geometry(Reader::StructuredGrid);
      else if (starts(dataset, "rectilinear_grid")) geometry(Reader::RectilinearGrid);
      else if (starts(dataset, "unstructured_grid")) unstructured_grid();
    } catch (const Ends&) {
    }
  }

 private:
  struct Ends {};  // VTK stops reading here, or the replay cannot follow it further
  enum class Reader { PolyData, StructuredPoints, StructuredGrid, RectilinearGrid };

  static std::string lower(std::string s) {
    for (auto& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
  }
  // strncmp(LowerCase(word), key, strlen(key)) == 0, as the readers compare their keywords
  static bool starts(const std::string& word, const char* key) { return lower(word).rfind(key, 0) == 0; }

  // ---- vtkDataReader's primitive reads
  bool read_line(std::string& out) {  // ReadLine: a line of at most 255 characters, the rest skipped
    char line[256] = {};
    is_.getline(line, 256);
    if (is_.fail()) {
      if (is_.eof()) return false;
      if (is_.gcount() == 255) {
        is_.clear();
        is_.ignore(std::numeric_limits<int>::max(), '\n');
      }
    }
    out = line;
    if (!out.empty() && out.back() == '\r') out.pop_back();
    return true;
  }
  bool read_string(std::string& out) {  // ReadString: one word of at most 255 characters
    char word[256] = {};
    is_.width(256);
    is_ >> word;
    if (is_.fail()) return false;
    out = word;
    return true;
  }
  template <typename T>
  bool read(T& value) {  // Read(T*)
    is_ >> value;
    return !is_.fail();
  }
  std::size_t peek(char* buffer, std::size_t n) {  // Peek
    is_.read(buffer, std::streamsize(n));
    const std::streamsize got = is_.gcount();
    if (!is_) is_.clear();
    is_.seekg(-got, std::ios_base::cur);
    return std::size_t(got);
  }
  // Where the next word starts (for messages).
  std::size_t next_word_at() {
    const std::streamoff p = is_.tellg();
    return p < 0 ? text_.size() : std::min(text_.size(), text_.find_first_not_of(" \t\n\v\f\r", std::size_t(p)));
  }
  [[noreturn]] void fail(std::size_t at, const std::string& what) const {
    const auto line = 1 + std::count(text_.begin(), text_.begin() + std::ptrdiff_t(std::min(at, text_.size())), '\n');
    fail_input(path_.string(), "line " + std::to_string(line) + ": " + what);
  }
  void claim(std::size_t at, const std::string& what, std::uint64_t values) const {
    const auto line = 1 + std::count(text_.begin(), text_.begin() + std::ptrdiff_t(std::min(at, text_.size())), '\n');
    check_claim(path_, "line " + std::to_string(line), what, values, max_values_, why_);
  }
  // Binary data: after the rest of the line, `bytes` raw bytes; false (at the end of the file, the
  // stream failed) if fewer are left, as istream::read leaves it.
  bool skip_binary(std::uint64_t bytes) {
    const std::streamoff p = is_.tellg();
    if (p < 0) return false;
    if (bytes > text_.size() - std::size_t(p)) {
      is_.seekg(0, std::ios_base::end);
      is_.setstate(std::ios_base::eofbit | std::ios_base::failbit);
      return false;
    }
    is_.seekg(std::streamoff(bytes), std::ios_base::cur);
    return true;
  }
  void skip_rest_of_line() {  // "suck up newline" before binary data
    char line[256];
    is_.getline(line, 256);
  }

  // ---- vtkDataReader::ReadHeader, then the DATASET line: the data set's type word
  bool header(std::string& dataset) {
    std::string line, word;
    if (!read_line(line) || line.rfind("# vtk DataFile Version", 0) != 0) return false;
    if (std::sscanf(line.c_str() + 22, "%d.%d", &major_, &minor_) != 2) major_ = 0;
    if (!read_line(line) || !read_string(word)) return false;  // the title, then ASCII or BINARY
    if (starts(word, "ascii")) binary_ = false;
    else if (starts(word, "binary")) binary_ = true;
    else return false;
    return read_string(word) && starts(word, "dataset") && read_string(dataset);
  }

  // ---- vtkDataReader::ReadArray: "" if VTK gets an array, else why it returns none.
  enum class Ascii { Id, Int, Short, UShort, UInt, Long, ULong, LongLong, ULongLong, Float, Double };
  struct ArrayType {
    const char* name;
    bool exact;   // strcmp, else a prefix (strncmp)
    Ascii ascii;  // the C++ type an ASCII value is read as
    int bytes;    // binary bytes per value (0: bits)
  };
  bool read_ascii(Ascii kind) {
    switch (kind) {
      case Ascii::Id: { long long v; return read(v); }
      case Ascii::Int: { int v; return read(v); }
      case Ascii::Short: { short v; return read(v); }
      case Ascii::UShort: { unsigned short v; return read(v); }
      case Ascii::UInt: { unsigned v; return read(v); }
      case Ascii::Long: { long v; return read(v); }
      case Ascii::ULong: { unsigned long v; return read(v); }
      case Ascii::LongLong: { long long v; return read(v); }
      case Ascii::ULongLong: { unsigned long long v; return read(v); }
      case Ascii::Float: { float v; return read(v); }
      case Ascii::Double: { double v; return read(v); }
    }
    return false;
  }
  std::string array(const std::string& type_word, long long tuples, long long components, std::size_t at, const std::string& what) {
    static constexpr ArrayType types[] = {
        {"bit", false, Ascii::Id, 0},           {"char", true, Ascii::Int, 1},           {"signed_char", true, Ascii::Int, 1},
        {"unsigned_char", false, Ascii::Int, 1}, {"short", false, Ascii::Short, 2},        {"unsigned_short", false, Ascii::UShort, 2},
        {"vtkidtype", false, Ascii::Int, 4},     {"int", false, Ascii::Int, 4},            {"unsigned_int", false, Ascii::UInt, 4},
        {"long", false, Ascii::Long, 8},         {"unsigned_long", false, Ascii::ULong, 8}, {"vtktypeint64", false, Ascii::LongLong, 8},
        {"vtktypeuint64", false, Ascii::ULongLong, 8}, {"float", false, Ascii::Float, 4}, {"double", false, Ascii::Double, 8}};
    const std::string type = lower(type_word);
    const ArrayType* t = nullptr;
    for (const auto& candidate : types)
      if (candidate.exact ? type == candidate.name : type.rfind(candidate.name, 0) == 0) {
        t = &candidate;
        break;
      }
    if (!t) {
      if (starts(type, "string") || starts(type, "utf8_string") || starts(type, "variant")) throw Ends{};
      return "type '" + type_word + "' is not one VTK reads (bit, char, unsigned_char, short, unsigned_short, int, unsigned_int, long, "
             "unsigned_long, vtkIdType, vtktypeint64, vtktypeuint64, float or double)";
    }
    const bool empty = tuples == 0 || components == 0;
    const std::uint64_t values = empty || tuples < 0 || components < 0 ? 0 : saturating_mul(std::uint64_t(tuples), std::uint64_t(components));
    if (!empty && (tuples < 0 || components < 0))
      fail(at, what + ": " + std::to_string(tuples) + " tuples of " + std::to_string(components) + " components, expected counts >= 0");
    if (!empty) claim(at, what, values);  // VTK allocates them first
    if (t->bytes == 0) {  // bits: eight to a byte when binary, one integer each when ASCII
      if (!empty) {
        if (binary_) {
          skip_rest_of_line();
          if (!skip_binary(values / 8 + (values % 8 != 0)))
            return "a bit array of " + std::to_string(values) + " values, more than the bytes left in the file";
        } else {
          for (std::uint64_t i = 0; i < values; ++i)
            if (!read_ascii(t->ascii)) return "a bit array of " + std::to_string(values) + " values has only " + std::to_string(i);
        }
      }
    } else if (binary_) {
      if (!empty) {  // vtkReadBinaryData: a short read is a warning, the array stays
        skip_rest_of_line();
        skip_binary(saturating_mul(values, std::uint64_t(t->bytes)));
      }
    } else {
      for (std::uint64_t i = 0; i < values && read_ascii(t->ascii); ++i) {  // vtkReadASCIIData: a short read is a warning
      }
    }
    after_array(components);
    return "";
  }
  // The end of ReadArray: blank lines, then an optional METADATA block (COMPONENT_NAMES, INFORMATION).
  void after_array(long long components) {
    char buffer[256];
    bool ready = false, fresh = false;
    std::size_t got = peek(buffer, 256);
    do {
      fresh = false;
      for (std::size_t i = 0; i < got; ++i) {
        if (buffer[i] == ' ' || buffer[i] == '\r') continue;
        if (buffer[i] == '\n') {
          std::string ignored;
          if (!read_line(ignored)) return;
          got = peek(buffer, 256);
          fresh = true;
          if (got == 0) return;
        } else {
          ready = true;
        }
        break;
      }
    } while (!ready && (got == 256 || fresh));
    if (peek(buffer, 8) < 8 || lower(std::string(buffer, 8)) != "metadata") return;
    std::string line;
    if (!read_line(line)) return;
    while (read_line(line)) {
      line = lower(line);
      if (line.empty()) break;
      if (line.rfind("component_names", 0) == 0) {
        for (long long i = 0; i < components; ++i)
          if (!read_line(line)) break;
        continue;
      }
      int keys = 0;
      if (line.rfind("information", 0) == 0 && std::sscanf(line.c_str(), "information %d", &keys) == 1) throw Ends{};
    }
  }

  // ---- ReadFieldData: VTK's readers Delete() what it returns without a look, so each way it
  // returns null is an error here.
  void field(std::size_t at, const std::string& word) {
    // vtkStructuredGridReader's information pass takes any word starting with "field" for one
    const std::string section = lower(word) == "field" ? "FIELD" : "'" + printable(word) + "' (a FIELD section to VTK 9.1)";
    std::string name;
    int arrays = 0;
    if (!(read_string(name) && read(arrays))) fail(at, section + ": expected the field's name and its number of arrays ('FIELD name count')");
    claim(at, "FIELD '" + name + "'", std::uint64_t(std::max(arrays, 0)));
    for (int i = 0; i < arrays; ++i) {
      const std::size_t array_at = next_word_at();
      const std::string which = section + " '" + printable(name) + "' array " + std::to_string(i + 1) + " of " + std::to_string(arrays);
      std::string array_name, type;
      long long components = 0, tuples = 0;
      if (!read_string(array_name)) fail(array_at, which + ": expected 'name components tuples type', found the end of the file");
      if (array_name == "NULL_ARRAY") continue;
      if (!(read(components) && read(tuples) && read_string(type)))
        fail(array_at, which + " ('" + printable(array_name) + "'): expected 'name components tuples type' and the values");
      const std::string problem = array(type, tuples, components, array_at, "field array '" + array_name + "'");
      if (!problem.empty()) fail(array_at, which + " ('" + printable(array_name) + "'): " + problem);
    }
  }

  // ---- a cell list before version 5: "KEYWORD ncells size", then `size` ints
  long long legacy_cells(std::size_t at, const std::string& keyword, bool unstructured) {
    long long cells = 0, size = 0;
    if (!(read(cells) && read(size)) || size < 0) throw Ends{};  // VTK reports it (a negative size: std::length_error)
    claim(at, keyword, std::uint64_t(size));
    const std::string what = keyword + " " + std::to_string(cells) + " " + std::to_string(size);
    const std::string layout = "expected each cell's point count followed by that many point ids, " + std::to_string(size) + " values in all";
    // vtkCellArray::ImportLegacyFormat's walk: a count, then that many ids, within the list
    long long cell = -1, ids_left = 0, count = 0, position = 0;
    auto next = [&](long long v) {
      ++position;
      if (ids_left > 0) {
        --ids_left;
        return;
      }
      ++cell;
      count = v;
      if (v < 0) fail(at, what + ": cell " + std::to_string(cell) + " has a point count of " + std::to_string(v) + " (" + layout + ")");
      if (v > size - position)
        fail(at, what + ": cell " + std::to_string(cell) + " has " + std::to_string(v) + " points, more than the " +
                     std::to_string(size - position) + " values left in the list (" + layout + ")");
      ids_left = v;
    };
    if (binary_) {
      skip_rest_of_line();
      if (is_.fail()) return cells;  // VTK's read then reads nothing and keeps its zeros; the stream stays failed
      const auto start = std::size_t(is_.tellg());
      if (!skip_binary(std::uint64_t(size) * 4)) {
        if (unstructured) throw Ends{};  // vtkUnstructuredGridReader reports it and stops
        fail(at, what + ": the cell list needs " + std::to_string(std::uint64_t(size) * 4) + " bytes (big-endian int32), " +
                     std::to_string(text_.size() - start) + " are left in the file");
      }
      for (long long i = 0; i < size; ++i) {
        const auto* b = reinterpret_cast<const unsigned char*>(text_.data() + start + std::size_t(i) * 4);
        next(std::int32_t(std::uint32_t(b[0]) << 24 | std::uint32_t(b[1]) << 16 | std::uint32_t(b[2]) << 8 | b[3]));
      }
    } else if (!unstructured) {  // ReadCellsLegacy(size, data): `size` ints, each must be there
      for (long long i = 0; i < size; ++i) {
        int v = 0;
        if (!read(v))
          fail(at, what + ": the cell list has " + std::to_string(i) + " of its " + std::to_string(size) + " integers (" + layout + ")");
        next(v);
      }
    } else {  // ReadCellsLegacy(size, data, 0, ncells, 0): per cell its count, then that many ids, into `size` ints
      for (long long c = 0; c < cells; ++c) {
        int v = 0;
        if (!read(v)) throw Ends{};  // VTK reports it and stops
        if (position == size)
          fail(at, what + ": cell " + std::to_string(c) + " of " + std::to_string(cells) + " lies beyond the list's " + std::to_string(size) +
                       " values (" + layout + ")");
        next(v);
        for (int k = 0; k < v; ++k) {
          int id = 0;
          read(id);  // VTK does not look whether the ids were read
          next(id);
        }
      }
    }
    return cells;
  }

  // ---- the readers' geometry loops (ReadMeshSimple), up to POINT_DATA / CELL_DATA
  void geometry(Reader reader) {
    bool dims_read = false;
    std::string word;
    for (std::size_t at = next_word_at(); read_string(word); at = next_word_at()) {
      const bool points_reader = reader == Reader::PolyData || reader == Reader::StructuredGrid;
      const bool extent_reader = reader == Reader::StructuredPoints || reader == Reader::StructuredGrid || reader == Reader::RectilinearGrid;
      if (starts(word, "field")) {
        field(at, word);
      } else if (extent_reader && starts(word, "extent") && !dims_read) {
        int e = 0;
        for (int i = 0; i < 6; ++i)
          if (!read(e)) return;
        dims_read = true;
      } else if (extent_reader && starts(word, "dimensions")) {
        int d = 0;
        for (int i = 0; i < 3; ++i)
          if (!read(d)) return;
        dims_read = true;
      } else if (reader == Reader::StructuredPoints && (starts(word, "aspect_ratio") || starts(word, "spacing") || starts(word, "origin"))) {
        double v = 0;
        for (int i = 0; i < 3; ++i)
          if (!read(v)) return;
      } else if (reader == Reader::StructuredGrid && major_ < 4 && starts(word, "blanking")) {
        return;  // not modelled
      } else if (points_reader && starts(word, "points")) {
        long long n = 0;
        std::string type;
        if (!read(n)) return;
        if (read_string(type)) array(type, n, 3, at, "POINTS");  // ReadPointCoordinates; the loop carries on when it fails
      } else if (reader == Reader::RectilinearGrid &&
                 (starts(word, "x_coordinate") || starts(word, "y_coordinate") || starts(word, "z_coordinate"))) {
        long long n = 0;
        std::string type;
        if (!read(n)) return;
        if (read_string(type)) array(type, static_cast<int>(n), 1, at, lower(word).substr(0, 12));  // ReadCoordinates takes an int
      } else if (reader == Reader::PolyData &&
                 (starts(word, "vertices") || starts(word, "lines") || starts(word, "polygons") || starts(word, "triangle_strips"))) {
        if (major_ >= 5) return;  // OFFSETS and CONNECTIVITY arrays (vtkDataReader::ReadCells): not modelled
        legacy_cells(at, upper(word), false);
      } else {
        return;  // CELL_DATA or POINT_DATA (the loop ends), or a word VTK reports as unrecognized
      }
    }
  }

  // vtkUnstructuredGridReader::ReadMeshSimple's loop. Once it holds cells (CELLS) or cell types
  // (allocated as soon as CELL_TYPES gives their count), every error return leaks them, and so
  // does a second CELLS or CELL_TYPES section: each of these is an error here (the leaks fail the
  // fuzz target's leak check).
  void unstructured_grid() {
    bool cells_held = false, types_held = false;
    long long cells = 0, points = 0;  // ncells (the last CELLS or CELL_TYPES count) and numPts, as VTK keeps them
    std::string word;
    for (std::size_t at = next_word_at(); read_string(word); at = next_word_at()) {
      // VTK stops with an error here: with cells or types held, they leak
      auto stops = [&](const std::string& what) {
        if (cells_held || types_held)
          fail(at, what + " (VTK 9.1's unstructured-grid reader then stops and leaks the cells it read)");
        throw Ends{};
      };
      if (starts(word, "field")) {
        field(at, word);
      } else if (starts(word, "points")) {
        std::string type;
        if (!read(points)) stops("POINTS: expected the number of points");
        if (!read_string(type)) stops("POINTS " + std::to_string(points) + ": expected the points' type");
        const std::string problem = array(type, points, 3, at, "POINTS");
        if (!problem.empty()) stops("POINTS " + std::to_string(points) + ": " + problem);
      } else if (starts(word, "cells")) {
        if (cells_held) stops("a second CELLS section, expected one");
        if (major_ >= 5) {
          cells_held = version5_cells(at, stops);
        } else {
          try {
            cells = legacy_cells(at, "CELLS", true);
          } catch (const Ends&) {
            stops("CELLS: the cell list cannot be read");
          }
          cells_held = true;
        }
      } else if (starts(word, "cell_types")) {
        if (types_held) stops("a second CELL_TYPES section, expected one");
        if (!read(cells) || cells < 0) stops("CELL_TYPES: expected the number of cells");  // a negative count: new int[] throws
        claim(at, "CELL_TYPES", std::uint64_t(cells));
        types_held = true;
        bool complete = true;
        if (binary_) {
          skip_rest_of_line();
          complete = skip_binary(std::uint64_t(cells) * 4);
        } else {
          int type = 0;
          for (long long i = 0; i < cells && complete; ++i) complete = read(type);
        }
        if (!complete) stops("CELL_TYPES " + std::to_string(cells) + ": the cell types are not all there");
      } else if (starts(word, "cell_data") || starts(word, "point_data")) {
        const bool cell = starts(word, "cell_data");
        long long n = 0;
        if (!read(n)) stops(upper(word) + ": expected a count");
        if (n != (cell ? cells : points))
          stops(upper(word) + " " + std::to_string(n) + ": expected " + std::to_string(cell ? cells : points) + (cell ? " cells" : " points") +
                ", the count of " + (cell ? "CELLS / CELL_TYPES" : "POINTS"));
        return;  // VTK leaves the loop and reads the attribute data
      } else {
        stops("'" + printable(word) + "': an unrecognized keyword, expected POINTS, CELLS, CELL_TYPES, FIELD, CELL_DATA or POINT_DATA");
      }
    }
  }

  // vtkDataReader::ReadCells (version 5): "CELLS offsets connectivity", then OFFSETS type and its
  // array, CONNECTIVITY type and its array. True when VTK holds the cells afterwards.
  template <typename Stops>
  bool version5_cells(std::size_t at, Stops& stops) {
    long long offsets = 0, connectivity = 0;
    if (!(read(offsets) && read(connectivity))) stops("CELLS: expected the sizes of the offsets and connectivity arrays");
    if (offsets < 1) return true;  // an empty cell array
    std::string word, offsets_type, connectivity_type;
    if (!(read_string(word) && lower(word) == "offsets" && read_string(offsets_type))) stops("CELLS: expected 'OFFSETS type'");
    if (const std::string problem = array(offsets_type, offsets, 1, at, "OFFSETS"); !problem.empty()) stops("OFFSETS: " + problem);
    if (!(read_string(word) && lower(word) == "connectivity" && read_string(connectivity_type))) stops("CELLS: expected 'CONNECTIVITY type'");
    if (const std::string problem = array(connectivity_type, connectivity, 1, at, "CONNECTIVITY"); !problem.empty())
      stops("CONNECTIVITY: " + problem);
    // vtkCellArray::SetData takes two arrays of one 32- or 64-bit integer type; what it makes of others is not modelled
    if (lower(offsets_type) != "vtktypeint64" || lower(connectivity_type) != "vtktypeint64") throw Ends{};
    return true;
  }

  // A word for a message: control and non-ASCII bytes as '?', at most 40 characters.
  static std::string printable(std::string s) {
    for (auto& c : s)
      if (c < 32 || c > 126) c = '?';
    return s.size() > 40 ? s.substr(0, 40) + "..." : s;
  }
  static std::string upper(std::string s) {
    for (auto& c : s) c = char(std::toupper(static_cast<unsigned char>(c)));
    return s;
  }

  // vtkStructuredGridReader::ReadMetaDataSimple: every word of the file, up to the dimensions;
  // a word starting with "field" is a FIELD section.
  void structured_grid_information() {
    bool dims_read = false;
    std::string word;
    for (std::size_t at = next_word_at(); read_string(word); at = next_word_at()) {
      if (starts(word, "field")) field(at, word);
      const int numbers = starts(word, "dimensions") ? 3 : starts(word, "extent") ? 6 : 0;
      if (numbers > 0 && !dims_read) {
        int v = 0;
        for (int i = 0; i < numbers; ++i)
          if (!read(v)) return;
        dims_read = true;
      }
    }
  }

  const fs::path& path_;
  const std::string& text_;
  std::istringstream is_;
  const std::uint64_t max_values_;
  const std::string why_;
  bool binary_ = false;
  int major_ = 0, minor_ = 0;
};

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

// VTK XML: the compressed block headers (VTK's file format, "Compressed data": [number of blocks,
// block size, last block's size, each block's compressed size], words of header_type (UInt32 unless
// header_type="UInt64") in byte_order, before the array's blocks; base64 for inline binary data and
// for appended data not encoded "raw"). VTK 9.1's vtkXMLDataParser uses them unchecked
// (ReadCompressionHeader, ReadCompressedData): block size 0 divides by zero, a last block larger
// than the block size reads a block past the list, no blocks with a last block reads through a
// null list, and the counts and sizes are allocated before they are read. Checked here for every
// array of a file with a compressor: the header and the blocks must lie within the file.
struct XmlTag {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::size_t end = 0;  // just after '>'
};

// The character data of XML attribute values: the five named entities and character references
// (enough for the numbers and names read here); nullopt for anything else expat would refuse.
std::optional<std::string> xml_unescape(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') {
      out += (s[i] == '\t' || s[i] == '\n' || s[i] == '\r') ? ' ' : s[i];  // attribute value normalization
      continue;
    }
    const std::size_t semi = s.find(';', i);
    if (semi == std::string::npos) return std::nullopt;
    const std::string entity = s.substr(i + 1, semi - i - 1);
    static const std::map<std::string, char> named = {{"lt", '<'}, {"gt", '>'}, {"amp", '&'}, {"quot", '"'}, {"apos", '\''}};
    if (auto it = named.find(entity); it != named.end()) out += it->second;
    else if (entity.size() > 1 && entity[0] == '#') {
      const bool hex = entity[1] == 'x';
      const std::string digits = entity.substr(hex ? 2 : 1);
      if (digits.empty() || digits.size() > 6 || digits.find_first_not_of(hex ? "0123456789abcdefABCDEF" : "0123456789") != std::string::npos)
        return std::nullopt;
      const long code = std::stol(digits, nullptr, hex ? 16 : 10);
      if (code <= 0 || code > 127) return std::nullopt;  // beyond ASCII: not a digit or a name VTK compares
      out += char(code);
    } else {
      return std::nullopt;
    }
    i = semi;
  }
  return out;
}

// The start tags of `text` up to and including <AppendedData> (VTK stops parsing there), skipping
// comments, processing instructions, CDATA, declarations and end tags; nullopt where the XML is
// not well formed the way the scan needs (expat then fails, and VTK reports it).
std::optional<std::vector<XmlTag>> xml_start_tags(const std::string& text) {
  std::vector<XmlTag> tags;
  auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  std::size_t p = 0;
  while ((p = text.find('<', p)) != std::string::npos) {
    auto skip_to = [&](const char* close) {
      const std::size_t q = text.find(close, p);
      return q == std::string::npos ? q : q + std::strlen(close);
    };
    if (text.compare(p, 4, "<!--") == 0) p = skip_to("-->");
    else if (text.compare(p, 2, "<?") == 0) p = skip_to("?>");
    else if (text.compare(p, 9, "<![CDATA[") == 0) p = skip_to("]]>");
    else if (text.compare(p, 2, "<!") == 0 || text.compare(p, 2, "</") == 0) p = skip_to(">");
    else {
      XmlTag tag;
      std::size_t q = p + 1;
      while (q < text.size() && !is_space(text[q]) && text[q] != '/' && text[q] != '>') tag.name += text[q++];
      while (true) {
        while (q < text.size() && is_space(text[q])) ++q;
        if (q >= text.size()) return std::nullopt;
        if (text[q] == '>' || (text[q] == '/' && q + 1 < text.size() && text[q + 1] == '>')) {
          tag.end = q + (text[q] == '>' ? 1 : 2);
          break;
        }
        std::string name;
        while (q < text.size() && !is_space(text[q]) && text[q] != '=' && text[q] != '>') name += text[q++];
        while (q < text.size() && is_space(text[q])) ++q;
        if (q >= text.size() || text[q] != '=') return std::nullopt;
        ++q;
        while (q < text.size() && is_space(text[q])) ++q;
        if (q >= text.size() || (text[q] != '"' && text[q] != '\'')) return std::nullopt;
        const std::size_t close = text.find(text[q], q + 1);
        if (close == std::string::npos) return std::nullopt;
        auto value = xml_unescape(text.substr(q + 1, close - q - 1));
        if (!value) return std::nullopt;
        tag.attributes[name] = *value;
        q = close + 1;
      }
      p = tag.end;
      tags.push_back(std::move(tag));
      if (tags.back().name == "AppendedData") break;
      continue;
    }
    if (p == std::string::npos) break;
  }
  return tags;
}

// Base64 (RFC 4648, as vtkBase64Utilities decodes it): up to `bytes` bytes decoded from `text` at
// `at`, stopping at the first character that is no part of a quad.
std::string base64_prefix(const std::string& text, std::size_t at, std::size_t bytes) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    return c == '+' ? 62 : c == '/' ? 63 : -1;
  };
  std::string out;
  for (std::size_t p = at; out.size() < bytes && p + 4 <= text.size(); p += 4) {
    const int a = value(text[p]), b = value(text[p + 1]), c = value(text[p + 2]), d = value(text[p + 3]);
    if (a < 0 || b < 0) break;
    out += char(a << 2 | b >> 4);
    if (c < 0) break;  // '=' padding
    out += char((b & 15) << 4 | c >> 2);
    if (d < 0) break;
    out += char((c & 3) << 6 | d);
  }
  if (out.size() > bytes) out.resize(bytes);
  return out;
}

// A <Points> element's array must have 3 components: VTK 9.1's structured readers copy a
// piece's points into the whole extent assuming 3 (vtkXMLStructuredDataReader::ReadSubExtent
// read past the array of a 1-component one; fuzz/corpus/vtk_xml/reg-points-one-component).
void check_xml_points(const fs::path& path, const std::string& text) {
  const auto tags = xml_start_tags(text);
  if (!tags) return;  // VTK reports it
  for (std::size_t i = 0; i + 1 < tags->size(); ++i) {
    if ((*tags)[i].name != "Points" || (*tags)[i + 1].name != "DataArray") continue;
    const auto& a = (*tags)[i + 1].attributes;
    const auto it = a.find("NumberOfComponents");
    if (it == a.end() || it->second != "3")
      fail_input(path.string() + ": Points DataArray NumberOfComponents",
                 "expected \"3\" (x, y, z), got " + (it == a.end() ? std::string("none (1)") : "\"" + it->second + "\""));
  }
}

void check_xml_compressed_blocks(const fs::path& path, const std::string& text) {
  const auto tags = xml_start_tags(text);
  if (!tags || tags->empty() || tags->front().name != "VTKFile") return;  // VTK reports it
  const auto& root = tags->front().attributes;
  auto attribute = [](const XmlTag& tag, const char* name) -> const std::string* {
    auto it = tag.attributes.find(name);
    return it == tag.attributes.end() ? nullptr : &it->second;
  };
  const std::string* compressor = attribute(tags->front(), "compressor");
  if (!compressor || (*compressor != "vtkZLibDataCompressor" && *compressor != "vtkLZ4DataCompressor" && *compressor != "vtkLZMADataCompressor"))
    return;  // uncompressed: ReadUncompressedData checks its one size
  bool big_endian = false;
  std::size_t word = 4;
  if (auto it = root.find("byte_order"); it != root.end()) {
    if (it->second != "BigEndian" && it->second != "LittleEndian") return;  // VTK reports it
    big_endian = it->second == "BigEndian";
  }
  if (auto it = root.find("header_type"); it != root.end()) {
    if (it->second != "UInt32" && it->second != "UInt64") return;  // VTK reports it
    word = it->second == "UInt64" ? 8 : 4;
  }
  // where the appended data start (vtkXMLDataParser::FindAppendedDataPosition): after '>',
  // white space and the '_'
  std::size_t appended = 0;  // no AppendedData element: VTK reads from the start of the file
  bool appended_raw = false;
  if (tags->back().name == "AppendedData") {
    const std::string* encoding = attribute(tags->back(), "encoding");
    appended_raw = encoding && *encoding == "raw";
    appended = tags->back().end;
    while (appended < text.size() && std::strchr(" \t\n\r", text[appended])) ++appended;
    if (appended < text.size() && text[appended] == '_') ++appended;
  }
  const std::uint64_t max_block = saturating_mul(std::uint64_t(text.size()) * 8, 1100) + 4096;  // as check_xml_counts
  for (const XmlTag& tag : *tags) {
    if (tag.name != "DataArray" && tag.name != "Array") continue;
    // vtkXMLReader's ReadArrayValues: an "offset" attribute means appended data (whatever the
    // format says; an offset that does not parse is 0), else format="binary" inline base64
    const std::string* format = attribute(tag, "format");
    const std::string* offset_text = attribute(tag, "offset");
    std::size_t at = 0, end = text.size();
    bool raw = false;
    if (offset_text) {
      long long offset = 0;
      if (!(std::istringstream(*offset_text) >> offset)) offset = 0;
      if (offset < 0 || std::uint64_t(offset) > text.size() - appended) continue;  // VTK's read fails and reports it
      at = appended + std::size_t(offset);
      raw = appended_raw;
    } else if (format && *format == "binary") {  // inline base64 after the start tag's white space, up to the next tag
      at = tag.end;
      while (at < text.size() && std::strchr(" \t\n\r", text[at])) ++at;
      end = std::min(text.size(), text.find('<', at));
    } else {
      continue;
    }
    const std::string name = attribute(tag, "Name") ? *attribute(tag, "Name") : std::string();
    const std::string where = "DataArray '" + name + "' (" + (offset_text ? "appended" : "inline binary") + " data at byte " + std::to_string(at) + ")";
    // the bytes of the stream from `at`: raw, or decoded from base64
    auto stream_bytes = [&](std::size_t bytes) { return raw ? text.substr(at, std::min(bytes, end - at)) : base64_prefix(text, at, bytes); };
    auto header_word = [&](const std::string& h, std::size_t i) {
      std::uint64_t v = 0;
      for (std::size_t b = 0; b < word; ++b) v |= std::uint64_t(static_cast<unsigned char>(h[i * word + (big_endian ? word - 1 - b : b)])) << (8 * b);
      return v;
    };
    const std::string head = stream_bytes(3 * word);
    if (head.size() < 3 * word) continue;  // "Error reading beginning of compression header": VTK reports it
    const std::uint64_t blocks = header_word(head, 0), block_size = header_word(head, 1), last_size = header_word(head, 2);
    const std::string sizes = std::to_string(blocks) + " blocks of " + std::to_string(block_size) + " bytes, the last of " + std::to_string(last_size);
    // the bytes the stream holds from `at`: raw bytes, or 3 per 4 base64 characters
    const std::uint64_t capacity = raw ? end - at : (end - at) / 4 * 3;
    if (blocks == 0 ? last_size != 0 : block_size == 0)
      fail_input(path.string(), where + ": compression header claims " + sizes + " (expected a block size > 0, or no blocks and a last block of 0)");
    if (last_size > block_size)
      fail_input(path.string(), where + ": compression header claims " + sizes + " (expected the last block no larger than the block size)");
    if (block_size > max_block || block_size > physical_memory_bytes())
      fail_input(path.string(), where + ": compression header claims " + sizes + ", more than a file of " + std::to_string(text.size()) +
                                    " bytes holds, even compressed");
    const std::uint64_t header_bytes = saturating_mul(saturating_add(blocks, 3), word);
    if (header_bytes > capacity)
      fail_input(path.string(), where + ": compression header claims " + std::to_string(blocks) + " blocks, whose " + std::to_string(header_bytes) +
                                    "-byte header is longer than the " + std::to_string(capacity) + " bytes left in the file");
    const std::string header = stream_bytes(std::size_t(header_bytes));
    if (header.size() < header_bytes) continue;  // "Error reading compression header": VTK reports it
    std::uint64_t compressed = 0;
    for (std::uint64_t i = 0; i < blocks; ++i) compressed = saturating_add(compressed, header_word(header, 3 + std::size_t(i)));
    // the blocks follow the header (base64: the header is a chunk of its own, padded to a quad)
    const std::uint64_t header_stream = raw ? header_bytes : (header_bytes + 2) / 3 * 3;
    const std::uint64_t left = capacity > header_stream ? capacity - header_stream : 0;
    if (compressed > left)
      fail_input(path.string(), where + ": compression header claims " + std::to_string(blocks) + " blocks of " + std::to_string(compressed) +
                                    " compressed bytes in all, more than the " + std::to_string(left) + " bytes left in the file after the header");
  }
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
  if (compressed.data_file.empty()) {
    update_reader(reader.Get(), path, "reading MetaImage");
    return image_to_data(reader->GetOutput(), kind, path);
  }
  // Compressed: VTK reads the header only (vtkMetaImageReader::ExecuteInformation) and fcv
  // decompresses the data into an image of the header's extent, spacing, origin and type.
  {
    VtkErrors errors(reader);
    reader->UpdateInformation();
    errors.check(path, "reading MetaImage");
  }
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetExtent(reader->GetDataExtent());
  image->SetSpacing(reader->GetDataSpacing());
  image->SetOrigin(reader->GetDataOrigin());
  image->AllocateScalars(reader->GetDataScalarType(), reader->GetNumberOfScalarComponents());
  decompress_meta_data(compressed, volume_array(image, path), path);
  return image_to_data(image, kind, path);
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
  {
    const std::string text = read_text_file(path);
    LegacyReplay(path, text).run();
  }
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
  const std::string text = read_text_file(path);
  check_xml_compressed_blocks(path, text);
  check_xml_points(path, text);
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
  // netCDF allocates what a classic header's counts say before reading them: walked first
  // (netcdf_header.h; a netCDF-4/HDF5 file is left to HDF5)
  check_netcdf_classic_header(path, read_text_file(path));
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
