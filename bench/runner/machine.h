// The machine description of a result file: CPU model (/proc/cpuinfo), threads used and
// available, OS, compiler, fcv version and the git commit of fcv_root() when it is a checkout.
#pragma once
#include <nlohmann/json.hpp>

namespace fcv {

// `threads` is the --threads value (0 = all cores).
nlohmann::json machine_description(int threads);

}  // namespace fcv
