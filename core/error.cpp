#include "core/error.h"

namespace fcv {

void fail_input(const std::string& where, const std::string& what) { throw InputError(where + ": " + what); }

}  // namespace fcv
