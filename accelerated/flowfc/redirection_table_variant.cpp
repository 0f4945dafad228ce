// Variants "redirection-table" and "span-table" of technique "flowfc" (resample mode; thesis
// §4.3, TECHNIQUES.md §3): the mesh's cells decomposed into tetrahedra carrying their cell IDs,
// each tetrahedron rasterized into the grid, the smallest cell ID kept per voxel; attributes and
// DOI by lookup (redirection_table.h). They differ in the rasterization only:
//   redirection-table  every voxel centre of a tetrahedron's bounding box tested with the
//                      reference's containment rule (TetRaster::PerVoxel);
//   span-table         per voxel row crossing a tetrahedron, the row's interval inside it from
//                      the four barycentric coordinates (affine along the row), interior voxels
//                      filled without a test and only the interval's ends tested
//                      (TetRaster::Span): the same table.
// The timed frame is the table's build (the issue measures it) and the lookups; each phase is
// timed apart in the counters.
#include "accelerated/flowfc/redirection_table.h"
#include "reference/flowfc/resample.h"

#include <chrono>
#include <memory>

namespace fcv::flowfc {

namespace rt_variant_detail {

double milliseconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Bytes a lookup of `arrays` moves: the cell ID of every voxel read (4 B) and every component
// written (a float, 4 B), and for every voxel inside, its cell's value gathered (a double, 8 B).
// Arrays [first, last) of the grid.
double lookup_bytes(const VoxelGrid& grid, std::size_t first, std::size_t last, std::size_t inside) {
  double bytes = double(grid.voxels()) * sizeof(std::int32_t);
  for (std::size_t a = first; a < last; ++a)
    bytes += double(grid.arrays[a].components) * (double(grid.voxels()) * sizeof(float) + double(inside) * sizeof(double));
  return bytes;
}

// Gigabytes per second of `bytes` moved in `ms` milliseconds.
double gigabytes_per_second(double bytes, double ms) { return ms > 0 ? bytes / (ms * 1e6) : 0.0; }

}  // namespace rt_variant_detail

RenderOutput resample_through_table(const FlowScene& scene, const VoxelGrid& geometry, int threads, TetRaster method) {
  using namespace rt_variant_detail;
  using clock = std::chrono::steady_clock;
  RenderOutput out;
  auto t0 = clock::now();
  const std::vector<CellTet> tets = decompose_for_table(*scene.mesh, scene.file, threads);
  const double decompose_ms = milliseconds_since(t0);
  t0 = clock::now();
  RedirectionTable table(tets, geometry, threads, method);
  const double raster_ms = milliseconds_since(t0);
  out.grid.dims = geometry.dims;
  out.grid.origin = geometry.origin;
  out.grid.spacing = geometry.spacing;
  out.grid.cell = std::move(table.cells);
  std::size_t inside = 0;
  for (std::int32_t c : out.grid.cell) inside += c != kOutsideCell;
  // The attributes, then the DOI on its own (timed apart: the DOI-by-lookup bandwidth).
  t0 = clock::now();
  lookup_arrays(scene.lookup_cells, scene.mesh->cell_count(), {}, out.grid, threads, scene.file);
  const double lookup_ms = milliseconds_since(t0);
  const std::size_t attribute_arrays = out.grid.arrays.size();
  const std::vector<double> doi = doi_per_cell_blocked(scene, threads);
  t0 = clock::now();
  lookup_arrays({}, scene.mesh->cell_count(), doi, out.grid, threads, scene.file);
  const double doi_lookup_ms = milliseconds_since(t0);

  const double voxels = double(out.grid.voxels()), build_ms = decompose_ms + raster_ms;
  auto& c = out.counters;
  c["voxels"] = voxels;
  c["voxels_inside"] = double(inside);
  c["cells"] = double(scene.mesh->cell_count());
  c["tets"] = double(table.counters.tets);
  c["voxel_tests"] = double(table.counters.voxel_tests);
  c["voxels_untested"] = double(table.counters.voxels_untested);
  if (method == TetRaster::Span) {
    c["rows_clipped"] = double(table.counters.rows);
    c["fallback_tets"] = double(table.counters.fallback_tets);
  }
  c["table_bytes"] = voxels * sizeof(std::int32_t);
  c["locator_bytes"] = c["table_bytes"];  // the peers' column: what locates the voxels
  c["bytes_per_voxel"] = double(sizeof(std::int32_t));
  c["decompose_ms"] = decompose_ms;
  c["raster_ms"] = raster_ms;
  c["build_ms"] = build_ms;
  c["build_voxels_per_s"] = build_ms > 0 ? voxels / (build_ms * 1e-3) : 0.0;
  c["lookup_ms"] = lookup_ms;
  c["lookup_gb_per_s"] = gigabytes_per_second(lookup_bytes(out.grid, 0, attribute_arrays, inside), lookup_ms);
  c["doi_lookup_ms"] = doi_lookup_ms;
  c["doi_lookup_gb_per_s"] = gigabytes_per_second(lookup_bytes(out.grid, attribute_arrays, out.grid.arrays.size(), inside), doi_lookup_ms);
  out.code_path = "cpu";
  return out;
}

namespace {

class FlowTableVariant : public Variant {
 public:
  explicit FlowTableVariant(TetRaster method) : method_(method) {}
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    threads_ = settings.threads;
    scene_ = load_flow_scene(scene);
    geometry_ = grid_over(*scene_.mesh, scene_.longest_side, scene_.file);
  }
  RenderOutput render() override { return resample_through_table(scene_, geometry_, threads_, method_); }
  std::size_t model_bytes() const override { return geometry_.voxels() * sizeof(std::int32_t); }

 private:
  TetRaster method_;
  int threads_ = 0;
  FlowScene scene_;
  VoxelGrid geometry_;
};

}  // namespace

FCV_REGISTER_VARIANT_FOR_MODES(flowfc_redirection_table, "flowfc", "redirection-table",
                               "redirection table: cells split into tetrahedra carrying their cell ID, each rasterized into the "
                               "grid (every voxel centre of its box tested), smallest ID per voxel; attributes by lookup",
                               false, std::vector<std::string>{"resample"},
                               [] { return std::make_unique<FlowTableVariant>(TetRaster::PerVoxel); });
FCV_REGISTER_VARIANT_FOR_MODES(flowfc_span_table, "flowfc", "span-table",
                               "redirection table rasterized by spans: per voxel row the exact interval inside each "
                               "tetrahedron from its barycentric coordinates, only the interval's ends tested",
                               false, std::vector<std::string>{"resample"},
                               [] { return std::make_unique<FlowTableVariant>(TetRaster::Span); });

}  // namespace fcv::flowfc
