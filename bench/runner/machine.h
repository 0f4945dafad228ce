// The machine description of a result file: CPU model name, vendor, family, model and stepping
// (/proc/cpuinfo: "cpu", "cpu_vendor", "cpu_family", "cpu_model", "cpu_stepping"), the widest
// vector ISA this process can use ("vector_isa": "avx512" | "avx2" (with FMA) | "scalar"; the
// names of FCV_ISA), physical "cores", threads used and available, FCV_ISA when set ("fcv_isa"),
// OS, compiler, fcv version and the git commit of fcv_root() when it is a checkout.
#pragma once
#include <nlohmann/json.hpp>

namespace fcv {

// `threads` is the --threads value (0 = all cores).
nlohmann::json machine_description(int threads);

// The widest vector ISA of this CPU and OS: "avx512", "avx2" or "scalar".
std::string vector_isa();

}  // namespace fcv
