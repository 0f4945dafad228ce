// Validated access to JSON objects: every error names the file and the field path
// ("scene.json: camera.zoom: expected a number > 0, got -1").
#pragma once
#include <nlohmann/json.hpp>

#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

namespace fcv {

class JsonFields {
 public:
  JsonFields(const nlohmann::json& j, std::string file, std::string path = "")
      : j_(j), file_(std::move(file)), path_(std::move(path)) {}

  bool has(const std::string& key) const { return j_.is_object() && j_.contains(key); }
  const nlohmann::json& json() const { return j_; }
  const std::string& file() const { return file_; }
  // "camera.zoom" for key "zoom" below "camera".
  std::string field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& path() const { return path_; }

  // Errors: InputError("<file>: <path.key>: <what>").
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;

  double number(const std::string& key, std::optional<double> fallback = std::nullopt,
                std::optional<double> min = std::nullopt, std::optional<double> max = std::nullopt) const;
  long integer(const std::string& key, std::optional<long> fallback = std::nullopt,
               std::optional<long> min = std::nullopt, std::optional<long> max = std::nullopt) const;
  bool boolean(const std::string& key, std::optional<bool> fallback = std::nullopt) const;
  std::string string(const std::string& key, std::optional<std::string> fallback = std::nullopt) const;
  // A string that must be one of `allowed`.
  std::string choice(const std::string& key, const std::vector<std::string>& allowed,
                     std::optional<std::string> fallback = std::nullopt) const;
  std::vector<double> numbers(const std::string& key, std::size_t count) const;  // count 0 = any length
  JsonFields child(const std::string& key) const;        // must be an object
  std::vector<JsonFields> array(const std::string& key) const;  // array of objects
  // Warns on stderr (once per key) about keys not in `known`: catches typos without failing.
  void warn_unknown(std::initializer_list<const char*> known) const;

 private:
  const nlohmann::json& at(const std::string& key) const;
  const nlohmann::json& j_;
  std::string file_;
  std::string path_;
};

// Parses JSON text; a syntax error becomes InputError("<file>:<line>:<column>: ...").
nlohmann::json parse_json(const std::string& text, const std::string& file);
nlohmann::json read_json_file(const std::filesystem::path& path);

}  // namespace fcv
