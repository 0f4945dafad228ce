// The reference of flowfc mode "isosurface" (reference_modes.h; thesis §4.4.1): every voxel
// centre located exactly (resample.h ReferenceLocator, built in prepare, untimed), the arrays the
// iso and stack mappings read looked up through the cell (the DOI by the row-wise brush
// reference), then the iso voxels of every surface (mappings.h: the high-side layer of each level
// set) mixed per voxel. Output: the grid with its cell per voxel and two arrays, "iso_alpha" (the
// mixed opacity, 0 where no surface) and "iso_surface" (the lowest surface index present, -1
// none; the index into iso_surfaces()). `fcv render --out x.vti` writes it.
#include "reference/flowfc/flowfc_scene.h"
#include "reference/flowfc/mappings.h"
#include "reference/flowfc/reference_modes.h"
#include "reference/flowfc/resample.h"

#include <memory>

namespace fcv::flowfc {

namespace isosurface_detail {

class IsosurfaceReference : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    threads_ = settings.threads;
    flow_ = load_flow_scene(scene);
    mappings_ = parse_mappings(scene.fields(), flow_);
    geometry_ = grid_over(*flow_.mesh, flow_.longest_side, flow_.file);
    locator_ = std::make_unique<ReferenceLocator>(*flow_.mesh, flow_.file + ": dataset");
  }
  RenderOutput render() override {
    RenderOutput out;
    out.grid = geometry_;
    locate_voxels_reference(*locator_, out.grid, threads_);
    isosurface_mode_arrays(flow_, mappings_, true, out.grid, threads_, out.counters);
    return out;
  }
  std::size_t model_bytes() const override { return locator_ ? locator_->bytes() : 0; }

 private:
  int threads_ = 0;
  FlowScene flow_;
  std::vector<MappingSpec> mappings_;
  VoxelGrid geometry_;
  std::unique_ptr<ReferenceLocator> locator_;
};

}  // namespace isosurface_detail

FCV_FLOWFC_REFERENCE_MODE(isosurface, "isosurface", [] { return std::make_unique<isosurface_detail::IsosurfaceReference>(); });

}  // namespace fcv::flowfc
