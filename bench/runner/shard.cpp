#include "bench/runner/shard.h"

#include "bench/runner/results_file.h"
#include "core/error.h"

#include <algorithm>
#include <charconv>
#include <map>
#include <set>

namespace fcv {
namespace {

using nlohmann::json;

// A whole decimal number, or nullopt.
std::optional<long long> integer_of(const std::string& s) {
  long long v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty()) return std::nullopt;
  return v;
}

std::string file_text(const std::filesystem::path& f) { return f.string(); }

const json& field_or_null(const json& doc, const char* key) {
  static const json null;
  return doc.is_object() && doc.contains(key) ? doc[key] : null;
}

// The field of every part must equal the first part's.
void require_same(const std::vector<std::filesystem::path>& files, const std::vector<json>& docs, const std::string& label,
                  const std::function<const json&(const json&)>& get) {
  for (std::size_t i = 1; i < docs.size(); ++i)
    if (get(docs[i]) != get(docs[0]))
      fail_input(file_text(files[i]), label + ": " + get(docs[i]).dump() + ", but " + file_text(files[0]) + " has " +
                                          get(docs[0]).dump() + " (not parts of one run)");
}

// Where each record of a shard goes in the whole run: its case's index in the suite.
std::map<std::string, long long> case_indices_of(const std::filesystem::path& file, const json& shard) {
  const json& names = shard["cases"];
  const json& indices = shard["case_indices"];
  if (names.size() != indices.size())
    fail_input(file_text(file), "shard.case_indices: expected one index per name of shard.cases");
  std::map<std::string, long long> out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (!names[i].is_string() || !indices[i].is_number_integer())
      fail_input(file_text(file), "shard.cases[" + std::to_string(i) + "]: expected a name and an integer index");
    out[names[i].get<std::string>()] = indices[i].get<long long>();
  }
  return out;
}

// The merged "machine": the common one, or the first with the distinct CPUs named in "cpu".
json merged_machine(const std::vector<json>& docs) {
  json machine = docs[0]["machine"];
  std::vector<std::string> cpus;
  bool same = true;
  for (const auto& d : docs) {
    same = same && d["machine"] == machine;
    const std::string cpu = d["machine"].value("cpu", std::string("?"));
    if (std::find(cpus.begin(), cpus.end(), cpu) == cpus.end()) cpus.push_back(cpu);
  }
  if (same) return machine;
  std::string all = "mixed:";
  for (std::size_t i = 0; i < cpus.size(); ++i) all += (i ? " | " : " ") + cpus[i];
  machine["cpu"] = all;
  return machine;
}

}  // namespace

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  const auto k = slash == std::string::npos ? std::nullopt : integer_of(text.substr(0, slash));
  const auto n = slash == std::string::npos ? std::nullopt : integer_of(text.substr(slash + 1));
  if (!k || !n || *n < 1 || *k < 1 || *k > *n || *n > 1000000)
    fail_input("--shard", "expected K/N with 1 <= K <= N (shard K of N), got '" + text + "'");
  return Shard{int(*k), int(*n), "--shard"};
}

std::optional<Shard> shard_from_environment(const EnvironmentLookup& getenv) {
  const char* id_text = getenv("SLURM_ARRAY_TASK_ID");
  if (!id_text || !*id_text) return std::nullopt;
  auto number = [&](const char* name, std::optional<long long> fallback) -> long long {
    const char* v = getenv(name);
    if (!v || !*v) {
      if (fallback) return *fallback;
      fail_input(name, "not set, but SLURM_ARRAY_TASK_ID is (an old Slurm?): use --shard K/N");
    }
    const auto x = integer_of(v);
    if (!x) fail_input(name, std::string("expected an integer, got '") + v + "'");
    return *x;
  };
  const long long id = number("SLURM_ARRAY_TASK_ID", std::nullopt), count = number("SLURM_ARRAY_TASK_COUNT", std::nullopt);
  const long long min = number("SLURM_ARRAY_TASK_MIN", 0), step = number("SLURM_ARRAY_TASK_STEP", 1);
  if (count < 1 || count > 1000000) fail_input("SLURM_ARRAY_TASK_COUNT", "expected a count of at least 1, got " + std::to_string(count));
  if (step < 1) fail_input("SLURM_ARRAY_TASK_STEP", "expected at least 1, got " + std::to_string(step));
  const long long offset = id - min;
  if (offset < 0 || offset % step != 0 || offset / step >= count)
    fail_input("SLURM_ARRAY_TASK_ID", std::to_string(id) + " is not MIN + i*STEP with i < COUNT (MIN " + std::to_string(min) +
                                          ", STEP " + std::to_string(step) + ", COUNT " + std::to_string(count) +
                                          "): give the array as a range (--array=0-3) or use --shard K/N");
  return Shard{int(offset / step) + 1, int(count), "SLURM_ARRAY_TASK_ID"};
}

