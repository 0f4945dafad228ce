#include "accelerated/twolevel/shearwarp_variant.h"

#include "core/error.h"
#include "datasets/registry.h"

#include <string>

namespace fcv::shearwarp {

SceneData load_scene_data(const Scene& scene) {
  const std::shared_ptr<const Dataset> data = load_dataset_cached(scene.dataset);
  const Volume* volume = data->volume();
  if (!volume)
    fail_input(scene.file.string() + ": dataset",
               "expected a scalar volume, got a " + std::string(data->kind()) + " (" + scene.dataset.display() + ")");
  SceneData out;
  out.volume = std::shared_ptr<const Volume>(data, volume);
  out.labels = scene_labels(scene, *volume);
  return out;
}

int scene_gradient_bits(const Scene& scene) {
  const JsonFields f = scene.fields();
  if (!f.has("shearwarp")) return kDefaultGradientBits;
  const JsonFields s = f.child("shearwarp");
  s.warn_unknown({"gradient_bits"});
  const long bits = s.integer("gradient_bits", kDefaultGradientBits, kMinGradientBits, kMaxGradientBits);
  if (!valid_gradient_bits(int(bits)))
    s.fail("gradient_bits", "expected an even number of bits in [8, 16], got " + std::to_string(bits));
  return int(bits);
}

void ShearWarpVariant::prepare(const Scene& scene, const RenderSettings& settings) {
  TwoLevelScene parsed = parse_twolevel_scene(scene, default_mode_);
  const int gradient_bits = scene_gradient_bits(scene);  // checked before any data is loaded
  SceneData data = load_scene_data(scene);
  threads_ = settings.threads;
  bound_ = std::make_unique<BoundScene>(
      bind_scene(std::move(parsed), data.volume, std::move(data.labels), scene.file.string(), threads_));
  lists_ = std::make_unique<VoxelLists>(*bound_, threads_, gradient_bits);
  renderer_ = std::make_unique<ShearWarpRenderer>(*bound_, *lists_, options_);
  camera_.emplace(scene.camera, data.volume->grid.bounding_radius(), scene.width, scene.height);
  factorize(*camera_, data.volume->grid);  // fails here (untimed) for a view shear-warp cannot factor
}

RenderOutput ShearWarpVariant::render() {
  RenderOutput out;
  out.image = renderer_->render(*camera_, threads_, &out.counters);
  return out;
}

namespace {
std::unique_ptr<Variant> make(LocalMode mode, double termination) {
  ShearWarpOptions o;
  o.termination_opacity = termination;
  return std::make_unique<ShearWarpVariant>(mode, o);
}
}  // namespace

FCV_REGISTER_VARIANT(twolevel_shearwarp, "twolevel", "shearwarp",
                     "shear-warp over per-object voxel lists, local + global base-plane buffers (thesis 2.4)", false,
                     [] { return make(LocalMode::Dvr, 2.0); });
FCV_REGISTER_VARIANT(twolevel_shearwarp_ert, "twolevel", "shearwarp-ert",
                     "shearwarp with early ray termination at base-plane opacity 0.99", false,
                     [] { return make(LocalMode::Dvr, kTerminationOpacity); });

}  // namespace fcv::shearwarp
