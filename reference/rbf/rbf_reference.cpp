// Variant "reference" of technique "rbf": every fragment is the full sum of all RBFs in double
// precision (rbf_model.h), isosurface normals from the analytic full-sum gradient. The exact
// image and field the octree and OpenCL variants are measured against.
#include "core/parallel.h"
#include "core/registry.h"
#include "reference/rbf/rbf_model.h"
#include "reference/rbf/rbf_scene.h"
#include "reference/rbf/render_frame.h"

#include <memory>

namespace fcv::rbf {

namespace {

class RbfReference : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    threads_ = settings.threads;
    scene_ = load_rbf_scene(scene, threads_);
  }

  RenderOutput render() override {
    const RenderFrame& frame = *scene_.frame;
    const Model& model = *scene_.model;
    RenderOutput out;
    out.field.resize(frame.fragment_count());
    parallel_for(0, std::size_t(frame.height()), threads_, [&](std::size_t row) {
      const int y = int(row);
      for (int x = 0; x < frame.width(); ++x) {
        const RenderFrame::Span& s = frame.span(x, y);
        double* f = out.field.data() + frame.field_offset(x, y);
        for (int k = s.begin; k < s.end; ++k) f[k - s.begin] = model.evaluate(frame.fragment(x, y, k));
      }
    });
    std::size_t hits = 0;
    out.image = compose_image(frame, scene_.rbf, out.field, [&](int, int, const Eigen::Vector3d& x) { return model.gradient(x); },
                              threads_, &hits);
    out.counters["fragments"] = double(frame.fragment_count());
    out.counters["gaussians_evaluated"] = double(frame.fragment_count() + hits) * double(model.size());
    out.counters["rbfs"] = double(model.size());
    return out;
  }

  std::size_t model_bytes() const override { return scene_.model ? scene_.model->bytes() : 0; }

 private:
  int threads_ = 0;
  LoadedRbfScene scene_;
};

}  // namespace

FCV_REGISTER_VARIANT_FOR_MODES(rbf_reference, "rbf", "reference",
                     "full RBF sum in double at every slice, plane or isosurface fragment; analytic gradient", false,
                     kRbfRenderModes, [] { return std::make_unique<RbfReference>(); });

}  // namespace fcv::rbf
