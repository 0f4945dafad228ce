// Variant "blocked" of technique "parcoords" (brush mode): the DOI column by core/brush.h
// brush_doi, the tree evaluated node by node over blocks of 4096 rows in parallel (the
// reference evaluates it row by row, recursively). The same per-value functions, so the column
// equals the reference's bit for bit.
#include "core/registry.h"
#include "reference/parcoords/parcoords_scene.h"

#include <memory>

namespace fcv::parcoords {

namespace {

class ParcoordsBlockedBrush : public Variant {
 public:
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    threads_ = settings.threads;
    s_ = load_parcoords_scene(scene, threads_);
  }
  RenderOutput render() override {
    RenderOutput out;
    out.rows = brush_doi(s_.brushes, *s_.table, s_.view, threads_);
    out.counters["rows"] = double(out.rows.size());
    out.counters["brush_nodes"] = double(s_.brushes.nodes.size());
    return out;
  }
  std::size_t model_bytes() const override { return s_.table ? s_.table->bytes() : 0; }

 private:
  int threads_ = 0;
  ParcoordsScene s_;
};

}  // namespace

FCV_REGISTER_VARIANT_FOR_MODES(parcoords_blocked_brush, "parcoords", "blocked",
                               "DOI column evaluated node by node over blocks of 4096 rows, in parallel", false,
                               std::vector<std::string>{"brush"}, [] { return std::make_unique<ParcoordsBlockedBrush>(); });

}  // namespace fcv::parcoords
