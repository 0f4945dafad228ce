#include "core/dataset.h"

namespace fcv {

const char* Dataset::kind() const {
  if (volume()) return "volume";
  if (label_volume()) return "labels";
  if (const Mesh* m = mesh()) return m->is_structured() ? "curvilinear" : "mesh";
  if (picture()) return "image";
  return "table";
}

}  // namespace fcv
