#include "core/json_fields.h"

#include "core/error.h"
#include "core/files.h"

#include <cmath>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>

namespace fcv {

void JsonFields::fail(const std::string& key, const std::string& what) const {
  throw InputError(file_ + ": " + field(key) + ": " + what);
}

const nlohmann::json& JsonFields::at(const std::string& key) const {
  if (!j_.is_object()) throw InputError(file_ + ": " + (path_.empty() ? "document" : path_) + ": expected an object");
  auto it = j_.find(key);
  if (it == j_.end()) fail(key, "missing required field");
  return *it;
}

static std::string describe(const nlohmann::json& v) {
  std::string s = v.dump();
  return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}

double JsonFields::number(const std::string& key, std::optional<double> fallback, std::optional<double> min,
                          std::optional<double> max) const {
  if (!has(key)) {
    if (fallback) return *fallback;
    at(key);
  }
  const auto& v = at(key);
  if (!v.is_number()) fail(key, "expected a number, got " + describe(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(key, "expected a finite number");
  if (min && x < *min) fail(key, "expected a number >= " + describe(*min) + ", got " + describe(v));
  if (max && x > *max) fail(key, "expected a number <= " + describe(*max) + ", got " + describe(v));
  return x;
}

long JsonFields::integer(const std::string& key, std::optional<long> fallback, std::optional<long> min,
                         std::optional<long> max) const {
  if (!has(key)) {
    if (fallback) return *fallback;
    at(key);
  }
  const auto& v = at(key);
  if (!v.is_number_integer()) fail(key, "expected an integer, got " + describe(v));
  const long x = v.get<long>();
  if (min && x < *min) fail(key, "expected an integer >= " + std::to_string(*min) + ", got " + std::to_string(x));
  if (max && x > *max) fail(key, "expected an integer <= " + std::to_string(*max) + ", got " + std::to_string(x));
  return x;
}

bool JsonFields::boolean(const std::string& key, std::optional<bool> fallback) const {
  if (!has(key)) {
    if (fallback) return *fallback;
    at(key);
  }
  const auto& v = at(key);
  if (!v.is_boolean()) fail(key, "expected true or false, got " + describe(v));
  return v.get<bool>();
}

std::string JsonFields::string(const std::string& key, std::optional<std::string> fallback) const {
  if (!has(key)) {
    if (fallback) return *fallback;
    at(key);
  }
  const auto& v = at(key);
  if (!v.is_string()) fail(key, "expected a string, got " + describe(v));
  return v.get<std::string>();
}

std::string JsonFields::choice(const std::string& key, const std::vector<std::string>& allowed,
                               std::optional<std::string> fallback) const {
  const std::string s = string(key, fallback);
  for (const auto& a : allowed)
    if (a == s) return s;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : "|") + a;
  fail(key, "unknown value \"" + s + "\", expected one of " + list);
}

std::vector<double> JsonFields::numbers(const std::string& key, std::size_t count) const {
  const auto& v = at(key);
  if (!v.is_array() || (count && v.size() != count))
    fail(key, count ? "expected an array of " + std::to_string(count) + " numbers" : "expected an array of numbers");
  std::vector<double> out;
  for (const auto& x : v) {
    if (!x.is_number() || !std::isfinite(x.get<double>())) fail(key, "expected finite numbers, got " + describe(x));
    out.push_back(x.get<double>());
  }
  return out;
}

JsonFields JsonFields::child(const std::string& key) const {
  const auto& v = at(key);
  if (!v.is_object()) fail(key, "expected an object, got " + describe(v));
  return JsonFields(v, file_, field(key));
}

std::vector<JsonFields> JsonFields::array(const std::string& key) const {
  const auto& v = at(key);
  if (!v.is_array()) fail(key, "expected an array, got " + describe(v));
  std::vector<JsonFields> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string p = field(key) + "[" + std::to_string(i) + "]";
    if (!v[i].is_object()) throw InputError(file_ + ": " + p + ": expected an object, got " + describe(v[i]));
    out.emplace_back(v[i], file_, p);
  }
  return out;
}

void JsonFields::warn_unknown(std::initializer_list<const char*> known) const {
  if (!j_.is_object()) return;
  static std::mutex m;
  static std::set<std::string> warned;
  for (auto it = j_.begin(); it != j_.end(); ++it) {
    bool ok = false;
    for (const char* k : known) ok = ok || it.key() == k;
    if (ok || it.key().rfind("_", 0) == 0 || it.key() == "comment") continue;  // "_x" and "comment" are annotations
    std::lock_guard<std::mutex> lock(m);
    const std::string id = file_ + ":" + field(it.key());
    if (warned.insert(id).second) std::cerr << "fcv: warning: " << file_ << ": " << field(it.key()) << ": unknown field, ignored\n";
  }
}

nlohmann::json parse_json(const std::string& text, const std::string& file) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is 1-based position of the offending byte; turn it into line:column.
    std::size_t line = 1, col = 1;
    for (std::size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    std::string msg = e.what();
    const auto p = msg.find("syntax error");
    if (p != std::string::npos) msg = msg.substr(p);
    throw InputError(file + ":" + std::to_string(line) + ":" + std::to_string(col) + ": malformed JSON: " + msg);
  } catch (const nlohmann::json::out_of_range& e) {
    // A number beyond double's range ("1e400") is out_of_range, not parse_error (found writing fuzz/targets).
    std::string msg = e.what();
    const auto p = msg.find("] ");
    throw InputError(file + ": malformed JSON: " + (p == std::string::npos ? msg : msg.substr(p + 2)));
  }
}

nlohmann::json read_json_file(const std::filesystem::path& path) { return parse_json(read_text_file(path), path.string()); }

}  // namespace fcv
