// Conformance of every registered variant (in the style of pbrt-v4's integrators_test.cpp): each
// technique's descriptor names small cases with known answers (core/registry.h ConformanceCase);
// every variant of the technique that renders a case's mode must prepare, render, meet the case's
// budget against the technique's reference, write no non-finite value, run its own code path, and
// give the same output with 1 and 2 threads (bit for bit, unless the case states a tolerance for
// that variant). A variant that rejects a case's scene with InputError (a peer that renders only
// single-object DVR, say) skips that case, but must pass at least one case of its technique; a peer
// whose program is not installed (PeerUnavailable: chromium for plotly) skips, saying so.
// A new variant is tested by registering it; a new technique by naming its cases.
#include "bench/runner/error_metrics.h"
#include "core/error.h"
#include "core/registry.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <optional>

namespace fcv::test {
namespace {

struct VariantParam {
  std::string technique, variant;
};

std::vector<VariantParam> all_variants() {
  std::vector<VariantParam> v;
  for (const auto& t : TechniqueRegistry::all())
    for (const auto* info : VariantRegistry::of(t.name)) v.push_back({t.name, info->name});
  return v;
}

Scene scene_of(const TechniqueInfo& t, const ConformanceCase& c) {
  nlohmann::json j = c.scene;
  j["technique"] = t.name;
  return Scene::parse(j, "conformance:" + t.name + "/" + c.name);
}

// One frame of `variant` at `threads`; nullopt when the variant rejects the scene (InputError in prepare).
std::optional<RenderOutput> render(const std::string& technique, const std::string& variant, const Scene& scene, int threads,
                                   std::string* rejected) {
  auto v = VariantRegistry::find(technique, variant).create();
  try {
    v->prepare(scene, RenderSettings{threads});
  } catch (const InputError& e) {
    if (rejected) *rejected = e.what();
    return std::nullopt;
  }
  return v->render();
}

// Outputs equal bit for bit over every kind the reference output holds.
std::string bitwise_difference(const RenderOutput& a, const RenderOutput& b) {
  auto same = [](const auto& x, const auto& y) { return x.size() == y.size() && (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0); };
  if (!same(a.image.pixels, b.image.pixels)) return "image";
  if (!same(a.field, b.field)) return "field";
  if (!same(a.rows, b.rows)) return "rows";
  if (a.polylines.size() != b.polylines.size()) return "polyline count";
  for (std::size_t i = 0; i < a.polylines.size(); ++i)
    if (!same(a.polylines[i].points, b.polylines[i].points)) return "polyline " + std::to_string(i);
  if (a.boxes.size() != b.boxes.size()) return "box count";
  for (std::size_t i = 0; i < a.boxes.size(); ++i)
    if (a.boxes[i].x0 != b.boxes[i].x0 || a.boxes[i].y0 != b.boxes[i].y0 || a.boxes[i].x1 != b.boxes[i].x1 || a.boxes[i].y1 != b.boxes[i].y1)
      return "box " + a.boxes[i].id;
  return "";
}

// The reference's output of each case, computed once per process.
const RenderOutput& reference_output(const TechniqueInfo& t, const ConformanceCase& c, const std::string& reference) {
  static std::map<std::string, RenderOutput> cache;
  const std::string key = t.name + "/" + c.name;
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  std::string rejected;
  auto out = render(t.name, reference, scene_of(t, c), 1, &rejected);
  if (!out) throw std::runtime_error("the reference '" + reference + "' rejects conformance case " + key + ": " + rejected);
  return cache.emplace(key, std::move(*out)).first->second;
}

class Conformance : public ::testing::TestWithParam<VariantParam> {
 protected:
  // The VTK peers run in a child fcv process (bench/runner/peer_process.h): this program is not fcv.
  static void SetUpTestSuite() { ::setenv("FCV_PEER_EXE", FCV_EXE, 0); }
};

TEST_P(Conformance, MeetsItsTechniquesCases) {
  const auto& [technique, variant] = GetParam();
  const TechniqueInfo& t = TechniqueRegistry::get(technique);
  const VariantInfo& info = VariantRegistry::find(technique, variant);
  ASSERT_FALSE(t.conformance.empty()) << "technique '" << technique << "' names no conformance case";
  int passed_cases = 0;
  std::string skipped;
  for (const auto& c : t.conformance) {
    SCOPED_TRACE("case " + c.name);
    const Scene scene = scene_of(t, c);
    const ModeInfo& mode = t.mode_of(scene.json, scene.file.string());
    if (!info.accepts(mode.name)) continue;
    std::string rejected;
    std::optional<RenderOutput> one;
    try {
      one = render(technique, variant, scene, 1, &rejected);
    } catch (const PeerUnavailable& e) {
      GTEST_SKIP() << "peer not installed here: " << e.what();
    }
    if (!one) {
      skipped += "\n  " + c.name + ": " + rejected;
      continue;
    }
    EXPECT_EQ(nonfinite_values(*one).count, 0u);
    if (!scene.json.value("allow_fallback", false)) {
      EXPECT_EQ(one->fallback, "") << "ran another code path";
    }
    const std::string reference = scene.reference;
    if (variant != reference) {
      const ErrorResult e = compare_outputs(reference_output(t, c, reference), *one, mode.outputs);
      nlohmann::json record;
      e.write_to(record);
      const auto own = c.variant_budget.find(variant);
      const nlohmann::json& budget = own == c.variant_budget.end() ? c.budget : own->second;
      const auto violations = budget_violations(record["error"], budget);
      EXPECT_TRUE(violations.empty()) << violations.front() << "\n  error: " << record["error"].dump();
      EXPECT_FALSE(budget.empty()) << "a conformance case needs a budget a variant can fail";
    }
    const auto two = render(technique, variant, scene, 2, nullptr);
    ASSERT_TRUE(two.has_value()) << "accepted the scene at 1 thread, rejected it at 2";
    const auto tolerance = c.thread_tolerance.find(variant);
    if (tolerance == c.thread_tolerance.end()) {
      EXPECT_EQ(bitwise_difference(*one, *two), "") << "differs between 1 and 2 threads";
    } else {
      nlohmann::json record;
      compare_outputs(*one, *two, mode.outputs).write_to(record);
      const auto violations = budget_violations(record["error"], tolerance->second);
      EXPECT_TRUE(violations.empty()) << "1 against 2 threads: " << violations.front();
    }
    ++passed_cases;
  }
  EXPECT_GE(passed_cases, 1) << "variant '" << variant << "' renders none of technique '" << technique
                             << "''s conformance cases; rejected:" << skipped;
}

std::string param_name(const ::testing::TestParamInfo<VariantParam>& p) {
  std::string s = p.param.technique + "_" + p.param.variant;
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(Registered, Conformance, ::testing::ValuesIn(all_variants()), param_name);

// Negative control: each case's budget must reject a blank output of the reference's shape.
TEST(ConformanceRegistry, EveryBudgetRejectsABlankOutput) {
  for (const auto& t : TechniqueRegistry::all()) {
    if (VariantRegistry::of(t.name).empty()) continue;
    for (const auto& c : t.conformance) {
      const Scene scene = scene_of(t, c);
      const ModeInfo& mode = t.mode_of(scene.json, scene.file.string());
      const RenderOutput& ref = reference_output(t, c, scene.reference);
      RenderOutput blank;
      blank.image = Image(ref.image.width, ref.image.height);
      blank.field.assign(ref.field.size(), 0.0);
      blank.rows.assign(ref.rows.size(), 0.0);
      for (const auto& l : ref.polylines) blank.polylines.push_back(Polyline{{l.points.front()}, {}});
      for (const auto& b : ref.boxes) blank.boxes.push_back(Box{b.id, 0, 0, 0, 0});
      if (!ref.grid.cell.empty()) {  // a grid of the reference's geometry with every voxel outside
        blank.grid.dims = ref.grid.dims;
        blank.grid.origin = ref.grid.origin;
        blank.grid.spacing = ref.grid.spacing;
        blank.grid.cell.assign(ref.grid.cell.size(), kOutsideCell);
        for (const auto& a : ref.grid.arrays)
          blank.grid.arrays.push_back(GridArray{a.name, a.components, FloatArray(a.values.size(), 0.0f)});
      }
      nlohmann::json record;
      compare_outputs(ref, blank, mode.outputs).write_to(record);
      EXPECT_FALSE(budget_violations(record["error"], c.budget).empty())
          << t.name << "/" << c.name << ": a blank output passes: " << record["error"].dump();
    }
  }
}

TEST(ConformanceRegistry, EveryTechniqueWithVariantsHasAReferenceAndCases) {
  for (const auto& t : TechniqueRegistry::all()) {
    if (VariantRegistry::of(t.name).empty()) continue;
    EXPECT_FALSE(t.conformance.empty()) << t.name;
    for (const auto& m : t.modes) {
      EXPECT_FALSE(m.outputs.empty()) << t.name << "/" << m.name;
      for (const auto& o : m.outputs) EXPECT_NE(find_output_kind(o), nullptr) << t.name << "/" << m.name << ": " << o;
      EXPECT_NO_THROW(VariantRegistry::find(t.name, m.reference)) << t.name << "/" << m.name;
    }
  }
}

}  // namespace
}  // namespace fcv::test
