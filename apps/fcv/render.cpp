// fcv render SCENE.json [--variant V] [--out FILE.png|.exr] [--metrics FILE.json] [--threads N] [--repeat N]
// One scene, one variant, measured by the same code as `fcv run` (bench/runner/case_runner.h),
// so that --metrics writes a record shaped exactly like a result-file record.
#include "apps/fcv/command.h"
#include "bench/runner/case_runner.h"
#include "bench/runner/output_kinds.h"
#include "core/error.h"
#include "core/files.h"
#include "datasets/readers.h"

#include <nlohmann/json.hpp>

#include <iostream>
#include <limits>

namespace fcv {
namespace {

struct RenderOptions {
  std::string scene;
  std::string variant;  // default: the scene's reference variant
  std::vector<std::string> out;  // one file per output kind, chosen by extension
  std::string metrics;
  int repeat = 0;  // 0: time the one frame that is rendered anyway
  int threads = 0;
};

// The scene as a one-case suite: the variant alone, or with the reference when its error is wanted.
Case single_case(const RenderOptions& o) {
  Case c;
  c.scene = Scene::load(o.scene);
  c.name = std::filesystem::path(o.scene).stem().string();
  c.budget = c.scene.budget;
  const bool wants_error = !o.metrics.empty() && o.variant != c.scene.reference;
  c.reference = wants_error ? c.scene.reference : o.variant;
  c.variants = {c.reference};
  if (wants_error) c.variants.push_back(o.variant);
  return c;
}

// The output kind a file extension writes: .png/.exr the image, .csv the rows (a DOI column),
// .vtu the rows as an attribute of their mesh, .vtp the polylines, .json the boxes of a layout,
// .vti a resampled grid.
std::string kind_of_output_file(const std::string& file) {
  const auto ext = std::filesystem::path(file).extension();
  if (ext == ".png" || ext == ".exr") return "image";
  if (ext == ".csv" || ext == ".vtu") return "rows";
  if (ext == ".vti") return "grid";
  if (ext == ".vtp") return "polylines";
  if (ext == ".json") return "boxes";
  fail_input(file, "--out: expected .png or .exr (image), .csv or .vtu (per-row values), .vtp (polylines), .json (boxes) or .vti (grid)");
}

void check_output_present(const RenderOutput& out, const std::string& file, const std::string& variant) {
  const std::string kind = kind_of_output_file(file);
  if (!find_output_kind(kind)->present(out)) fail_input(file, "--out: variant '" + variant + "' produced no " + kind + " output");
  if (std::filesystem::path(file).extension() == ".vtu" && !out.rows_mesh)
    fail_input(file, "--out: variant '" + variant + "' gave rows of a table, not of a mesh: write them as .csv");
}

void write_output(const RenderOutput& out, const std::string& file) {
  const std::string kind = kind_of_output_file(file);
  if (kind == "image") {
    write_image(out.image, file);
  } else if (kind == "rows" && std::filesystem::path(file).extension() == ".vtu") {
    Mesh mesh = *out.rows_mesh;
    auto& site = out.rows_at_points ? mesh.point_data : mesh.cell_data;
    site.push_back(Attribute{out.rows_name, 1, out.rows});
    write_vtu(mesh, file);
  } else if (kind == "grid") {
    write_vti(out.grid, file);
  } else if (kind == "rows") {
    Table t;
    t.columns.push_back(Column{out.rows_name, true, out.rows, {}});
    write_csv(t, file);
  } else if (kind == "polylines") {
    write_vtp(out.polylines, file);
  } else {
    nlohmann::json boxes = nlohmann::json::array();
    for (const auto& b : out.boxes) boxes.push_back({{"id", b.id}, {"x0", b.x0}, {"y0", b.y0}, {"x1", b.x1}, {"y1", b.y1}});
    write_text_atomically(file, nlohmann::json{{"boxes", boxes}}.dump(2) + "\n");
  }
}

void run_render(RenderOptions o) {
  if (o.variant.empty()) o.variant = Scene::load(o.scene).reference;
  for (const auto& f : o.out) kind_of_output_file(f);  // fail on a bad extension before the (possibly long) render
  const Case c = single_case(o);
  VariantRegistry::find(c.scene.technique, o.variant);  // unknown variant: InputError listing the known ones
  CaseRunSettings settings;
  settings.threads = o.threads;
  settings.repeat = o.repeat;
  settings.max_seconds = std::numeric_limits<double>::infinity();
  CaseResult result = run_case(c, settings);

  const nlohmann::json& record = result.records.back();  // the variant's (the reference when it is the only one)
  if (record["failed"].get<bool>()) {
    const std::string message = record["message"].get<std::string>();
    if (record.value("failure", std::string()) == "input") throw InputError(message);
    throw std::runtime_error(message);  // an internal failure: exit 3
  }
  std::cerr << "fcv render: " << c.scene.technique << "/" << o.variant;
  if (!result.outputs.at(o.variant).image.pixels.empty()) std::cerr << " " << c.scene.width << "x" << c.scene.height;
  std::cerr << " in " << record["time_ms"]["median"].get<double>() << " ms\n";
  const RenderOutput& out = result.outputs.at(o.variant);
  for (const auto& f : o.out) check_output_present(out, f, o.variant);  // nothing is written unless all can be
  for (const auto& f : o.out) write_output(out, f);
  if (!o.metrics.empty()) write_text_atomically(o.metrics, record.dump(2) + "\n");
  if (!record["within_budget"].get<bool>()) {  // the record, if asked for, is written: it says why
    std::string why;
    for (const auto& v : record.value("budget_violations", nlohmann::json::array())) why += (why.empty() ? "" : "; ") + v.get<std::string>();
    const std::string message = c.scene.technique + "/" + o.variant + " is over its budget: " + why;
    if (o.metrics.empty()) std::cerr << "fcv render: warning: " << message << "\n";  // a plain render still writes its image
    else throw CheckFailed(message);
  }
}

CommandRegistrar reg_render(40, [](CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  auto* c = app.add_subcommand("render", "render one scene with one variant");
  c->add_option("scene", o->scene, "scene file (JSON)")->required();
  c->add_option("--variant", o->variant, "variant name (fcv list variants); default: the scene's reference (\"reference\", or its \"reference\" field)");
  c->add_option("--out", o->out, "output file, once per output kind: .png/.exr image, .csv per-row values (DOI) or .vtu (those values on their mesh), .vtp polylines, .json boxes, .vti resampled grid");
  c->add_option("--metrics", o->metrics, "write one result record (time, error against the reference) as JSON");
  c->add_option("--repeat", o->repeat, "timed frames after the first (default 0: the first frame's time)")
      ->check(CLI::NonNegativeNumber);
  add_threads_option(c, o->threads);
  c->callback([o] { run_render(*o); });
});

}  // namespace
}  // namespace fcv
