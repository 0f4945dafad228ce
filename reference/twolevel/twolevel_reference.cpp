#include "reference/twolevel/twolevel_reference.h"

#include "core/error.h"
#include "datasets/registry.h"
#include "reference/twolevel/ray_caster.h"

#include <optional>

namespace fcv {

namespace {

class TwoLevelReference : public Variant {
 public:
  explicit TwoLevelReference(LocalMode default_mode) : default_mode_(default_mode) {}

  void prepare(const Scene& scene, const RenderSettings& settings) override {
    TwoLevelScene parsed = parse_twolevel_scene(scene, default_mode_);
    data_ = load_dataset_cached(scene.dataset);
    const Volume* volume = data_->volume();
    if (!volume)
      fail_input(scene.file.string() + ": dataset",
                 "expected a scalar volume, got a " + std::string(data_->kind()) + " (" + scene.dataset.display() + ")");
    LabelVolume labels = scene_labels(scene, *volume);
    caster_ = std::make_unique<TwoLevelRayCaster>(std::move(parsed), std::shared_ptr<const Volume>(data_, volume),
                                                  std::move(labels), scene.file.string(), settings.threads);
    camera_.emplace(scene.camera, volume->grid.bounding_radius(), scene.width, scene.height);
    threads_ = settings.threads;
  }

  RenderOutput render() override {
    RenderOutput out;
    std::size_t samples = 0;
    out.image = caster_->render(*camera_, threads_, &samples);
    out.counters["rays"] = double(camera_->width()) * camera_->height();
    out.counters["samples"] = double(samples);
    return out;
  }

  std::size_t model_bytes() const override { return caster_ ? caster_->model_bytes() : 0; }

 private:
  LocalMode default_mode_;
  std::shared_ptr<const Dataset> data_;
  std::unique_ptr<TwoLevelRayCaster> caster_;
  std::optional<Camera> camera_;
  int threads_ = 0;
};

}  // namespace

std::unique_ptr<Variant> make_twolevel_reference(LocalMode default_mode) {
  return std::make_unique<TwoLevelReference>(default_mode);
}

FCV_REGISTER_VARIANT(twolevel_reference, "twolevel", "reference",
                     "ray caster: trilinear, fixed fine step, exact segments, every local and global mode", false,
                     [] { return make_twolevel_reference(LocalMode::Dvr); });

}  // namespace fcv
