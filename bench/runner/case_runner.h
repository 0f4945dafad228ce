// Measures one case: every variant is prepared, renders one warm-up frame (whose output is
// compared against the reference's), then the variants take timed frames in turn (round
// robin, so machine noise hits them alike) until `repeat` rounds or the case's time budget.
// A variant that throws becomes a failed record; the others go on.
#pragma once
#include "bench/runner/record.h"
#include "bench/runner/suite.h"
#include "core/image.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace fcv {

struct CaseRunSettings {
  int threads = 0;                  // RenderSettings::threads
  int repeat = 5;                   // timed rounds; 0 = report the warm-up frame as the only run
  double max_seconds = 10;          // stop starting rounds after this long (at least one round)
  std::filesystem::path images_dir; // when set: <dir>/<case>/<variant>.png
};

struct CaseResult {
  std::vector<nlohmann::json> records;  // one per variant, the reference first
  std::map<std::string, RenderOutput> outputs;  // the warm-up frame of each variant that did not fail
};

CaseResult run_case(const Case& c, const CaseRunSettings& settings);

// A case or variant name made safe as a file name ("a/b c" -> "a_b_c").
std::string file_name_for(const std::string& name);

}  // namespace fcv
