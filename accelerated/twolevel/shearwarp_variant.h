// The shear-warp variants of the twolevel and contour techniques (core/registry.h): prepare()
// binds the scene to its data and builds the voxel lists once; render() projects one frame.
#pragma once
#include "accelerated/twolevel/shear_warp.h"
#include "core/registry.h"

#include <memory>
#include <optional>

namespace fcv::shearwarp {

// A scene's volume and labels, loaded as the reference loads them (InputError naming the
// scene when its data set is no scalar volume).
struct SceneData {
  std::shared_ptr<const Volume> volume;
  LabelVolume labels;
};
SceneData load_scene_data(const Scene& scene);

// The scene's gradient code size, `"shearwarp": {"gradient_bits": b}` (gradient_code.h; 12 when
// absent). The reference ray caster ignores it (it shades with unquantized gradients).
// InputError naming the file and field for anything but an even integer in [8, 16].
int scene_gradient_bits(const Scene& scene);

class ShearWarpVariant : public Variant {
 public:
  // `default_mode`: the local mode of objects that name none (dvr for twolevel, contour for contour).
  ShearWarpVariant(LocalMode default_mode, ShearWarpOptions options) : default_mode_(default_mode), options_(options) {}

  void prepare(const Scene& scene, const RenderSettings& settings) override;
  RenderOutput render() override;
  std::size_t model_bytes() const override { return lists_ ? lists_->bytes() : 0; }

  const BoundScene& bound() const { return *bound_; }
  const VoxelLists& lists() const { return *lists_; }
  const Camera& camera() const { return *camera_; }

 private:
  LocalMode default_mode_;
  ShearWarpOptions options_;
  std::unique_ptr<BoundScene> bound_;
  std::unique_ptr<VoxelLists> lists_;
  std::unique_ptr<ShearWarpRenderer> renderer_;
  std::optional<Camera> camera_;
  int threads_ = 0;
};

// Early ray termination threshold of the `shearwarp-ert` variants (Lacroute & Levoy use 0.95).
constexpr double kTerminationOpacity = 0.99;

}  // namespace fcv::shearwarp
