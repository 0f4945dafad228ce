// Levels of detail driven by the degree of interest (thesis §7, TECHNIQUES.md §6 "F+C"): each
// sensor group has an LOD tree of instruments, most detailed first; its DOI comes from
//  - a magic lens around the cursor: 1 - d / radius for an anchor at distance d < radius (linear
//    falloff), 0 beyond;
//  - a fixed focus region of the screen: 1 for an anchor inside it;
//  - alarms (implicit DOI): 1 while any of the group's sensors is outside its admissible range;
//  - otherwise the policy's base DOI;
// the largest of those. The level shown is the most detailed one whose min_doi <= DOI.
#pragma once
#include "reference/processvis/process_model.h"

#include <Eigen/Core>

namespace fcv::processvis {

double lens_doi(const LodPolicy& policy, const Eigen::Vector2d& anchor);
double focus_doi(const LodPolicy& policy, const Eigen::Vector2d& anchor);
// The group's DOI for an anchor projected at `anchor` and whether it is alarming.
double group_doi(const LodPolicy& policy, const Eigen::Vector2d& anchor, bool alarming);

// Whether any of the group's sensors is outside its admissible range at time t.
bool group_alarming(const ProcessDescription& d, const ProcessStream& stream, const SensorGroup& g, double t);

// Index into g.levels of the level shown at `doi`: the first (most detailed) with min_doi <= doi,
// the last when none.
int choose_level(const SensorGroup& g, double doi);

// The default DOI thresholds of an LOD tree of `levels` levels: level i (0 = most detailed) is
// shown from DOI (levels - 1 - i) / levels upwards (4 levels: 0.75, 0.5, 0.25, 0).
double default_min_doi(int level, int levels);

// A level's screen area, px^2.
inline double level_area(const LodLevel& level) { return level.width * level.height; }

}  // namespace fcv::processvis
