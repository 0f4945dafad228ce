// The contour technique's shear-warp variants (thesis §3.3): `shearwarp` is the two-level
// shear-warp of accelerated/twolevel with objects in contour mode (per-slice lists that store
// only voxels with g > 0, projected front to back: MIP, depth-cued MIP, LMIP, blending, level
// lines); `shearwarp-mip-ordered` is the MIP ordering of mip_ordering.h.
#include "accelerated/contour/mip_ordering.h"
#include "accelerated/twolevel/shearwarp_variant.h"

namespace fcv::shearwarp {

namespace {

class MipOrderedVariant : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    TwoLevelScene parsed = parse_twolevel_scene(scene, LocalMode::Contour);
    const int gradient_bits = scene_gradient_bits(scene);
    SceneData data = load_scene_data(scene);
    threads_ = settings.threads;
    bound_ = std::make_unique<BoundScene>(
        bind_scene(std::move(parsed), data.volume, std::move(data.labels), scene.file.string(), threads_));
    lists_ = std::make_unique<MipOrderedLists>(*bound_, scene.file.string(), threads_, gradient_bits);
    renderer_ = std::make_unique<MipOrderedRenderer>(*bound_, *lists_);
    camera_.emplace(scene.camera, data.volume->grid.bounding_radius(), scene.width, scene.height);
    factorize(*camera_, data.volume->grid);
  }
  RenderOutput render() override {
    RenderOutput out;
    out.image = renderer_->render(*camera_, threads_, &out.counters);
    return out;
  }
  std::size_t model_bytes() const override { return lists_ ? lists_->bytes() : 0; }

 private:
  std::unique_ptr<BoundScene> bound_;
  std::unique_ptr<MipOrderedLists> lists_;
  std::unique_ptr<MipOrderedRenderer> renderer_;
  std::optional<Camera> camera_;
  int threads_ = 0;
};

}  // namespace

FCV_REGISTER_VARIANT(contour_shearwarp, "contour", "shearwarp",
                     "shear-warp over per-slice lists of voxels with g > 0, front to back (thesis 3.3)", false,
                     [] { return std::make_unique<ShearWarpVariant>(LocalMode::Contour, ShearWarpOptions{}); });
FCV_REGISTER_VARIANT(contour_shearwarp_mip_ordered, "contour", "shearwarp-mip-ordered",
                     "shear-warp of contour MIP, voxels grouped by gradient direction and sorted by magnitude, "
                     "group skipping and early stop (thesis 3.3)",
                     false, [] { return std::make_unique<MipOrderedVariant>(); });

}  // namespace fcv::shearwarp
