// Reading result files back (fcv compare, tests): the document is checked against the
// contract's record shape, errors name the file, the record and the field.
#pragma once
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace fcv {

// Loads and checks a result file; InputError on a malformed one.
nlohmann::json load_results(const std::filesystem::path& file);

// Problems of one record against CONTRACT.md's shape ("time_ms.median: expected a number");
// empty when it conforms. Failed records ("failed": true) need case, variant and message only.
std::vector<std::string> record_problems(const nlohmann::json& record);
// Problems of the whole document (top-level fields and every record, "records[3].error: ...").
std::vector<std::string> results_problems(const nlohmann::json& results);

}  // namespace fcv
