// Variant "blocked-brush" of technique "flowfc" (brush mode; TECHNIQUES.md §3 "DOI"): the DOI per
// cell by core/brush.h brush_doi, the brush tree evaluated node by node over blocks of rows in
// parallel (doi_per_cell_blocked), the same per-value functions as the row-wise reference, so
// the column equals it bit for bit; written on the mesh's cells (rows_mesh: `--out x.vtu`).
#include "core/registry.h"
#include "reference/flowfc/flowfc_scene.h"

#include <memory>

namespace fcv::flowfc {

namespace {

class FlowBlockedBrushVariant : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    threads_ = settings.threads;
    scene_ = load_flow_scene(scene);
  }
  RenderOutput render() override {
    RenderOutput out;
    out.rows = doi_per_cell_blocked(scene_, threads_);
    out.rows_mesh = scene_.mesh;
    out.counters["cells"] = double(out.rows.size());
    out.counters["brushes"] = scene_.brushes ? double(scene_.brushes->nodes.size()) : 0.0;
    return out;
  }
  std::size_t model_bytes() const override { return scene_.cells ? scene_.cells->bytes() : 0; }

 private:
  int threads_ = 0;
  FlowScene scene_;
};

}  // namespace

FCV_REGISTER_VARIANT_FOR_MODES(flowfc_blocked_brush, "flowfc", "blocked-brush",
                               "DOI per cell by the block brush evaluator (core/brush.h brush_doi), node by node over blocks "
                               "of rows in parallel",
                               false, std::vector<std::string>{"brush"}, [] { return std::make_unique<FlowBlockedBrushVariant>(); });

}  // namespace fcv::flowfc
