// DOI from the lens, the focus region and alarms, and the LOD level it selects (lod.h).
#include "reference/processvis/lod.h"

#include <algorithm>

namespace fcv::processvis {

double lens_doi(const LodPolicy& p, const Eigen::Vector2d& anchor) {
  if (!p.lens || !(p.lens_radius > 0)) return 0;
  const double d = (anchor - Eigen::Vector2d(p.lens_x, p.lens_y)).norm();
  return std::max(0.0, 1.0 - d / p.lens_radius);
}

double focus_doi(const LodPolicy& p, const Eigen::Vector2d& a) {
  if (!p.focus) return 0;
  const auto& r = p.focus_rect;
  return a.x() >= r[0] && a.x() <= r[2] && a.y() >= r[1] && a.y() <= r[3] ? 1.0 : 0.0;
}

double group_doi(const LodPolicy& p, const Eigen::Vector2d& anchor, bool alarming) {
  const double alarm = p.alarms && alarming ? 1.0 : 0.0;
  return std::max({p.base_doi, lens_doi(p, anchor), focus_doi(p, anchor), alarm});
}

bool group_alarming(const ProcessDescription& d, const ProcessStream& stream, const SensorGroup& g, double t) {
  for (int s : g.sensors)
    if (!d.sensors[std::size_t(s)].in_range(stream.value(s, t))) return true;
  return false;
}

int choose_level(const SensorGroup& g, double doi) {
  for (std::size_t i = 0; i < g.levels.size(); ++i)
    if (g.levels[i].min_doi <= doi) return int(i);
  return int(g.levels.size()) - 1;
}

double default_min_doi(int level, int levels) { return levels > 0 ? double(levels - 1 - level) / double(levels) : 0.0; }

}  // namespace fcv::processvis
