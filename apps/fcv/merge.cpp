// fcv merge A.json B.json ... --out ALL.json: the result files of one run's shards (fcv run
// --shard K/N, or a Slurm job array) as one result file, in the whole run's order
// (bench/runner/shard.h). Exit 2, and no file written, when the files are not parts of one run.
#include "apps/fcv/command.h"
#include "bench/runner/results_file.h"
#include "bench/runner/shard.h"
#include "core/error.h"
#include "core/files.h"

#include <iostream>

namespace fcv {
namespace {

struct MergeOptions {
  std::vector<std::string> inputs;
  std::string out;
};

void merge_command(const MergeOptions& o) {
  const std::filesystem::path out(o.out);
  const auto dir = out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(dir)) fail_input(o.out, "--out: output folder '" + dir.string() + "' does not exist");
  const std::vector<std::filesystem::path> files(o.inputs.begin(), o.inputs.end());
  const nlohmann::json merged = merge_results(files);
  if (const auto problems = results_problems(merged); !problems.empty())
    throw std::runtime_error("fcv merge: the merged document is not a result file: " + problems.front());
  write_text_atomically(out, merged.dump(2) + "\n");
  std::cerr << "fcv merge: wrote " << merged["records"].size() << " records of " << files.size() << " files to " << o.out << "\n";
}

CommandRegistrar reg_merge(65, [](CLI::App& app) {
  auto o = std::make_shared<MergeOptions>();
  auto* c = app.add_subcommand("merge", "merge the result files of a run's shards (fcv run --shard K/N) into one");
  c->add_option("results", o->inputs, "result files, one per shard")->required()->expected(1, -1);
  c->add_option("--out", o->out, "merged result file (JSON)")->required();
  c->callback([o] { merge_command(*o); });
});

}  // namespace
}  // namespace fcv