json select_shard(Suite& suite, const Shard& shard) {
  json names = json::array(), indices = json::array();
  std::vector<Case> kept;
  for (std::size_t i = 0; i < suite.cases.size(); ++i) {
    if (long(i % std::size_t(shard.count)) != shard.index - 1) continue;
    names.push_back(suite.cases[i].name);
    indices.push_back(i);
    kept.push_back(std::move(suite.cases[i]));
  }
  const std::size_t total = suite.cases.size();
  suite.cases = std::move(kept);
  return {{"index", shard.index}, {"count", shard.count}, {"source", shard.source}, {"suite_cases", total},
          {"cases", names}, {"case_indices", indices}};
}

json merge_results(const std::vector<std::filesystem::path>& files) {
  if (files.empty()) fail_input("fcv merge", "expected at least one result file");
  std::vector<json> docs;
  for (const auto& f : files) docs.push_back(load_results(f));
  require_same(files, docs, "suite", [](const json& d) -> const json& { return field_or_null(d, "suite"); });
  require_same(files, docs, "fcv_version", [](const json& d) -> const json& { return field_or_null(d, "fcv_version"); });
  require_same(files, docs, "machine.git_commit",
               [](const json& d) -> const json& { return field_or_null(field_or_null(d, "machine"), "git_commit"); });
  require_same(files, docs, "settings", [](const json& d) -> const json& { return field_or_null(d, "settings"); });

  // Shards: all of one count, each once, none missing.
  const bool sharded = docs[0].contains("shard");
  std::map<long long, std::size_t> shard_file;  // shard index -> part
  for (std::size_t i = 0; i < docs.size(); ++i) {
    if (docs[i].contains("shard") != sharded)
      fail_input(file_text(files[i]), std::string("shard: ") + (sharded ? "missing" : "present") + ", but " +
                                          file_text(files[0]) + (sharded ? " is a shard" : " is not a shard"));
    if (!sharded) continue;
    const json& s = docs[i]["shard"];
    const long long index = s["index"].get<long long>();
    if (auto [it, fresh] = shard_file.emplace(index, i); !fresh)
      fail_input(file_text(files[i]), "shard.index: shard " + std::to_string(index) + " again (also " +
                                          file_text(files[it->second]) + ")");
  }
  if (sharded) {
    require_same(files, docs, "shard.count", [](const json& d) -> const json& { return d["shard"]["count"]; });
    require_same(files, docs, "shard.suite_cases", [](const json& d) -> const json& { return field_or_null(d["shard"], "suite_cases"); });
    const long long count = docs[0]["shard"]["count"].get<long long>();
    std::string missing;
    for (long long k = 1; k <= count; ++k)
      if (!shard_file.count(k)) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
    if (!missing.empty())
      fail_input(file_text(files[0]), "shard.count: " + std::to_string(count) + " shards, but shard " + missing +
                                          " is missing (give every shard's result file)");
  }

  // Records, each case + variant once, in the whole run's order.
  struct Placed {
    long long case_index;
    std::size_t part, position;
    const json* record;
  };
  std::vector<Placed> placed;
  std::map<std::pair<std::string, std::string>, std::size_t> seen;  // case, variant -> part
  for (std::size_t i = 0; i < docs.size(); ++i) {
    const auto indices = sharded ? case_indices_of(files[i], docs[i]["shard"]) : std::map<std::string, long long>();
    const json& records = docs[i]["records"];
    for (std::size_t j = 0; j < records.size(); ++j) {
      const json& r = records[j];
      const std::string where = "records[" + std::to_string(j) + "]";
      const auto key = std::make_pair(r["case"].get<std::string>(), r["variant"].get<std::string>());
      if (auto [it, fresh] = seen.emplace(key, i); !fresh)
        fail_input(file_text(files[i]), where + ": case '" + key.first + "' variant '" + key.second + "' is also in " +
                                            file_text(files[it->second]));
      long long case_index = 0;
      if (sharded) {
        auto it = indices.find(key.first);
        if (it == indices.end())
          fail_input(file_text(files[i]), where + ".case: '" + key.first + "' is not in shard.cases");
        case_index = it->second;
      }
      placed.push_back({case_index, i, j, &r});
    }
  }
  std::stable_sort(placed.begin(), placed.end(), [](const Placed& a, const Placed& b) { return a.case_index < b.case_index; });

  json merged = docs[0];
  merged.erase("shard");
  merged["machine"] = merged_machine(docs);
  merged["records"] = json::array();
  for (const auto& p : placed) merged["records"].push_back(*p.record);
  merged["merged_from"] = json::array();
  for (std::size_t i = 0; i < docs.size(); ++i) {
    json part = {{"file", files[i].filename().string()}, {"started", field_or_null(docs[i], "started")},
                 {"wall_seconds", field_or_null(docs[i], "wall_seconds")}, {"machine", docs[i]["machine"]}};
    if (sharded) part["shard"] = {{"index", docs[i]["shard"]["index"]}, {"count", docs[i]["shard"]["count"]}};
    merged["merged_from"].push_back(part);
    const json& started = field_or_null(docs[i], "started");
    if (started.is_string() && (!merged["started"].is_string() || started < merged["started"])) merged["started"] = started;
    const json& wall = field_or_null(docs[i], "wall_seconds");
    if (wall.is_number() && (!merged["wall_seconds"].is_number() || wall > merged["wall_seconds"])) merged["wall_seconds"] = wall;
  }
  return merged;
}

}  // namespace fcv
