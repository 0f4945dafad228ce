// The reference of flowfc mode "render" (reference_modes.h; thesis §4.4-4.5): every mapping of
// the scene as objects of a two-level scene (mapping_compose.h), drawn by fcv's reference ray
// caster (reference/twolevel/voxel_objects.h). Untimed in prepare: the exact locator (resample.h
// ReferenceLocator), the scene's mappings, streamline and render settings, and the camera. The
// timed frame: every voxel centre located exactly, the arrays the mappings read looked up (DOI by
// the row-wise brush reference), the evenly spaced DOI streamlines by exact point location and
// adaptive RK45 (streamlines.h, when a "streamlines" mapping asks for them) rasterized with the
// exact coverage (line_raster.h), the composition, and the ray caster. Output: the image;
// counters: the composition's voxel counts, lines, samples.
#include "reference/flowfc/flowfc_scene.h"
#include "reference/flowfc/line_raster.h"
#include "reference/flowfc/mapping_compose.h"
#include "reference/flowfc/mappings.h"
#include "reference/flowfc/reference_modes.h"
#include "reference/flowfc/resample.h"
#include "reference/flowfc/streamlines.h"

#include <memory>
#include <optional>

namespace fcv::flowfc {

namespace render_mode_detail {

class RenderReference : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    threads_ = settings.threads;
    flow_ = load_flow_scene(scene);
    mappings_ = parse_mappings(scene.fields(), flow_);
    render_ = parse_render_settings(scene.fields());
    arrays_ = mapping_arrays(mappings_);
    for (const MappingSpec& m : mappings_)
      if (m.type == MappingType::Streamlines) {
        streamlines_ = parse_streamline_settings(scene, flow_);
        arrays_.push_back("doi");  // the seeds' DOI (streamlines.h)
      }
    geometry_ = grid_over(*flow_.mesh, flow_.longest_side, flow_.file);
    locator_ = std::make_unique<ReferenceLocator>(*flow_.mesh, flow_.file + ": dataset");
    camera_.emplace(scene.camera, renderer_grid(geometry_).bounding_radius(), scene.width, scene.height);
  }

  RenderOutput render() override {
    RenderOutput out;
    VoxelGrid grid = geometry_;
    locate_voxels_reference(*locator_, grid, threads_);
    lookup_mapping_arrays(flow_, arrays_, true, grid, threads_);
    LineVoxels lines;
    if (streamlines_) {
      const StreamlineResult r = compute_streamlines(flow_, grid, *streamlines_, VelocityLookup::Exact, true, threads_, locator_.get());
      lines = rasterize_lines(r.lines, grid, streamlines_->width, CoverageRule::Exact, threads_);
      out.counters["lines"] = double(r.lines.size());
      out.counters["line_points"] = r.counters.count("points") ? r.counters.at("points") : 0.0;
    }
    ComposeCounters cc;
    VoxelObjects objects = compose_voxel_objects(grid, mappings_, &lines, camera_->view_dir(), threads_, &cc, render_.material);
    objects.global = render_.global;
    std::size_t samples = 0;
    out.image = render_voxel_objects_reference(objects, *camera_, threads_, &samples);
    cc.add_to(out.counters);
    out.counters["voxels"] = double(grid.voxels());
    out.counters["samples"] = double(samples);
    return out;
  }

  std::size_t model_bytes() const override { return locator_ ? locator_->bytes() : 0; }

 private:
  int threads_ = 0;
  FlowScene flow_;
  std::vector<MappingSpec> mappings_;
  std::vector<std::string> arrays_;
  RenderModeSettings render_;
  std::optional<StreamlineSettings> streamlines_;
  VoxelGrid geometry_;
  std::unique_ptr<ReferenceLocator> locator_;
  std::optional<Camera> camera_;
};

}  // namespace render_mode_detail

FCV_FLOWFC_REFERENCE_MODE(render, "render", [] { return std::make_unique<render_mode_detail::RenderReference>(); });

}  // namespace fcv::flowfc
