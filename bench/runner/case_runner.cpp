#include "bench/runner/case_runner.h"

#include "bench/runner/error_metrics.h"
#include "bench/runner/instructions.h"
#include "bench/runner/previews.h"
#include "bench/runner/timing.h"
#include "core/error.h"
#include "core/registry.h"

#include <cctype>
#include <chrono>
#include <memory>

namespace fcv {

std::string file_name_for(const std::string& name) {
  std::string s = name;
  for (char& ch : s)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.' || ch == '@')) ch = '_';
  return s;
}

namespace {

// One variant of the case while it is being measured.
struct Slot {
  std::string name;
  bool peer = false;
  std::unique_ptr<Variant> variant;
  RenderOutput first;          // the warm-up frame
  double warmup_ms = 0;
  std::vector<double> samples;
  std::string failure;         // non-empty once it threw
  bool bad_input = false;      // it threw InputError (a bad scene or data), not an internal failure
  bool ok() const { return failure.empty(); }
};

std::string what_of(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return x.what();
  } catch (...) {
    return "unknown exception";
  }
}

// Runs f, turning an exception into the slot's failure.
template <class F>
void guarded(Slot& s, F&& f) {
  if (!s.ok()) return;
  try {
    f();
  } catch (const InputError& e) {
    s.failure = e.what();
    s.bad_input = true;
  } catch (...) {
    s.failure = what_of(std::current_exception());
    if (s.failure.empty()) s.failure = "failed";
  }
}

void prepare_and_warm_up(Slot& s, const Case& c, const RenderSettings& rs) {
  guarded(s, [&] {
    const VariantInfo& info = VariantRegistry::find(c.scene.technique, s.name);
    s.peer = info.peer;
    s.variant = info.create();
    s.variant->prepare(c.scene, rs);
    s.warmup_ms = time_frame(*s.variant, s.first);
  });
}

void time_rounds(std::vector<Slot>& slots, const CaseRunSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  for (int round = 0; round < settings.repeat; ++round) {
    if (round > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > settings.max_seconds)
      break;
    for (auto& s : slots)
      guarded(s, [&] {
        RenderOutput out;
        s.samples.push_back(time_frame(*s.variant, out));
      });
  }
  if (settings.repeat == 0)
    for (auto& s : slots)
      if (s.ok()) s.samples = {s.warmup_ms};
}

// Instructions of one steady frame of each variant, at 1 thread (reproducible to ~0.1%:
// bench/runner/instructions.h), into its counters; when they cannot be counted, the record says why.
void count_case_instructions(const Case& c, std::vector<Slot>& slots) {
  for (auto& s : slots) {
    if (!s.ok()) continue;
    std::string why;
    if (const auto n = count_instructions(c.scene, s.name, 1, &why)) s.first.counters["instructions"] = *n;
    else s.first.details["instructions_not_counted"] = why;
  }
}

void write_images(const Case& c, const std::vector<Slot>& slots, const std::filesystem::path& dir) {
  const auto case_dir = dir / file_name_for(c.name);
  std::filesystem::create_directories(case_dir);
  for (const auto& s : slots) {
    if (!s.ok()) continue;
    const Image picture = preview_picture(s.first);  // the image, or a picture of a grid or layout
    if (!picture.pixels.empty()) write_image(picture, case_dir / (file_name_for(s.name) + ".png"));
  }
}

}  // namespace

CaseResult run_case(const Case& c, const CaseRunSettings& settings) {
  const int threads = c.threads.value_or(settings.threads);
  const CaseContext context = case_context(c, threads);
  const RenderSettings rs{threads};
  CaseRunSettings case_settings = settings;
  if (c.repeat) case_settings.repeat = std::min(case_settings.repeat, *c.repeat);
  std::vector<Slot> slots(c.variants.size());
  for (std::size_t i = 0; i < slots.size(); ++i) {
    slots[i].name = c.variants[i];
    prepare_and_warm_up(slots[i], c, rs);
  }
  Slot& reference = slots.front();  // Case::variants starts with the reference
  if (!reference.ok())
    for (std::size_t i = 1; i < slots.size(); ++i)
      if (slots[i].ok()) {
        slots[i].failure = "the reference '" + reference.name + "' failed: " + reference.failure;
        slots[i].bad_input = reference.bad_input;
      }

  std::vector<std::optional<ErrorResult>> errors(slots.size());
  for (std::size_t i = 1; i < slots.size(); ++i)
    guarded(slots[i], [&] { errors[i] = compare_outputs(reference.first, slots[i].first, context.outputs); });
  time_rounds(slots, case_settings);
  if (c.count_instructions) count_case_instructions(c, slots);
  if (!settings.images_dir.empty()) write_images(c, slots, settings.images_dir);

  CaseResult result;
  for (std::size_t i = 0; i < slots.size(); ++i) {
    Slot& s = slots[i];
    if (!s.ok()) {
      result.records.push_back(failed_record(context, s.name, s.peer, s.failure, s.bad_input));
      continue;
    }
    Measurement m;
    m.variant = s.name;
    m.peer = s.peer;
    m.time = time_stats(s.samples);
    m.warmup_ms = s.warmup_ms;
    m.error = errors[i];
    m.nonfinite = errors[i] ? errors[i]->nonfinite : nonfinite_values(s.first);  // compare_outputs counted them already
    guarded(s, [&] { m.model_bytes = s.variant->model_bytes(); });
    m.counters = s.first.counters;
    m.details = s.first.details;
    m.code_path = s.first.code_path;
    m.fallback = s.first.fallback;
    result.records.push_back(s.ok() ? measured_record(context, m) : failed_record(context, s.name, s.peer, s.failure, s.bad_input));
    if (s.ok()) result.outputs[s.name] = std::move(s.first);
  }
  return result;
}

}  // namespace fcv
