// Suites and cases (bench/README.md "Suite files"). A case is a scene, the variants to run on
// it and an error budget; a suite is a JSON file of cases. A case with a "sweep" expands into
// one case per value of a scene field ("camera.azimuth" from 0 to 90 step 1 -> 91 cases).
#pragma once
#include "core/scene.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace fcv {

// Where a case came from when it is one value of a sweep.
struct SweepPoint {
  std::string group;   // the sweep case's name, shared by all its points
  std::string field;   // JSON path in the scene: "camera.azimuth"
  double value = 0;
  std::string kind;    // "growth": the swept field is a problem size (the report fits exponents); else empty
};

struct Case {
  std::string name;
  Scene scene;                         // overrides and the sweep value applied
  std::string reference = "reference"; // the variant the others are measured against
  std::vector<std::string> variants;   // the reference first, then the others in suite order
  nlohmann::json budget = nlohmann::json::object();  // the case's, else the scene's
  std::optional<SweepPoint> sweep;
  std::optional<int> repeat;           // caps the run's timed rounds for this case (0: the warm-up frame only)
  std::optional<int> threads;          // the case's thread count (from "threads": [1, 0]); else the run's
  bool count_instructions = false;     // also count each variant's instructions of one frame (bench/runner/instructions.h)
};

struct Suite {
  std::string name;
  std::filesystem::path file;
  std::string description;
  std::string kind;                 // "growth": sweeps over a problem size (the report fits exponents); else empty
  int repeat = 5;                   // timed frames per variant (after one warm-up frame)
  double max_seconds_per_case = 10; // stop timing a case's variants after this much time (at least 1 frame each)
  std::vector<Case> cases;
};

// A suite name in bench/suites (fcv_root()) or a path to a suite file. InputError when neither.
std::filesystem::path find_suite_file(const std::string& name_or_path);
Suite load_suite(const std::filesystem::path& file);
// `file` names the suite in errors and anchors relative scene paths.
Suite parse_suite(const nlohmann::json& j, const std::filesystem::path& file);

// Sets the value at a dotted JSON path ("camera.azimuth"), creating objects on the way.
void set_json_path(nlohmann::json& doc, const std::string& path, const nlohmann::json& value);
// Applies a case's "override" object: dotted keys set that path, other keys are merged (RFC 7386).
void apply_override(nlohmann::json& scene, const nlohmann::json& override_fields);
// The values of a sweep spec: {"from", "to", "step"} (inclusive) or {"values": [...]}.
std::vector<double> sweep_values(const JsonFields& sweep);
// "neghip-azimuth@30", "@2.5".
std::string sweep_case_name(const std::string& group, double value);

// Error budget keys are "<metric>_min" or "<metric>_max" for a metric of the error object.
bool is_budget_key(const std::string& key);

}  // namespace fcv
