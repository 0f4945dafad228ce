// A timing loop for the report of the shear-warp issue (not a check; disabled by default):
//   FCV_TIMING_SCENES=a.json:b.json [FCV_TIMING_VARIANTS=shearwarp,volpack] [FCV_TIMING_FRAMES=10]
//   fcv_tests_contour --gtest_also_run_disabled_tests --gtest_filter='*Timing*'
// Per scene: the reference's frame once, then every variant of the scene's technique (median of
// the frames after one warm-up), its PSNR against the reference and its counters.
#include "core/metrics.h"
#include "core/registry.h"
#include "core/scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace fcv {
namespace {

std::vector<std::string> split(const char* s, char sep) {
  std::vector<std::string> out;
  if (!s) return out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, sep);)
    if (!item.empty()) out.push_back(item);
  return out;
}

double milliseconds(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

TEST(DISABLED_ShearWarpTiming, Scenes) {
  const auto scenes = split(std::getenv("FCV_TIMING_SCENES"), ':');
  auto variants = split(std::getenv("FCV_TIMING_VARIANTS"), ',');
  const int frames = std::getenv("FCV_TIMING_FRAMES") ? std::atoi(std::getenv("FCV_TIMING_FRAMES")) : 10;
  RenderSettings settings;
  settings.threads = std::getenv("FCV_TIMING_THREADS") ? std::atoi(std::getenv("FCV_TIMING_THREADS")) : 0;
  for (const std::string& file : scenes) {
    const Scene scene = Scene::load(file);
    auto reference = VariantRegistry::find(scene.technique, "reference").create();
    reference->prepare(scene, settings);
    Image ref_image;
    const double ref_ms = milliseconds([&] { ref_image = reference->render().image; });
    std::printf("%-28s %-22s %10.1f ms  (1 frame)\n", file.c_str(), "reference", ref_ms);
    std::vector<std::string> names = variants;
    if (names.empty())
      for (const VariantInfo* v : VariantRegistry::of(scene.technique))
        if (v->name != "reference") names.push_back(v->name);
    for (const std::string& name : names) {
      auto variant = VariantRegistry::find(scene.technique, name).create();
      try {
        variant->prepare(scene, settings);
      } catch (const std::exception& e) {
        std::printf("%-28s %-22s not applicable: %s\n", file.c_str(), name.c_str(), e.what());
        continue;
      }
      RenderOutput out = variant->render();  // warm-up
      std::vector<double> times;
      for (int n = 0; n < frames; ++n) times.push_back(milliseconds([&] { out = variant->render(); }));
      std::sort(times.begin(), times.end());
      const double median = times[times.size() / 2];
      const ImageError e = compare_images(ref_image, out.image);
      if (const char* dir = std::getenv("FCV_TIMING_OUT")) {
        const std::string stem = std::string(dir) + "/" + std::filesystem::path(file).stem().string();
        write_image(out.image, stem + "_" + name + ".png");
        write_image(ref_image, stem + "_reference.png");
      }
      std::string counters;
      for (const auto& [k, v] : out.counters) counters += " " + k + "=" + std::to_string(std::llround(v * (k.find("fraction") != std::string::npos ? 1000 : 1)));
      std::printf("%-28s %-22s %10.2f ms  psnr %6.2f dB  ref/variant %7.1fx %s\n", file.c_str(), name.c_str(), median,
                  e.psnr_db, ref_ms / median, counters.c_str());
    }
  }
}

}  // namespace
}  // namespace fcv
