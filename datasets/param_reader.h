// The strict reader of procedural data sets' "key=value" parameters (datasets/procedural.h),
// shared by every generator: records every key it is asked for (with the value used, defaults
// included) into the canonical parameter string, and rejects keys nobody asked for.
#pragma once
#include "core/error.h"
#include "datasets/phantoms.h"
#include "datasets/procedural.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>
#include <string>
#include <vector>

namespace fcv {

namespace param_reader_detail {
// Shortest decimal text that reads back to the same double ("0.25", "64", "1e-06").
inline std::string format_number(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
}  // namespace param_reader_detail

class ParamReader {
 public:
  ParamReader(const ProceduralParams& params, std::string name, const std::string& where)
      : params_(params), name_(std::move(name)), prefix_(procedural_error_prefix(where, name_)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const { fail_input(prefix_, key + ": " + what); }

  long integer(const std::string& key, long fallback, long lo, long hi) {
    long v = fallback;
    if (const std::string* s = find(key)) {
      const std::string expected = "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
      const char* b = s->data();
      const char* e = b + s->size();
      if (b != e && *b == '+') ++b;
      auto r = std::from_chars(b, e, v);
      if (s->empty() || r.ec != std::errc() || r.ptr != e) fail(key, expected + ", got '" + *s + "'");
      if (v < lo || v > hi) fail(key, expected + ", got " + *s);
    }
    record(key, std::to_string(v));
    return v;
  }

  // A finite number in [lo, hi] (or (lo, hi] when lo_open).
  double number(const std::string& key, double fallback, double lo, double hi, bool lo_open = false) {
    double v = fallback;
    if (const std::string* s = find(key)) {
      const std::string expected = "expected a number in " + std::string(lo_open ? "(" : "[") + param_reader_detail::format_number(lo) + ", " +
                                   param_reader_detail::format_number(hi) + "]";
      const char* b = s->data();
      const char* e = b + s->size();
      if (b != e && *b == '+') ++b;
      auto r = std::from_chars(b, e, v);
      if (s->empty() || r.ec != std::errc() || r.ptr != e || !std::isfinite(v)) fail(key, expected + ", got '" + *s + "'");
      if (v < lo || v > hi || (lo_open && v == lo)) fail(key, expected + ", got " + *s);
    }
    record(key, param_reader_detail::format_number(v));
    return v;
  }

  std::string choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& allowed) {
    std::string v = fallback;
    if (const std::string* s = find(key)) {
      if (std::find(allowed.begin(), allowed.end(), *s) == allowed.end()) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : "|") + a;
        fail(key, "expected one of " + list + ", got '" + *s + "'");
      }
      v = *s;
    }
    record(key, v);
    return v;
  }

  // Fails on a key that no reader call asked for; returns the canonical parameter string.
  std::string finish() const {
    for (const auto& [key, value] : params_) {
      if (!asked_.count(key)) {
        std::string known;
        for (const auto& k : order_) known += (known.empty() ? "" : ", ") + k;
        fail_input(prefix_, "unknown parameter '" + key + "' (known: " + known + ")");
      }
    }
    return canonical_;
  }

 private:
  const std::string* find(const std::string& key) {
    auto it = params_.find(key);
    return it == params_.end() ? nullptr : &it->second;
  }
  void record(const std::string& key, const std::string& value) {
    asked_.insert(key);
    order_.push_back(key);
    canonical_ += (canonical_.empty() ? "" : ",") + key + "=" + value;
  }

  const ProceduralParams& params_;
  std::string name_, prefix_;
  std::set<std::string> asked_;
  std::vector<std::string> order_;
  std::string canonical_;
};


}  // namespace fcv
