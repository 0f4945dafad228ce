// The parcoords descriptor's conformance cases, checked here as tests/conformance does (which
// links the whole harness): every variant that renders a case's mode meets the case's budget
// against the reference, gives the same output bit for bit at 1 and 2 threads, and a blank
// output of the reference's shape fails every budget (negative control).
#include "core/error.h"
#include "core/metrics.h"
#include "core/registry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace fcv::test {
namespace {

RenderOutput run(const std::string& variant, const Scene& scene, int threads) {
  auto v = VariantRegistry::find("parcoords", variant).create();
  v->prepare(scene, RenderSettings{threads});
  return v->render();
}

// Within the case's budget: psnr_db_min for images, max_abs_max for rows.
bool within(const nlohmann::json& budget, const RenderOutput& ref, const RenderOutput& out, std::string* what) {
  if (budget.contains("psnr_db_min")) {
    const double p = compare_images(ref.image, out.image).psnr_db;
    *what = "psnr " + std::to_string(p);
    return p >= budget["psnr_db_min"].get<double>();
  }
  double m = 0;
  for (std::size_t i = 0; i < ref.rows.size(); ++i) m = std::max(m, std::abs(ref.rows[i] - out.rows[i]));
  *what = "max_abs " + std::to_string(m);
  return out.rows.size() == ref.rows.size() && m <= budget["max_abs_max"].get<double>();
}

TEST(ParcoordsConformance, EveryVariantMeetsEveryCase) {
  const TechniqueInfo& t = TechniqueRegistry::get("parcoords");
  ASSERT_GE(t.conformance.size(), 3u);
  std::map<std::string, int> passed;
  for (const auto& c : t.conformance) {
    SCOPED_TRACE("case " + c.name);
    nlohmann::json j = c.scene;
    j["technique"] = "parcoords";
    const Scene scene = Scene::parse(j, "conformance:parcoords/" + c.name);
    const std::string mode = t.mode_of(scene.json, c.name).name;
    const RenderOutput ref = run("reference", scene, 1);
    RenderOutput blank = ref;
    std::fill(blank.image.pixels.begin(), blank.image.pixels.end(), 0.0f);
    std::fill(blank.rows.begin(), blank.rows.end(), 0.0);
    std::string what;
    EXPECT_FALSE(within(c.budget, ref, blank, &what)) << "a blank output meets the budget: " << what;
    for (const auto* info : VariantRegistry::of("parcoords", mode)) {
      SCOPED_TRACE("variant " + info->name);
      RenderOutput one, two;
      try {
        one = run(info->name, scene, 1);
      } catch (const InputError&) {
        continue;  // the variant does not draw this case (density-bins on over scenes)
      }
      two = run(info->name, scene, 2);
      EXPECT_EQ(one.image.pixels.size(), two.image.pixels.size());
      EXPECT_TRUE(one.image.pixels.empty() || std::memcmp(one.image.pixels.data(), two.image.pixels.data(), one.image.pixels.size() * 4) == 0)
          << "image differs between 1 and 2 threads";
      EXPECT_EQ(one.rows, two.rows) << "rows differ between 1 and 2 threads";
      EXPECT_TRUE(within(c.budget, ref, one, &what)) << what;
      std::printf("conformance %s / %s: %s\n", c.name.c_str(), info->name.c_str(), what.c_str());
      ++passed[info->name];
    }
  }
  for (const auto* info : VariantRegistry::of("parcoords")) EXPECT_GE(passed[info->name], 1) << info->name << " passed no case";
}

}  // namespace
}  // namespace fcv::test
