// The compact-layout shear-warp variants of the twolevel technique (core/registry.h):
// `shearwarp-compact` and `shearwarp-compact-ert` (early ray termination at the threshold of
// `shearwarp-ert`). prepare() binds the scene, builds the voxel lists once (voxel_lists.h) and
// re-lays them out compactly (compact_lists.h), keeping only the compact lists; render()
// projects one frame (compact_shear_warp.h). The images are those of `shearwarp` and
// `shearwarp-ert` bit for bit; only the memory and the time differ. `shearwarp-compact-q-ert`
// rounds the classification to kQuantizedClassificationBits bits per channel (compact_lists.h),
// where its classifications do not fit the palette as they are, within quantized_image_bound of
// `shearwarp-ert` (measured: max channel difference 5.7e-3 on marschner-lobb-dvr-256cube-512).
#include "accelerated/twolevel/compact_shear_warp.h"
#include "accelerated/twolevel/shearwarp_variant.h"

#include <memory>
#include <optional>

namespace fcv::shearwarp {

namespace {

class CompactShearWarpVariant : public Variant {
 public:
  CompactShearWarpVariant(ShearWarpOptions options, int classification_bits)
      : options_(options), classification_bits_(classification_bits) {}

  void prepare(const Scene& scene, const RenderSettings& settings) override {
    TwoLevelScene parsed = parse_twolevel_scene(scene, LocalMode::Dvr);
    const int gradient_bits = scene_gradient_bits(scene);  // checked before any data is loaded
    SceneData data = load_scene_data(scene);
    threads_ = settings.threads;
    bound_ = std::make_unique<BoundScene>(
        bind_scene(std::move(parsed), data.volume, std::move(data.labels), scene.file.string(), threads_));
    {
      const VoxelLists lists(*bound_, threads_, gradient_bits);
      compact_ = std::make_unique<CompactLists>(*bound_, lists, threads_, classification_bits_);
    }  // the 32-byte lists are freed here
    renderer_ = std::make_unique<CompactShearWarpRenderer>(*bound_, *compact_, options_);
    camera_.emplace(scene.camera, data.volume->grid.bounding_radius(), scene.width, scene.height);
    factorize(*camera_, data.volume->grid);  // fails here (untimed) for a view shear-warp cannot factor
  }

  RenderOutput render() override {
    RenderOutput out;
    out.image = renderer_->render(*camera_, threads_, &out.counters);
    return out;
  }

  std::size_t model_bytes() const override { return compact_ ? compact_->bytes() : 0; }

 private:
  ShearWarpOptions options_;
  int classification_bits_ = 0;
  std::unique_ptr<BoundScene> bound_;
  std::unique_ptr<CompactLists> compact_;
  std::unique_ptr<CompactShearWarpRenderer> renderer_;
  std::optional<Camera> camera_;
  int threads_ = 0;
};

std::unique_ptr<Variant> make_compact(double termination, int classification_bits = 0) {
  ShearWarpOptions o;
  o.termination_opacity = termination;
  return std::make_unique<CompactShearWarpVariant>(o, classification_bits);
}

}  // namespace

FCV_REGISTER_VARIANT(twolevel_shearwarp_compact, "twolevel", "shearwarp-compact",
                     "shearwarp over compact voxel lists (spans, structure of arrays, palette-coded classification); "
                     "the same image as shearwarp",
                     false, [] { return make_compact(2.0); });
FCV_REGISTER_VARIANT(twolevel_shearwarp_compact_ert, "twolevel", "shearwarp-compact-ert",
                     "shearwarp-compact with early ray termination at base-plane opacity 0.99 (as shearwarp-ert)", false,
                     [] { return make_compact(kTerminationOpacity); });
FCV_REGISTER_VARIANT(twolevel_shearwarp_compact_q_ert, "twolevel", "shearwarp-compact-q-ert",
                     "shearwarp-compact-ert with the classification rounded to 12 bits per channel (palette-coded "
                     "for float data too)",
                     false, [] { return make_compact(kTerminationOpacity, kQuantizedClassificationBits); });

}  // namespace fcv::shearwarp
