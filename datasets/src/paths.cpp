#include "core/files.h"
#include "datasets/registry.h"

namespace fcv {

std::filesystem::path datasets_dir() { return fcv_root() / "datasets"; }

}  // namespace fcv
