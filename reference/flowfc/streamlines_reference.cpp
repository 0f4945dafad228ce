// The flowfc reference of modes "streamlines" and "trace" (streamlines.h; thesis §4.4.3): the
// grid resampled by exact point location of every voxel centre with the DOI looked up through
// the cell (untimed, in prepare), then the lines by adaptive RK45 to the scene's tight tolerance
// with exact point location of every velocity sample (timed). On the procedural flow the
// counters analytic_mean_distance and analytic_max_distance compare the lines with the analytic
// paths through their seeds.
#include "core/registry.h"
#include "reference/flowfc/flowfc_scene.h"
#include "reference/flowfc/reference_modes.h"
#include "reference/flowfc/resample.h"
#include "reference/flowfc/streamlines.h"

#include <chrono>
#include <memory>

namespace fcv::flowfc {

namespace sl_reference_detail {

class StreamlinesReference : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    threads_ = settings.threads;
    scene_ = load_flow_scene(scene);
    settings_ = parse_streamline_settings(scene, scene_);
    evenly_spaced_ = scene_.mode == "streamlines";
    grid_ = grid_over(*scene_.mesh, scene_.longest_side, scene_.file);
    locator_ = std::make_unique<ReferenceLocator>(*scene_.mesh, scene_.file + ": dataset");
    locate_voxels_reference(*locator_, grid_, threads_);
    lookup_arrays({}, scene_.mesh->cell_count(), doi_per_cell_reference(scene_), grid_, threads_, scene_.file);
  }

  RenderOutput render() override {
    const auto t0 = std::chrono::steady_clock::now();
    StreamlineResult r = compute_streamlines(scene_, grid_, settings_, VelocityLookup::Exact, evenly_spaced_, threads_, locator_.get());
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return streamline_output(std::move(r), scene_, grid_, settings_, evenly_spaced_, ms);
  }

  std::size_t model_bytes() const override { return (locator_ ? locator_->bytes() : 0) + grid_.bytes(); }

 private:
  int threads_ = 0;
  FlowScene scene_;
  StreamlineSettings settings_;
  bool evenly_spaced_ = true;
  VoxelGrid grid_;
  std::unique_ptr<ReferenceLocator> locator_;
};

}  // namespace sl_reference_detail

FCV_FLOWFC_REFERENCE_MODE(streamlines, "streamlines", [] { return std::make_unique<sl_reference_detail::StreamlinesReference>(); });
FCV_FLOWFC_REFERENCE_MODE(trace, "trace", [] { return std::make_unique<sl_reference_detail::StreamlinesReference>(); });

}  // namespace fcv::flowfc
