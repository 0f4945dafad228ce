// fcv encode INPUT [--tolerance T] [--criterion rms|mean] [--max-rbfs N] [--attribute NAME] [--max-error E] [--seed S]
//                  [--threads N] [--centres mean|max-error] [--basis gaussian|imq] --out MODEL.json
// RBF-encodes a data set (CONTRACT.md "The command line", "RBF model files"; reference/rbf/encoder.h).
// One progress line per round on stderr; a summary line on stdout. Exit 1 (a check failed) when
// the tolerance was not reached within --max-rbfs; the model reached is written all the same.
#include "apps/fcv/command.h"
#include "core/error.h"
#include "core/files.h"
#include "datasets/registry.h"
#include "reference/rbf/encoder.h"
#include "reference/rbf/scalar_points.h"

#include <cstdio>
#include <filesystem>
#include <iostream>

namespace fcv {
namespace {

struct EncodeArgs {
  std::string input;
  std::string out;
  std::string attribute;
  double tolerance = 0.02;
  double max_error = 0;
  bool max_error_given = false;
  long long max_rbfs = 2000;
  std::uint64_t seed = 1;
  int threads = 0;
  std::string centres = "max-error";
  std::string criterion = "rms";
  double max_width = 1.0;
  std::string basis = "gaussian";
};

void run_encode(const EncodeArgs& a) {
  rbf::EncoderOptions opt;
  opt.tolerance = a.tolerance;
  opt.criterion = rbf::parse_error_measure(a.criterion, "--criterion");
  if (a.max_error_given) opt.max_error = a.max_error;
  if (a.max_rbfs <= 0) fail_input("--max-rbfs", "expected at least 1 RBF, got " + std::to_string(a.max_rbfs));
  opt.max_rbfs = std::size_t(a.max_rbfs);
  opt.seed = a.seed;
  opt.max_width = a.max_width;
  opt.threads = a.threads;
  opt.centres = rbf::parse_centre_placement(a.centres, "--centres");
  opt.set_basis(rbf::parse_basis(a.basis, "--basis"));
  opt.validate();  // bad options fail before the data set is read
  opt.progress = [](const rbf::RoundReport& r) {
    std::fprintf(stderr, "encode: round %d: %zu RBFs, rms %.3f%%, mean %.3f%%, max %.2f%%, %.1f s", r.round, r.rbfs,
                 100 * r.error.rms_rel, 100 * r.error.mean_rel, 100 * r.error.max_rel, r.seconds);
    if (r.added) std::fprintf(stderr, " (+%zu, LM rejected %zu, rcond %.1e%s)", r.added, r.lm_rejected, r.rcond,
                              r.ridge > 1e-12 ? ", ill-conditioned: ridge raised" : "");
    if (!r.lm_failure.empty()) std::fprintf(stderr, " [%s]", r.lm_failure.c_str());
    std::fprintf(stderr, "\n");
  };

  const Dataset dataset = load_dataset(a.input);
  const rbf::ScalarPoints points = rbf::points_from_dataset(dataset, a.attribute);
  const rbf::EncodeResult result = rbf::encode(points, opt);
  rbf::write_model(a.out, result.model);

  const auto file_bytes = std::filesystem::file_size(a.out);
  std::printf("%s: %zu points -> %zu RBFs (%s), rms %.3f%%, mean %.3f%%, max %.2f%% of the range, %.2f s; "
              "model %zu B (float32; file %s) vs input %zu B (%.1f%%)\n",
              points.name.c_str(), points.size(), result.model.size(), result.stop_reason.c_str(),
              100 * result.model.error.rms_rel, 100 * result.model.error.mean_rel, 100 * result.model.error.max_rel, result.seconds,
              result.model.bytes(), human_bytes(double(file_bytes)).c_str(), points.source_bytes,
              points.source_bytes ? 100.0 * double(result.model.bytes()) / double(points.source_bytes) : 0.0);
  if (result.lm_rejected)
    std::fprintf(stderr, "encode: %zu LM width fits were rejected (kept the scan's width); see \"trajectory\"\n", result.lm_rejected);
  if (!result.tolerance_met) {
    std::fprintf(stderr, "encode: tolerance not met: %s (model written to %s)\n", result.stop_reason.c_str(), a.out.c_str());
    command_exit_code() = 1;
  }
}

CommandRegistrar reg_encode(50, [](CLI::App& app) {
  auto args = std::make_shared<EncodeArgs>();
  auto* c = app.add_subcommand("encode", "RBF-encode a data set into a model file (smallest model meeting the tolerance)");
  c->add_option("input", args->input, "a name from `fcv list datasets`, or a file")->required();
  c->add_option("--out", args->out, "model file to write (JSON, CONTRACT.md \"RBF model files\")")->required();
  c->add_option("--tolerance", args->tolerance, "relative error over the value range to reach (default 0.02), of --criterion");
  c->add_option("--criterion", args->criterion, "error the tolerance bounds: rms (default) or mean (mean |error|, the paper's measure)")
      ->check(CLI::IsMember({"rms", "mean"}));
  c->add_option("--max-rbfs", args->max_rbfs, "most RBFs to use (default 2000)");
  c->add_option("--attribute", args->attribute, "mesh attribute to encode: NAME, NAME[c] or NAME[magnitude] (default: the first scalar point attribute)");
  c->add_option("--max-error", args->max_error, "also require the relative max error to be at most E");
  c->add_option("--max-width", args->max_width, "widest RBF width as a fraction of the bounding-box diagonal (default 1)");
  c->add_option("--seed", args->seed, "seed of the least-squares point sample (default 1)");
  c->add_option("--centres", args->centres, "new centre: cluster's max-error point or value-weighted mean")
      ->check(CLI::IsMember({"mean", "max-error"}));
  c->add_option("--basis", args->basis, "radial basis: gaussian (default) or imq (inverse multiquadric)")
      ->check(CLI::IsMember({"gaussian", "imq"}));
  add_threads_option(c, args->threads);
  c->callback([args, c] {
    args->max_error_given = c->count("--max-error") > 0;
    run_encode(*args);
  });
});

}  // namespace
}  // namespace fcv
