// Variant "table-shearwarp" of technique "flowfc" (modes isosurface and render; thesis §4.3-4.5,
// TECHNIQUES.md §3, issue 18's interaction loop): the redirection table (redirection_table.h,
// span rasterizer) built once in prepare (untimed), then per frame
//   doi_ms          the DOI per cell of every brush the mappings read, by the blocked brush
//                   evaluator (core/brush.h brush_doi);
//   lookup_ms       the attributes and DOIs looked up per voxel through the table (resample.h);
//   streamlines_ms  evenly spaced DOI streamlines with the Table velocity lookup (streamlines.h);
//   raster_ms       their rasterization with the thesis' 4x4x4 sub-voxels (line_raster.h);
//   classify_ms     the composition into voxel objects (mapping_compose.h);
//   frame_ms        shear-warp's voxel lists built (voxel_lists_ms) and one frame projected
//                   (project_ms; accelerated/twolevel/voxel_objects_shear_warp.h);
//   loop_ms         all of it: "change a brush -> new DOI -> new streamlines -> new frame".
// The isosurface mode runs the first two stages and the iso voxels (classify_ms) and returns the
// grid as the reference does. Counters also give the voxel and line counts.
#include "accelerated/flowfc/redirection_table.h"
#include "accelerated/twolevel/voxel_objects_shear_warp.h"
#include "reference/flowfc/flowfc_scene.h"
#include "reference/flowfc/line_raster.h"
#include "reference/flowfc/mapping_compose.h"
#include "reference/flowfc/mappings.h"
#include "reference/flowfc/resample.h"
#include "reference/flowfc/streamlines.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>

namespace fcv::flowfc {

namespace table_shearwarp_detail {

using clock = std::chrono::steady_clock;
double ms_since(clock::time_point t0) { return std::chrono::duration<double, std::milli>(clock::now() - t0).count(); }

class TableShearWarp : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    threads_ = settings.threads;
    flow_ = load_flow_scene(scene);
    mappings_ = parse_mappings(scene.fields(), flow_);
    isosurface_ = flow_.mode == "isosurface";
    render_ = parse_render_settings(scene.fields());
    arrays_ = mapping_arrays(mappings_);
    if (!isosurface_)
      for (const MappingSpec& m : mappings_)
        if (m.type == MappingType::Streamlines) {
          streamlines_ = parse_streamline_settings(scene, flow_);
          arrays_.push_back("doi");
        }
    geometry_ = grid_over(*flow_.mesh, flow_.longest_side, flow_.file);
    const RedirectionTable table(decompose_for_table(*flow_.mesh, flow_.file, threads_), geometry_, threads_, TetRaster::Span);
    geometry_.cell = table.cells;
    camera_.emplace(scene.camera, renderer_grid(geometry_).bounding_radius(), scene.width, scene.height);
  }

  RenderOutput render() override {
    RenderOutput out;
    auto& c = out.counters;
    const auto loop0 = clock::now();
    VoxelGrid grid;
    grid.dims = geometry_.dims;
    grid.origin = geometry_.origin;
    grid.spacing = geometry_.spacing;
    grid.cell = geometry_.cell;
    // DOI per cell of every brush read, then every array looked up.
    auto t0 = clock::now();
    std::vector<std::pair<std::string, std::vector<double>>> dois;
    for (const std::string& name : arrays_)
      if ((name == "doi" || name.rfind("doi:", 0) == 0) &&
          std::none_of(dois.begin(), dois.end(), [&](const auto& d) { return d.first == name; }))
        dois.emplace_back(name, brush_doi_per_cell(flow_, name == "doi" ? "" : name.substr(4), false, threads_));
    c["doi_ms"] = ms_since(t0);
    t0 = clock::now();
    const std::size_t cells = flow_.mesh->cell_count();
    for (const auto& [name, doi] : dois) {
      lookup_arrays({}, cells, doi, grid, threads_, flow_.file);
      grid.arrays.back().name = name;
    }
    lookup_mapping_arrays(flow_, arrays_, false, grid, threads_);  // the attributes (the DOIs are there)
    c["lookup_ms"] = ms_since(t0);
    if (isosurface_) {
      t0 = clock::now();
      isosurface_mode_arrays(flow_, mappings_, false, grid, threads_, c);
      c["classify_ms"] = ms_since(t0);
      c["loop_ms"] = ms_since(loop0);
      out.grid = std::move(grid);
      out.code_path = "cpu";
      return out;
    }
    LineVoxels lines;
    if (streamlines_) {
      t0 = clock::now();
      const StreamlineResult r = compute_streamlines(flow_, grid, *streamlines_, VelocityLookup::Table, true, threads_);
      c["streamlines_ms"] = ms_since(t0);
      t0 = clock::now();
      lines = rasterize_lines(r.lines, grid, streamlines_->width, CoverageRule::Subvoxels4, threads_);
      c["raster_ms"] = ms_since(t0);
      c["lines"] = double(r.lines.size());
      c["line_points"] = r.counters.count("points") ? r.counters.at("points") : 0.0;
      c["raster_voxels"] = double(lines.size());
    }
    t0 = clock::now();
    ComposeCounters cc;
    VoxelObjects objects = compose_voxel_objects(grid, mappings_, &lines, camera_->view_dir(), threads_, &cc, render_.material);
    objects.global = render_.global;
    c["classify_ms"] = ms_since(t0);
    t0 = clock::now();
    const shearwarp::VoxelObjectsShearWarp renderer(objects, threads_);
    renderer.build_lists_for(*camera_, threads_);  // the list of this view's principal axis only
    c["voxel_lists_ms"] = ms_since(t0);
    const auto t1 = clock::now();
    out.image = renderer.render(*camera_, threads_);
    c["project_ms"] = ms_since(t1);
    c["frame_ms"] = ms_since(t0);
    c["loop_ms"] = ms_since(loop0);
    cc.add_to(c);
    c["voxels"] = double(grid.voxels());
    c["stored_voxels"] = double(renderer.stored());
    out.code_path = "cpu";
    return out;
  }

  std::size_t model_bytes() const override { return geometry_.cell.size() * sizeof(std::int32_t); }

 private:
  int threads_ = 0;
  bool isosurface_ = false;
  FlowScene flow_;
  std::vector<MappingSpec> mappings_;
  std::vector<std::string> arrays_;
  RenderModeSettings render_;
  std::optional<StreamlineSettings> streamlines_;
  VoxelGrid geometry_;  // the table: dims, origin, spacing and the cell per voxel
  std::optional<Camera> camera_;
};

}  // namespace table_shearwarp_detail

FCV_REGISTER_VARIANT_FOR_MODES(flowfc_table_shearwarp, "flowfc", "table-shearwarp",
                               "the interaction loop: redirection table built once, DOI by the blocked brush, lookups through the "
                               "table, streamlines with the table lookup, 4x4x4 sub-voxel rasterization, voxel objects by "
                               "shear-warp",
                               false, (std::vector<std::string>{"isosurface", "render"}),
                               [] { return std::make_unique<table_shearwarp_detail::TableShearWarp>(); });

}  // namespace fcv::flowfc
