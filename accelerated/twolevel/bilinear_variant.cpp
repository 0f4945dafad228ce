// The bilinear-resampling shear-warp variants (bilinear_shear_warp.h) of the twolevel and
// contour techniques: `shearwarp-bilinear` (every stored voxel projected, as `shearwarp`) and,
// for twolevel, `shearwarp-bilinear-ert` (early ray termination at the threshold of
// `shearwarp-ert`). prepare() binds the scene and builds the lists as ShearWarpVariant does.
#include "accelerated/twolevel/bilinear_shear_warp.h"
#include "accelerated/twolevel/shearwarp_variant.h"

#include <memory>
#include <optional>

namespace fcv::shearwarp {

namespace {

class BilinearShearWarpVariant : public Variant {
 public:
  BilinearShearWarpVariant(LocalMode default_mode, double termination_opacity)
      : default_mode_(default_mode), termination_opacity_(termination_opacity) {}

  void prepare(const Scene& scene, const RenderSettings& settings) override {
    TwoLevelScene parsed = parse_twolevel_scene(scene, default_mode_);
    const int gradient_bits = scene_gradient_bits(scene);  // checked before any data is loaded
    SceneData data = load_scene_data(scene);
    threads_ = settings.threads;
    camera_.emplace(scene.camera, data.volume->grid.bounding_radius(), scene.width, scene.height);
    factorize(*camera_, data.volume->grid);  // fails here (untimed) for a view shear-warp cannot factor
    bound_ = std::make_unique<BoundScene>(
        bind_scene(std::move(parsed), data.volume, std::move(data.labels), scene.file.string(), threads_));
    ShearWarpOptions options;
    options.termination_opacity = termination_opacity_;
    renderer_ = std::make_unique<BilinearShearWarpRenderer>(*bound_, threads_, gradient_bits, options);
  }
  RenderOutput render() override {
    RenderOutput out;
    out.image = renderer_->render(*camera_, threads_, &out.counters);
    return out;
  }
  std::size_t model_bytes() const override { return renderer_ ? renderer_->bytes() : 0; }

 private:
  LocalMode default_mode_;
  double termination_opacity_;
  std::unique_ptr<BoundScene> bound_;
  std::unique_ptr<BilinearShearWarpRenderer> renderer_;
  std::optional<Camera> camera_;
  int threads_ = 0;
};

constexpr double kNoTermination = 2.0;  // above 1: every stored voxel is projected (ShearWarpOptions)

}  // namespace

FCV_REGISTER_VARIANT(twolevel_shearwarp_bilinear, "twolevel", "shearwarp-bilinear",
                     "shearwarp with Lacroute & Levoy's bilinear slice resampling instead of nearest base-plane pixels",
                     false, [] { return std::make_unique<BilinearShearWarpVariant>(LocalMode::Dvr, kNoTermination); });
FCV_REGISTER_VARIANT(twolevel_shearwarp_bilinear_ert, "twolevel", "shearwarp-bilinear-ert",
                     "shearwarp-bilinear with early ray termination at base-plane opacity 0.99", false,
                     [] { return std::make_unique<BilinearShearWarpVariant>(LocalMode::Dvr, kTerminationOpacity); });
FCV_REGISTER_VARIANT(contour_shearwarp_bilinear, "contour", "shearwarp-bilinear",
                     "contour shearwarp with Lacroute & Levoy's bilinear slice resampling", false,
                     [] { return std::make_unique<BilinearShearWarpVariant>(LocalMode::Contour, kNoTermination); });

}  // namespace fcv::shearwarp
