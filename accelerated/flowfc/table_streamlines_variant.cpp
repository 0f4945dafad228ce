// Variant "table-streamlines" of technique flowfc, modes "streamlines" and "trace" (thesis
// §4.4.3, streamlines.h): in prepare (untimed) the redirection table (the span rasterizer,
// redirection_table.h), the DOI looked up through it, and the cells of every point (what the
// walk crosses faces with); in the frame, the lines with every velocity sample located through
// the table (the line's previous cell, then the voxel's cell, then a walk across tetrahedra, then
// the neighbour voxels' cells) and RK45 at the cheaper tolerance max(tolerance, kTableTolerance).
// The same counters as the reference.
#include "accelerated/flowfc/redirection_table.h"
#include "core/registry.h"
#include "reference/flowfc/flowfc_scene.h"
#include "reference/flowfc/resample.h"
#include "reference/flowfc/streamlines.h"

#include <chrono>
#include <memory>

namespace fcv::flowfc {

namespace table_sl_detail {

class TableStreamlines : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    threads_ = settings.threads;
    scene_ = load_flow_scene(scene);
    settings_ = parse_streamline_settings(scene, scene_);
    evenly_spaced_ = scene_.mode == "streamlines";
    grid_ = grid_over(*scene_.mesh, scene_.longest_side, scene_.file);
    RedirectionTable table(*scene_.mesh, grid_, threads_, scene_.file, TetRaster::Span);
    grid_.cell = std::move(table.cells);
    lookup_arrays({}, scene_.mesh->cell_count(), doi_per_cell_blocked(scene_, threads_), grid_, threads_, scene_.file);
    links_ = point_cells(*scene_.mesh);
  }

  RenderOutput render() override {
    const auto t0 = std::chrono::steady_clock::now();
    StreamlineResult r = compute_streamlines(scene_, grid_, settings_, VelocityLookup::Table, evenly_spaced_, threads_, nullptr, &links_);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return streamline_output(std::move(r), scene_, grid_, settings_, evenly_spaced_, ms);
  }

  std::size_t model_bytes() const override {
    return grid_.bytes() + links_.start.size() * sizeof(std::int64_t) + links_.cells.size() * sizeof(std::int32_t);
  }

 private:
  int threads_ = 0;
  FlowScene scene_;
  StreamlineSettings settings_;
  bool evenly_spaced_ = true;
  VoxelGrid grid_;
  PointCells links_;  // the walk's cells per point
};

}  // namespace table_sl_detail

FCV_REGISTER_VARIANT_FOR_MODES(flowfc_table_streamlines, "flowfc", "table-streamlines",
                               "streamlines with the velocity located through the redirection table (voxel's cell first, "
                               "neighbours next) and RK45 at a looser tolerance",
                               false, (std::vector<std::string>{"streamlines", "trace"}),
                               [] { return std::make_unique<table_sl_detail::TableStreamlines>(); });

}  // namespace fcv::flowfc
