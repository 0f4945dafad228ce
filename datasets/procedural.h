// Procedural data sets with known answers (registered by name in datasets/registry.h):
//   phantom-spheres   labelled spheres/ellipsoids of constant density (exact chords, surfaces)
//   gaussian-blob     a Gaussian bump (known maximum)
//   ramp              a linear ramp (exact gradients)
//   marschner-lobb    the Marschner-Lobb test signal (1994)
//   basins / basins-labels   basin-of-attraction volume of a 3D discrete dynamical system (thesis §2.4.2)
// Parameters come as "name:key=value,key=value"; unknown keys or bad values are InputErrors.
#pragma once
#include "core/dataset.h"
#include "datasets/registry.h"

#include <map>
#include <string>
#include <vector>

namespace fcv {

using ProceduralParams = std::map<std::string, std::string>;

// Registry entries of every procedural data set (with their default parameters).
std::vector<DatasetEntry> procedural_entries();
bool is_procedural(const std::string& name);
// Generates `name` with `params` (defaults for missing keys); `where` names the source in errors.
Dataset make_procedural(const std::string& name, const ProceduralParams& params, const std::string& where);

}  // namespace fcv
