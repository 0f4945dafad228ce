#include "bench/runner/dataset_summary.h"

#include "datasets/registry.h"

namespace fcv {

nlohmann::json dataset_summary(const DatasetRef& ref) {
  std::shared_ptr<const Dataset> d;
  try {
    d = load_dataset_cached(ref);
  } catch (const std::exception&) {
    return nullptr;
  }
  auto dims = [](const Grid& g) { return nlohmann::json{g.dims[0], g.dims[1], g.dims[2]}; };
  if (const auto* v = d->volume()) return {{"kind", "volume"}, {"dims", dims(v->grid)}, {"bytes", v->bytes()}};
  if (const auto* l = d->label_volume())
    return {{"kind", "labels"}, {"dims", dims(l->grid)}, {"bytes", l->labels.size() * sizeof(std::uint16_t)}};
  if (const auto* m = d->mesh()) {
    nlohmann::json s = {{"kind", d->kind()}, {"points", m->points.size()}, {"cells", m->cell_count()}, {"bytes", m->bytes()}};
    if (m->is_structured()) s["dims"] = {m->structured_dims[0], m->structured_dims[1], m->structured_dims[2]};
    return s;
  }
  if (const auto* p = d->picture())
    return {{"kind", "image"}, {"dims", {p->image.width, p->image.height}}, {"bytes", p->image.bytes()}};
  const auto* t = d->table();
  return {{"kind", "table"}, {"rows", t->rows()}, {"columns", t->columns.size()}, {"bytes", t->bytes()}};
}

}  // namespace fcv
