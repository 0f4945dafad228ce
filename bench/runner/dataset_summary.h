// A data set's size for result records and report tables ("size" column): kind, dimensions
// and bytes in memory, loaded through the process-wide cache the variants share.
#pragma once
#include "core/scene.h"

#include <nlohmann/json.hpp>

namespace fcv {

// {"kind": "volume", "dims": [x, y, z], "bytes": n} (meshes: "points", "cells"; tables:
// "rows", "columns"); null when the data set cannot be loaded (the variants will say why).
nlohmann::json dataset_summary(const DatasetRef& ref);

}  // namespace fcv
