// fcv render SCENE.json [--variant V] [--out FILE.png|.exr] [--metrics FILE.json] [--threads N]
#include "apps/fcv/command.h"
#include "core/error.h"
#include "core/files.h"
#include "core/metrics.h"
#include "core/registry.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <iostream>

namespace fcv {
namespace {

struct RenderOptions {
  std::string scene;
  std::string variant = "reference";
  std::string out;
  std::string metrics;
  int threads = 0;
};

double render_timed(Variant& v, RenderOutput& out) {
  const auto t0 = std::chrono::steady_clock::now();
  out = v.render();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void run_render(const RenderOptions& o) {
  const Scene scene = Scene::load(o.scene);
  const VariantInfo& info = VariantRegistry::find(scene.technique, o.variant);
  if (!o.out.empty()) {  // fail on a bad extension before the (possibly long) render
    const auto ext = std::filesystem::path(o.out).extension();
    if (ext != ".png" && ext != ".exr") fail_input(o.out, "--out: expected a .png or .exr file");
  }
  const RenderSettings settings{o.threads};
  auto variant = info.create();
  variant->prepare(scene, settings);
  RenderOutput output;
  const double ms = render_timed(*variant, output);
  std::cerr << "fcv render: " << scene.technique << "/" << info.name << " " << output.image.width << "x"
            << output.image.height << " in " << ms << " ms\n";
  if (!o.out.empty()) write_image(output.image, o.out);
  if (o.metrics.empty()) return;

  nlohmann::json record = {
      {"case", std::filesystem::path(o.scene).stem().string()},
      {"technique", scene.technique},
      {"variant", info.name},
      {"peer", info.peer},
      {"dataset", scene.dataset.display()},
      {"params", scene.json},
      {"time_ms", {{"median", ms}, {"min", ms}, {"max", ms}, {"runs", 1}}},
      {"error", nullptr},
      {"budget", scene.budget},
      {"within_budget", true},
      {"model_bytes", variant->model_bytes()},
      {"counters", output.counters},
  };
  if (info.name != "reference") {
    auto reference = VariantRegistry::find(scene.technique, "reference").create();
    reference->prepare(scene, settings);
    const RenderOutput ref = reference->render();
    const ImageError e = compare_images(ref.image, output.image);
    record["error"] = {{"rmse", e.rmse}, {"psnr_db", std::isfinite(e.psnr_db) ? e.psnr_db : 999.0},
                       {"ssim", e.ssim}, {"max_abs", e.max_abs}};
    if (scene.budget.contains("psnr_db_min"))
      record["within_budget"] = e.psnr_db >= scene.budget["psnr_db_min"].get<double>();
  }
  write_text_atomically(o.metrics, record.dump(2) + "\n");
}

CommandRegistrar reg(40, [](CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  auto* c = app.add_subcommand("render", "render one scene with one variant");
  c->add_option("scene", o->scene, "scene file (JSON)")->required();
  c->add_option("--variant", o->variant, "variant name (fcv list variants); default reference");
  c->add_option("--out", o->out, "output image, .png or .exr");
  c->add_option("--metrics", o->metrics, "write one result record (time, error against the reference) as JSON");
  add_threads_option(c, o->threads);
  c->callback([o] { run_render(*o); });
});

}  // namespace
}  // namespace fcv
