// The blur function of Fig. 6.3 and its per-image calibration (§6.5.1), the transitions in b and
// the auto focus (§6.5.2), and the scene loader's bad-input errors (sdof_scene.h): each error
// names the file and the field.
#include "core/error.h"
#include "reference/sdof/applications.h"
#include "reference/sdof/sdof_scene.h"
#include "reference/sdof/transitions.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace fcv::sdof::blur_function_test {

using nlohmann::json;

constexpr double kTight = 1e-12;

// A small shapes scene with explicit objects of the given relevances.
json scene_with_relevances(const std::vector<double>& relevances) {
  json objects = json::array();
  for (std::size_t i = 0; i < relevances.size(); ++i)
    objects.push_back({{"shape", "rect"}, {"at", {2.0 + 3.0 * double(i), 2}}, {"size", {2, 2}}, {"relevance", relevances[i]}});
  return {{"technique", "sdof"}, {"dataset", "shapes"}, {"application", "shapes"}, {"image", {40, 10}}, {"count", 0}, {"objects", objects}};
}

SdofScene load(const json& j) { return load_sdof_scene(Scene::parse(j, "test.json"), 1); }

std::string error_of(const json& j) {
  try {
    load(j);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SdofBlurFunction, ShapeOfFigure63) {
  const BlurFunction fn{0.5, 2.0, 16.0};
  EXPECT_EQ(fn.blur(1.0), 0.0);
  EXPECT_EQ(fn.blur(0.5), 0.0);              // at the threshold: sharp
  EXPECT_NEAR(fn.blur(0.4999999), 2.0, 1e-4);  // just below: the step height
  EXPECT_NEAR(fn.blur(0.25), 9.0, kTight);   // half-way: (s + b_max) / 2
  EXPECT_NEAR(fn.blur(0.0), 16.0, kTight);
  EXPECT_NEAR(fn.blur(0.1), 2.0 + 0.4 / 0.5 * 14.0, kTight);
}

TEST(SdofBlurFunction, CalibrationSpreadsTheClosestRelevances) {
  // Below t = 0.5 the relevances 0, 0.1, 0.3 (0.9 is sharp, the duplicate 0.1 counts once): the
  // closest pair is 0.1 apart, so d = 3 needs b_max = s + d t / 0.1 = 2 + 15 = 17.
  const BlurFunction user{0.5, 2.0, 4.0};
  const std::vector<double> r{0.0, 0.1, 0.3, 0.9, 0.1};
  const BlurFunction fn = calibrate(user, 3.0, 64.0, r);
  EXPECT_NEAR(fn.max_blur, 17.0, kTight);
  EXPECT_EQ(fn.step, user.step);
  EXPECT_EQ(fn.threshold, user.threshold);
  std::vector<double> b;
  for (double v : {0.0, 0.1, 0.3}) b.push_back(fn.blur(v));
  EXPECT_GE(b[0] - b[1], 3.0 - kTight);
  EXPECT_GE(b[1] - b[2], 3.0 - kTight);
  EXPECT_GE(b[2], user.step);
}

TEST(SdofBlurFunction, CalibrationLeavesAFunctionThatAlreadyDistinguishes) {
  const BlurFunction user{0.5, 2.0, 20.0};
  EXPECT_EQ(calibrate(user, 3.0, 64.0, {0.0, 0.1, 0.3}).max_blur, 20.0);
  // One relevance below t: nothing to distinguish.
  EXPECT_EQ(calibrate(BlurFunction{0.5, 2.0, 4.0}, 3.0, 64.0, {0.6, 0.7, 0.0}).max_blur, 4.0);
}

TEST(SdofBlurFunction, CalibrationStopsAtTheLimit) {
  EXPECT_EQ(calibrate(BlurFunction{0.5, 2.0, 4.0}, 3.0, 10.0, {0.0, 0.1}).max_blur, 10.0);
}

TEST(SdofBlurFunction, SceneAssignsCalibratedBlurs) {
  json j = scene_with_relevances({0.0, 0.1, 0.3, 0.9});
  j["blur"] = {{"threshold", 0.5}, {"step", 2.0}, {"max", 4.0}, {"min_difference", 3.0}};
  const SdofScene s = load(j);
  EXPECT_NEAR(s.blur_function.max_blur, 17.0, kTight);
  EXPECT_NEAR(s.frame.objects[0].blur, 17.0, kTight);
  EXPECT_NEAR(s.frame.objects[1].blur, 14.0, kTight);
  EXPECT_NEAR(s.frame.objects[2].blur, 8.0, kTight);
  EXPECT_EQ(s.frame.objects[3].blur, 0.0);
  EXPECT_EQ(s.details["blur_function"]["calibrated"], true);
}

TEST(SdofBlurFunction, BlurNumberAndPerObjectBlurOverrideTheFunction) {
  json j = scene_with_relevances({0.0, 1.0});
  j["blur"] = 6.5;
  j["objects"][1]["blur"] = 2.25;
  const SdofScene s = load(j);
  EXPECT_EQ(s.frame.objects[0].blur, 6.5);
  EXPECT_EQ(s.frame.objects[1].blur, 2.25);
}

TEST(SdofTransitions, EasingAndTransitionInB) {
  EXPECT_EQ(ease(Easing::Linear, 0.3), 0.3);
  EXPECT_NEAR(ease(Easing::Smoothstep, 0.25), 3 * 0.0625 - 2 * 0.015625, kTight);  // 0.15625
  EXPECT_EQ(ease(Easing::Smoothstep, 0.5), 0.5);
  EXPECT_EQ(ease(Easing::Linear, 2.0), 1.0);
  const Transition linear{2.0, Easing::Linear};
  EXPECT_EQ(transition_blur(10.0, 0.0, 0.0, linear), 10.0);
  EXPECT_NEAR(transition_blur(10.0, 0.0, 0.5, linear), 7.5, kTight);
  EXPECT_EQ(transition_blur(0.1, 0.3, 2.0, linear), 0.3);  // exactly the new value at the end
  EXPECT_EQ(transition_blur(0.1, 0.3, 5.0, linear), 0.3);
}

TEST(SdofTransitions, AutofocusTakesEveryBlurToZeroAfterTheTimeout) {
  const Autofocus af{3.0, 1.0, Easing::Linear};
  EXPECT_EQ(autofocus_factor(0.0, af), 1.0);
  EXPECT_EQ(autofocus_factor(2.99, af), 1.0);
  EXPECT_NEAR(autofocus_factor(3.25, af), 0.75, kTight);
  EXPECT_EQ(autofocus_factor(4.0, af), 0.0);
  EXPECT_EQ(autofocus_factor(3.0, Autofocus{3.0, 0.0, Easing::Linear}), 0.0);
}

TEST(SdofTransitions, SceneAnimatesBlurNotRelevance) {
  // Relevance 0.6 -> 0.4 across t = 0.5: in r the half-way display would be r = 0.5, sharp; in b
  // it is half-way between 0 and blur(0.4) = 2 + 0.2 * 14 = 4.8, i.e. 2.4.
  json j = scene_with_relevances({0.4, 1.0});
  j["blur"] = {{"threshold", 0.5}, {"step", 2.0}, {"max", 16.0}};
  j["transition"] = {{"from", {0.6, 1.0}}, {"duration_s", 2.0}, {"easing", "linear"}};
  j["time_s"] = 1.0;
  SdofScene s = load(j);
  EXPECT_NEAR(s.frame.objects[0].blur, 2.4, kTight);
  EXPECT_EQ(s.frame.objects[1].blur, 0.0);
  // From another field set: the steeper function {max 30} before.
  j["transition"]["from"] = {{"blur", {{"threshold", 0.5}, {"step", 2.0}, {"max", 30.0}}}};
  s = load(j);
  EXPECT_NEAR(s.frame.objects[0].blur, (2 + 0.2 * 28 + 4.8) / 2, kTight);
  // Auto focus at t = 1 s past a 0.5 s timeout with a 1 s linear fade: half the blur left.
  j.erase("transition");
  j["autofocus"] = {{"timeout_s", 0.5}, {"duration_s", 1.0}, {"easing", "linear"}};
  s = load(j);
  EXPECT_NEAR(s.frame.objects[0].blur, 4.8 * 0.5, kTight);
}

TEST(SdofBlurFunction, BadInputNamesTheField) {
  auto expect_error = [](const json& j, const std::string& field) {
    const std::string e = error_of(j);
    EXPECT_NE(e.find("test.json"), std::string::npos) << e;
    EXPECT_NE(e.find(field), std::string::npos) << "expected " << field << " in: " << e;
  };
  expect_error(scene_with_relevances({0.5, 1.2}), "objects[1].relevance");
  json j = scene_with_relevances({0.5});
  j["blur"] = {{"threshold", 0.0}};
  expect_error(j, "blur.threshold");
  j["blur"] = {{"threshold", 1.5}};
  expect_error(j, "blur.threshold");
  j["blur"] = {{"step", -1.0}};
  expect_error(j, "blur.step");
  j["blur"] = {{"step", 4.0}, {"max", 3.0}};
  expect_error(j, "blur.max");
  j["blur"] = {{"max", 16.0}, {"max_limit", 8.0}};
  expect_error(j, "blur.max_limit");
  j["blur"] = -2.0;
  expect_error(j, "blur");
  j.erase("blur");
  j["transition"] = {{"from", {0.5, 0.5}}};
  expect_error(j, "transition.from");
  j["transition"] = {{"from", {0.5}}, {"duration_s", 0.0}};
  expect_error(j, "transition.duration_s");
}

// An application that returns an object with r outside [0, 1]: the loader's own check.
Frame build_out_of_range(const Scene& scene, int) {
  Frame f;
  f.width = scene.width;
  f.height = scene.height;
  f.objects.resize(3);
  f.objects[2].relevance = -0.25;
  f.objects[2].name = "negative";
  return f;
}
FCV_SDOF_APPLICATION(blur_function_test_out_of_range, "test-out-of-range", build_out_of_range);

TEST(SdofBlurFunction, LoaderChecksEveryApplicationsRelevances) {
  const json j = {{"technique", "sdof"}, {"dataset", "shapes"}, {"application", "test-out-of-range"}, {"image", {8, 8}}};
  const std::string e = error_of(j);
  EXPECT_NE(e.find("test.json: objects[2].relevance"), std::string::npos) << e;
  EXPECT_NE(e.find("negative"), std::string::npos) << e;
}

}  // namespace fcv::sdof::blur_function_test
