// The SDOF frame (reference/sdof/sdof_frame.h, thesis §6.4.2): composition order, the layered
// premultiplied over of a sharp object onto a blurred one by hand, grown layers clipped at the
// frame border, the shapes application's determinism, and the reference variant's frame
// bit-identical at 1 and 2 threads.
#include "core/registry.h"
#include "reference/sdof/box_filter.h"
#include "reference/sdof/sdof_frame.h"
#include "reference/sdof/sdof_scene.h"

#include <gtest/gtest.h>

namespace fcv::sdof::frame_test {

using nlohmann::json;

constexpr double kFloat = 1e-6;

Object uniform_object(int x0, int y0, int w, int h, const std::array<float, 4>& premultiplied, double blur) {
  Object o;
  o.x0 = x0;
  o.y0 = y0;
  o.blur = blur;
  o.layer = Image(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) std::copy(premultiplied.begin(), premultiplied.end(), o.layer.at(x, y));
  return o;
}

const BoxBlur kReferenceBlur = [](Image& canvas, double b) { box_blur_reference(canvas, b); };

TEST(SdofFrame, CompositionOrderIsDecreasingBlurTiesInApplicationOrder) {
  Frame f;
  for (double b : {0.0, 3.0, 3.0, 7.0, 0.0}) f.objects.push_back(uniform_object(0, 0, 1, 1, {0, 0, 0, 0}, b));
  EXPECT_EQ(composition_order(f), (std::vector<std::size_t>{3, 1, 2, 0, 4}));
  // a backdrop (the page, the board) goes first whatever its blur: drawn after the blurred
  // context it would cover it
  f.objects[4].background = true;
  EXPECT_EQ(composition_order(f), (std::vector<std::size_t>{4, 3, 1, 2, 0}));
}

TEST(SdofFrame, SharpObjectOverBlurredOneByHand) {
  // The blurred context: a 7 x 7 frame-filling green layer (0, 0.4, 0, 0.4), b = 3; the sharp
  // object: one red pixel (0.5, 0, 0, 0.5) at (3, 3), listed first by the application. The
  // blurred layer is drawn first whatever the application's order: at (3, 3) the blur of a
  // uniform interior is the same colour, then red over it: (0.5, 0.4 * 0.5, 0, 0.5 + 0.4 * 0.5).
  // (The other order would give (0.3, 0.4, 0, 0.7).) At the corner (0, 0) the blur keeps
  // (2/3)^2 of the green (zero outside the frame).
  Frame f;
  f.width = 7;
  f.height = 7;
  f.objects.push_back(uniform_object(3, 3, 1, 1, {0.5f, 0, 0, 0.5f}, 0.0));
  f.objects.push_back(uniform_object(0, 0, 7, 7, {0, 0.4f, 0, 0.4f}, 3.0));
  const Image img = compose_frame(f, kReferenceBlur);
  EXPECT_NEAR(img.at(3, 3)[0], 0.5, kFloat);
  EXPECT_NEAR(img.at(3, 3)[1], 0.2, kFloat);
  EXPECT_NEAR(img.at(3, 3)[2], 0.0, kFloat);
  EXPECT_NEAR(img.at(3, 3)[3], 0.7, kFloat);
  EXPECT_NEAR(img.at(0, 0)[1], 0.4 * 4.0 / 9.0, kFloat);
  EXPECT_NEAR(img.at(3, 0)[3], 0.4 * 2.0 / 3.0, kFloat);
  EXPECT_NEAR(img.at(2, 3)[1], 0.4, kFloat);
}

TEST(SdofFrame, GrownLayerIsClippedToTheFrame) {
  // A 5 x 4 layer at (-3, 2) in a 10 x 8 frame, grown by 2: frame columns [-5, 4) and rows
  // [0, 8) -> [0, 4) x [0, 8); its pixel (3, 0) lands at frame (0, 2) = canvas (0, 2).
  Object o = uniform_object(-3, 2, 5, 4, {0, 0, 0, 0}, 3.0);
  o.layer.at(3, 0)[0] = 0.75f;
  o.layer.at(4, 3)[3] = 0.25f;
  const Canvas c = grown_layer(o, 10, 8, 2);
  EXPECT_EQ(c.x0, 0);
  EXPECT_EQ(c.y0, 0);
  EXPECT_EQ(c.image.width, 4);
  EXPECT_EQ(c.image.height, 8);
  EXPECT_EQ(c.image.at(0, 2)[0], 0.75f);
  EXPECT_EQ(c.image.at(1, 5)[3], 0.25f);
  double sum = 0;
  for (float v : c.image.pixels) sum += v;
  EXPECT_EQ(sum, 1.0);  // nothing else: the grown border is zero
  // Entirely outside: an empty canvas, and compose_frame skips it.
  const Canvas none = grown_layer(uniform_object(20, 0, 3, 3, {1, 1, 1, 1}, 0.0), 10, 8, 1);
  EXPECT_EQ(none.image.width * none.image.height, 0);
}

TEST(SdofFrame, SharpObjectIsCopiedExactly) {
  Frame f;
  f.width = 6;
  f.height = 5;
  Object o = uniform_object(4, -1, 3, 3, {0.1f, 0.2f, 0.3f, 0.6f}, 0.0);
  f.objects.push_back(o);
  const Image img = compose_frame(f, kReferenceBlur);
  EXPECT_EQ(img.at(4, 0)[2], 0.3f);
  EXPECT_EQ(img.at(5, 1)[3], 0.6f);
  EXPECT_EQ(img.at(3, 1)[3], 0.0f);
  EXPECT_EQ(img.at(5, 2)[3], 0.0f);
}

TEST(SdofFrame, BlurSpillByHand) {
  // One opaque pixel at (4, 4) blurred by b = 3 spreads 1/9 onto each of its 3 x 3 block: 8/9 of
  // it leaves its footprint; a sharp neighbour covering (5, 4) and (6, 4) receives 1/9, one over
  // the pixel itself nothing (that alpha did not leave the object).
  Frame f;
  f.width = 9;
  f.height = 9;
  f.objects.push_back(uniform_object(4, 4, 1, 1, {1, 1, 1, 1}, 3.0));
  f.objects.push_back(uniform_object(5, 4, 2, 1, {0, 0, 1, 1}, 0.0));
  f.objects.push_back(uniform_object(4, 4, 1, 1, {0, 1, 0, 1}, 0.0));  // on its own pixel: not a neighbour's
  const std::vector<int> footprint = footprint_counts(f);
  EXPECT_EQ(footprint[4 * 9 + 4], 2);
  EXPECT_EQ(footprint[4 * 9 + 5], 1);
  EXPECT_EQ(footprint[4 * 9 + 3], 0);
  BlurSpill spill;
  int inspected = 0;
  compose_frame(f, kReferenceBlur, [&](std::size_t i, const Canvas& sharp, const Canvas& blurred) {
    EXPECT_EQ(i, 0u);
    ++inspected;
    spill = blur_spill(sharp, blurred, footprint, f.width);
  });
  EXPECT_EQ(inspected, 1);  // the sharp object is not inspected
  EXPECT_NEAR(spill.own_mass, 1.0, kFloat);
  EXPECT_NEAR(spill.outside_mass, 8.0 / 9.0, kFloat);
  EXPECT_NEAR(spill.neighbour_mass, 1.0 / 9.0, kFloat);
}

json shapes_scene(int seed) {
  return {{"technique", "sdof"}, {"dataset", "shapes"}, {"application", "shapes"}, {"image", {120, 90}}, {"count", 25},
          {"levels", 5},         {"seed", seed},        {"backdrop", {{"relevance", 0.1}}},
          {"blur", {{"threshold", 0.7}, {"step", 1.7}, {"max", 13.3}}},
          {"objects", {{{"shape", "disc"}, {"at", {118, 45}}, {"size", {30}}, {"blur", 200}}}}};
}

RenderOutput render_reference(const json& scene, int threads) {
  auto v = VariantRegistry::find("sdof", "reference").create();
  v->prepare(Scene::parse(scene, "frame.json"), RenderSettings{threads});
  return v->render();
}

TEST(SdofFrame, ShapesAreDeterministicFromTheSeed) {
  const SdofScene a = load_sdof_scene(Scene::parse(shapes_scene(4), "a.json"), 1);
  const SdofScene b = load_sdof_scene(Scene::parse(shapes_scene(4), "b.json"), 2);
  const SdofScene c = load_sdof_scene(Scene::parse(shapes_scene(5), "c.json"), 1);
  ASSERT_EQ(a.frame.objects.size(), 27u);  // backdrop, 25 random, 1 explicit
  EXPECT_EQ(a.frame.objects[0].name, "backdrop");
  bool some_differ = false;
  for (std::size_t i = 0; i < a.frame.objects.size(); ++i) {
    EXPECT_EQ(a.frame.objects[i].layer.pixels, b.frame.objects[i].layer.pixels) << i;
    EXPECT_EQ(a.frame.objects[i].relevance, b.frame.objects[i].relevance) << i;
    some_differ = some_differ || a.frame.objects[i].x0 != c.frame.objects[i].x0 || a.frame.objects[i].relevance != c.frame.objects[i].relevance;
  }
  EXPECT_TRUE(some_differ);
}

TEST(SdofFrame, ReferenceIsBitIdenticalAtOneAndTwoThreads) {
  const RenderOutput one = render_reference(shapes_scene(4), 1), two = render_reference(shapes_scene(4), 2);
  ASSERT_EQ(one.image.width, 120);
  EXPECT_EQ(one.image.pixels, two.image.pixels);
  EXPECT_EQ(one.counters.at("objects"), 27);
  EXPECT_EQ(one.counters.at("max_blur"), 200);
  EXPECT_GT(one.counters.at("blurred_pixels"), 120 * 90);  // the backdrop alone is the whole frame
  EXPECT_GT(one.counters.at("spill_outside_fraction"), 0.0);  // the b = 200 disc spreads over the frame
  EXPECT_LT(one.counters.at("spill_outside_fraction"), 1.0);
  // Negative control: another seed gives another frame.
  EXPECT_NE(one.image.pixels, render_reference(shapes_scene(5), 1).image.pixels);
}

}  // namespace fcv::sdof::frame_test
