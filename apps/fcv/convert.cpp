// fcv convert NAME|PATH --out FILE: writes a data set in another format, chosen by the output's
// extension: .vti or .nhdr (+ .raw) for volumes and label volumes, .vts (curvilinear) or .vtu
// for meshes, .csv for tables. The output is written atomically: nothing is left on error.
#include "apps/fcv/command.h"
#include "core/error.h"
#include "datasets/readers.h"
#include "datasets/registry.h"

#include <algorithm>
#include <iostream>
#include <vector>

namespace fcv {
namespace {

struct ConvertOptions {
  std::string dataset;
  std::string out;
};

// The extensions a kind of data may be written as (checked before loading: a wrong one fails fast).
std::vector<std::string> extensions_for(const std::string& kind) {
  if (kind == "volume" || kind == "labels") return {".vti", ".nhdr"};
  if (kind == "curvilinear") return {".vts", ".vtu"};
  if (kind == "mesh") return {".vtu"};
  if (kind == "table") return {".csv"};
  return {};
}

CommandRegistrar reg_convert(30, [](CLI::App& app) {
  auto opts = std::make_shared<ConvertOptions>();
  auto* c = app.add_subcommand("convert", "write a data set as .vti/.nhdr (volumes), .vts/.vtu (meshes) or .csv (tables)");
  c->add_option("dataset", opts->dataset, "data set name (with parameters) or file path")->required();
  c->add_option("--out", opts->out, "output file; its extension picks the format")->required();
  c->callback([opts] {
    const std::filesystem::path out = opts->out;
    const std::string ext = out.extension().string();
    if (ext != ".vti" && ext != ".nhdr" && ext != ".vts" && ext != ".vtu" && ext != ".csv")
      fail_input(opts->out, "--out: unknown output type '" + ext + "', expected .vti, .nhdr, .vts, .vtu or .csv");
    const std::string base = opts->dataset.substr(0, opts->dataset.find(':'));
    if (const DatasetEntry* e = find_dataset_entry(base)) {
      const auto suitable = extensions_for(e->kind);
      if (!suitable.empty() && std::find(suitable.begin(), suitable.end(), ext) == suitable.end()) {
        std::string list;
        for (const auto& s : suitable) list += (list.empty() ? "" : " or ") + s;
        fail_input(opts->out, "--out: '" + e->name + "' is a " + e->kind + " data set and cannot be written as '" + ext + "', expected " + list);
      }
    }
    const Dataset d = load_dataset(opts->dataset);
    write_data_file(d, out);
    std::cerr << "fcv convert: " << d.name << " (" << d.kind() << ") -> " << out.string() << "\n";
  });
});

}  // namespace
}  // namespace fcv
