// The compact voxel lists and their renderer (accelerated/twolevel/compact_lists.h,
// compact_shear_warp.h) against the 32-byte lists' renderer (shear_warp.h), whose images they
// must reproduce bit for bit (only the layout changed): fresh random scenes (random small
// volumes, labels, every local mode and contour compositing, both global modes, opacity
// modulation, invisible objects, clipping planes that drop or restyle, parallel and perspective
// views, with and without early ray termination and opaque-pixel links), voxel-colour objects,
// and bundled scenes through the registered variants; the same image for 1 and 2 threads; and
// the layout's own invariants (the same voxels, spans that cover them, palette coding).
#include "accelerated/twolevel/compact_shear_warp.h"
#include "reference/twolevel/voxel_objects.h"
#include "tests/twolevel/test_shearwarp_util.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>

namespace fcv {
namespace {

using nlohmann::json;

bool same_image(const Image& a, const Image& b) {
  return a.width == b.width && a.height == b.height &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

// A scene bound once, with both layouts of its lists.
struct BothLayouts {
  std::unique_ptr<BoundScene> bound;
  std::unique_ptr<shearwarp::VoxelLists> lists;
  std::unique_ptr<shearwarp::CompactLists> compact;

  BothLayouts(const json& fields, std::shared_ptr<const Volume> volume, const LabelVolume& labels, int threads = 1) {
    const Scene scene = test::inline_scene(fields);
    bound = std::make_unique<BoundScene>(
        bind_scene(parse_twolevel_scene(scene, LocalMode::Dvr), volume, labels, scene.file.string(), threads));
    lists = std::make_unique<shearwarp::VoxelLists>(*bound, threads);
    compact = std::make_unique<shearwarp::CompactLists>(*bound, *lists, threads);
  }
  explicit BothLayouts(std::unique_ptr<BoundScene> b) : bound(std::move(b)) {
    lists = std::make_unique<shearwarp::VoxelLists>(*bound, 1);
    compact = std::make_unique<shearwarp::CompactLists>(*bound, *lists, 2);
  }
};

// Renders `camera` with both layouts and expects the same image and the same counts of voxels
// projected and looked at; and the compact renderer's image for 2 threads the same as for 1.
// Returns the voxels projected.
double expect_same_render(const BothLayouts& p, const Camera& camera, const shearwarp::ShearWarpOptions& options,
                          const std::string& what) {
  std::map<std::string, double> c_lists, c_compact, c_two;
  const Image expected = shearwarp::ShearWarpRenderer(*p.bound, *p.lists, options).render(camera, 1, &c_lists);
  shearwarp::CompactShearWarpRenderer renderer(*p.bound, *p.compact, options);
  const Image one = renderer.render(camera, 1, &c_compact);
  EXPECT_TRUE(same_image(expected, one)) << what << ": max difference " << compare_images(expected, one).max_abs;
  EXPECT_EQ(c_lists.at("voxels_processed"), c_compact.at("voxels_processed")) << what;
  EXPECT_EQ(c_lists.at("voxels_visited"), c_compact.at("voxels_visited")) << what;
  EXPECT_TRUE(same_image(one, renderer.render(camera, 2, &c_two))) << what << ": 2 threads";
  EXPECT_EQ(c_compact.at("voxels_visited"), c_two.at("voxels_visited")) << what << ": 2 threads";
  return c_compact.at("voxels_processed");
}

// A random object style of mode `mode` (scene JSON).
json random_object(int label, const std::string& mode, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  json o = {{"label", label}, {"mode", mode}, {"opacity", 0.4 + 0.6 * u(rng)}};
  if (mode == "dvr" && u(rng) < 0.5)
    o["tf"] = {{"points", {{0.0, 1, 0.8, 0.6, 0.0}, {0.25 + 0.3 * u(rng), 1, 0.5, 0.2, 0.1 + 0.5 * u(rng)}, {1.0, 0.9, 0.9, 1.0, 0.8}}}};
  if ((mode == "dvr" || mode == "mip") && u(rng) < 0.3) o["modulate"] = {{"by", "gradient"}, {"range", {0.0, 0.3}}};
  if (mode == "surface") o["iso"] = 0.2 + 0.3 * u(rng);
  if (mode == "lmip") o["lmip_threshold"] = 0.3 + 0.3 * u(rng);
  if (mode == "xray") o["xray_scale"] = 0.05;
  if (mode == "contour") {
    const std::vector<json> options = {json{{"compositing", "mip"}}, json{{"compositing", "mip-depth"}},
                                       json{{"compositing", "lmip"}}, json{{"compositing", "blend"}},
                                       json{{"compositing", "mip"}, {"level_lines", {{"axis", "z"}, {"every", 6}, {"thickness", 2}}}}};
    o["contour"] = options[std::size_t(rng() % options.size())];
  }
  if (u(rng) < 0.1) o["visible"] = false;
  return o;
}

// Fresh random scenes: both layouts give the same image bit for bit.
TEST(CompactShearWarp, RandomScenesGiveTheImageOfTheVoxelLists) {
  std::mt19937 rng(20261218);
  const std::vector<std::string> modes = {"dvr", "mip", "lmip", "surface", "xray", "contour"};
  std::uniform_int_distribution<int> size(18, 34), objects(1, 3);
  std::uniform_real_distribution<double> u(0, 1);
  int coded = 0, direct = 0, clipped = 0;
  for (int scene = 0; scene < 24; ++scene) {
    const std::array<int, 3> dims{size(rng), size(rng), size(rng)};
    auto volume = test::random_field(dims, rng);
    if (scene % 2 == 0) {  // 8-bit data: the classification is palette-coded unless modulated
      for (float& x : volume->values) x = std::round(std::clamp(x, 0.0f, 1.0f) * 255.0f) / 255.0f;
      volume->update_range();
    }
    const int count = objects(rng);
    const LabelVolume labels = test::random_labels(volume->grid, rng, count);
    const bool global_mip = scene % 4 == 3;
    json objs = json::array();
    for (int l = 1; l <= count; ++l)
      objs.push_back(random_object(l, global_mip ? (u(rng) < 0.5 ? "mip" : "lmip") : modes[rng() % modes.size()], rng));
    json fields = {{"objects", objs}, {"global", global_mip ? "mip" : "dvr"}};
    if (scene % 3 == 1) {
      const Eigen::Vector3d normal = Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized();
      json plane = {{"point", {dims[0] / 2.0, dims[1] / 2.0, dims[2] / 2.0}}, {"normal", {normal.x(), normal.y(), normal.z()}}};
      if (u(rng) < 0.5) plane["clipped"] = "drop";
      else plane["clipped"] = global_mip ? json{{"mode", "mip"}, {"opacity", 0.5}} : json{{"mode", "xray"}, {"xray_scale", 0.05}};
      fields["clip_planes"] = json::array({plane});
      ++clipped;
    }
    const BothLayouts p(fields, volume, labels);
    (p.compact->palette_coded() ? coded : direct) += 1;
    EXPECT_EQ(p.compact->stored() > 0, p.lists->stored() > 0);
    for (int view = 0; view < 3; ++view) {
      const Projection projection = view == 1 ? Projection::Perspective : Projection::Orthographic;
      CameraSpec spec = test::random_view(rng, 40, projection);
      if (projection == Projection::Perspective) spec.distance = 3 + 2 * u(rng);
      const Camera camera(spec, volume->grid.bounding_radius(), 64, 64);
      shearwarp::ShearWarpOptions options;
      if (view == 2) options.termination_opacity = 0.9;
      if (view == 2 && scene % 2) options.skip_opaque_runs = false;
      expect_same_render(p, camera, options, "scene " + std::to_string(scene) + " " + fields.dump() + ", view " +
                                                 std::to_string(view));
    }
  }
  EXPECT_GT(coded, 0);   // both classification layouts were tested
  EXPECT_GT(direct, 0);
  EXPECT_GT(clipped, 0);
}

// The warp by row intervals against the per-pixel warp: the same image bit for bit over many
// random parallel views (any direction, zoom, pan, image sizes) of random base planes, so that
// the rows' intervals are settled exactly at the silhouette.
TEST(CompactShearWarp, WarpByRowsEqualsThePerPixelWarp) {
  std::mt19937 rng(53);
  std::uniform_int_distribution<int> size(2, 40), image(8, 90);
  std::uniform_real_distribution<double> u(0, 1), angle(-180, 180);
  int drawn_images = 0;
  for (int n = 0; n < 300; ++n) {
    auto volume = test::make_volume({size(rng), size(rng), size(rng)}, [](const Eigen::Vector3d&) { return 0.0; },
                                    {0.5 + u(rng), 0.5 + u(rng), 0.5 + u(rng)});
    CameraSpec spec;
    spec.azimuth_deg = n % 10 == 0 ? 90.0 * (n % 4) : angle(rng);  // axis-aligned views too (rays parallel to slabs)
    spec.elevation_deg = n % 10 == 0 ? 0.0 : 0.5 * angle(rng);
    spec.zoom = 0.5 + 2 * u(rng);
    const Camera camera(spec, volume->grid.bounding_radius(), image(rng), image(rng));
    const shearwarp::Factorization f = shearwarp::factorize(camera, volume->grid);
    std::vector<float> base(std::size_t(f.width) * std::size_t(f.height) * 5);
    for (float& x : base) x = float(u(rng));
    const Image expected = shearwarp::warp_base_plane(f, camera, base.data(), 5, 1);
    const Image rows = shearwarp::warp_base_plane_by_rows(f, camera, base.data(), 5, 2);
    ASSERT_TRUE(same_image(expected, rows)) << "view " << n << ": azimuth " << spec.azimuth_deg << ", elevation "
                                            << spec.elevation_deg << ", max difference " << compare_images(expected, rows).max_abs;
    drawn_images += !same_image(expected, Image(expected.width, expected.height));
  }
  EXPECT_GT(drawn_images, 250);
}

// The quantized classification (classification_bits = 12): float data whose classification
// does not fit the palette as it is does fit it rounded; the image stays within
// kQuantizedImageBound of the float classification's (every channel), with and without early
// ray termination (quantized_image_bound), at 1 and 2 threads bit for bit. Negative control:
// the bound without termination rejects classifications rounded to 4 bits. 8-bit data fit the
// palette as they are: nothing is rounded.
TEST(CompactShearWarp, QuantizedClassificationWithinItsBound) {
  std::mt19937 rng(59);
  std::uniform_real_distribution<double> u(0, 1);
  double largest = 0, coarse_smallest = 1;
  for (int scene = 0; scene < 3; ++scene) {
    auto volume = test::random_field({45 + scene, 44, 42}, rng);  // more voxels than palette entries
    LabelVolume labels = test::uniform_labels(volume->grid);
    const LabelVolume inner = test::random_labels(volume->grid, rng, 1);
    for (std::size_t v = 0; v < labels.labels.size(); ++v) labels.labels[v] = std::uint16_t(1 + inner.labels[v]);
    const json tf = {{"points", {{0.0, 1, 0.8, 0.6, 0.0}, {0.3 + 0.2 * u(rng), 1, 0.5, 0.2, 0.2 + 0.6 * u(rng)}, {1.0, 0.9, 0.9, 1.0, 1.0}}}};
    json objects = json::array({{{"label", 1}, {"mode", "dvr"}, {"tf", tf}}, {{"label", 2}, {"mode", "dvr"}, {"opacity", 0.6}}});
    if (scene % 3 == 2) objects[1]["modulate"] = {{"by", "gradient"}, {"range", {0.0, 0.3}}};
    const Scene s = test::inline_scene({{"objects", objects}});
    const BoundScene bound = bind_scene(parse_twolevel_scene(s, LocalMode::Dvr), volume, labels, "test", 1);
    const shearwarp::VoxelLists lists(bound, 1);
    const shearwarp::CompactLists exact(bound, lists, 1), rounded(bound, lists, 1, shearwarp::kQuantizedClassificationBits),
        coarse(bound, lists, 1, 4);
    if (scene % 3 != 2) {  // no modulation: at most 4 (2^b - 1) + 1 classifications per style
      ASSERT_TRUE(rounded.palette_coded()) << "scene " << scene;
      EXPECT_LE(rounded.palette().size(), 2u * (4u * 4095u + 1u)) << "scene " << scene;
      EXPECT_TRUE(!exact.palette_coded() || exact.palette().size() > rounded.palette().size()) << "scene " << scene;
    }
    for (int view = 0; view < 2; ++view) {
      const Camera camera(test::random_view(rng, 40), volume->grid.bounding_radius(), 64, 64);
      shearwarp::ShearWarpOptions options;
      if (view == 1) options.termination_opacity = 0.99;
      const Image expected = shearwarp::CompactShearWarpRenderer(bound, exact, options).render(camera, 1);
      shearwarp::CompactShearWarpRenderer renderer(bound, rounded, options);
      const Image image = renderer.render(camera, 1);
      EXPECT_TRUE(same_image(image, renderer.render(camera, 2)));
      const double difference = compare_images(expected, image).max_abs;
      EXPECT_LE(difference, shearwarp::quantized_image_bound(options.termination_opacity, bound.scene.material))
          << "scene " << scene << ", view " << view;
      if (view == 1) continue;
      largest = std::max(largest, difference);
      coarse_smallest = std::min(coarse_smallest, compare_images(expected, shearwarp::CompactShearWarpRenderer(bound, coarse, options).render(camera, 1)).max_abs);
    }
  }
  EXPECT_LE(largest, shearwarp::kQuantizedImageBound);
  EXPECT_GT(coarse_smallest, shearwarp::kQuantizedImageBound);
  // 8-bit data: the classifications fit the palette as they are, and are not rounded.
  auto volume = test::random_field({30, 28, 26}, rng);
  for (float& x : volume->values) x = std::round(std::clamp(x, 0.0f, 1.0f) * 255.0f) / 255.0f;
  volume->update_range();
  const Scene s = test::inline_scene({{"objects", json::array({{{"label", 1}, {"mode", "dvr"}}})}});
  const BoundScene bound = bind_scene(parse_twolevel_scene(s, LocalMode::Dvr), volume, test::uniform_labels(volume->grid), "test", 1);
  const shearwarp::VoxelLists lists(bound, 1);
  const shearwarp::CompactLists rounded(bound, lists, 1, shearwarp::kQuantizedClassificationBits);
  EXPECT_TRUE(rounded.palette_coded());
  EXPECT_EQ(rounded.classification_bits(), 0);
  std::printf("quantized classification (%d bits): largest channel difference %.2e (bound %.2e); 4 bits: smallest %.2e\n",
              shearwarp::kQuantizedClassificationBits, largest, shearwarp::kQuantizedImageBound, coarse_smallest);
}

// Early ray termination over a dense opaque DVR scene: most voxels are passed over span-wise,
// with the same image and the same voxels looked at as the voxel lists' key search.
TEST(CompactShearWarp, OpaquePixelLinksPassOverTheSameVoxels) {
  std::mt19937 rng(41);
  auto volume = test::random_field({40, 36, 44}, rng);
  LabelVolume labels = test::uniform_labels(volume->grid);
  const LabelVolume inner = test::random_labels(volume->grid, rng, 2);
  for (std::size_t v = 0; v < labels.labels.size(); ++v) labels.labels[v] = std::uint16_t(1 + inner.labels[v]);
  const json tf = {{"points", {{0.0, 1, 1, 1, 0.0}, {0.2, 1, 0.8, 0.6, 0.6}, {1.0, 1, 1, 1, 1.0}}}};
  const json objects = json::array({{{"label", 1}, {"mode", "dvr"}, {"tf", tf}}, {{"label", 2}, {"mode", "surface"}},
                                    {{"label", 3}, {"mode", "dvr"}, {"tf", tf}, {"opacity", 0.7}}});
  const BothLayouts p({{"objects", objects}}, volume, labels);
  for (Projection projection : {Projection::Orthographic, Projection::Perspective}) {
    CameraSpec spec = test::random_view(rng, 25, projection);
    spec.distance = 4;
    const Camera camera(spec, volume->grid.bounding_radius(), 80, 80);
    shearwarp::ShearWarpOptions ert;
    ert.termination_opacity = 0.95;
    std::map<std::string, double> all, linked;
    shearwarp::CompactShearWarpRenderer(*p.bound, *p.compact).render(camera, 1, &all);
    shearwarp::CompactShearWarpRenderer(*p.bound, *p.compact, ert).render(camera, 1, &linked);
    EXPECT_LT(linked.at("voxels_visited"), 0.8 * all.at("voxels_visited"));  // the links pass over voxels
    EXPECT_GE(linked.at("voxels_visited"), linked.at("voxels_processed"));
    expect_same_render(p, camera, ert, projection == Projection::Perspective ? "perspective" : "parallel");
  }
}

// Voxel-colour objects (thesis §4.5) through the generic lists: the same image.
TEST(CompactShearWarp, VoxelColourObjects) {
  std::mt19937 rng(43);
  auto field = test::random_field({30, 26, 28}, rng);
  VoxelObjects o;
  o.grid = field->grid;
  const LabelVolume labels = test::random_labels(o.grid, rng, 3);
  o.labels = labels.labels;
  o.rgba.resize(o.labels.size());
  const double top = field->range[1];
  for (std::size_t v = 0; v < o.rgba.size(); ++v) {
    const float f = float(std::clamp(field->values[v] / top, 0.0, 1.0));
    o.rgba[v] = o.labels[v] ? Eigen::Vector4f(0.3f + 0.7f * f, 0.5f, 1.0f - f, f < 0.15f ? 0.0f : 0.5f * f)
                            : Eigen::Vector4f::Zero();
  }
  for (const auto& [label, n] : labels.histogram())
    if (label != 0) {
      ObjectStyle s;
      s.label = label;
      s.name = "object " + std::to_string(label);
      o.objects.push_back(s);
    }
  VoxelObjectScene s = voxel_object_scene(o);
  auto bound = std::make_unique<BoundScene>(
      bind_scene(std::move(s.scene), std::move(s.volume), std::move(s.labels), "test", 1, std::move(s.colours)));
  const BothLayouts p(std::move(bound));
  EXPECT_TRUE(p.compact->list(0).value.empty());  // voxel colours do not read the value
  for (int view = 0; view < 3; ++view) {
    const Camera camera(test::random_view(rng, 40, view == 1 ? Projection::Perspective : Projection::Orthographic),
                        o.grid.bounding_radius(), 56, 56);
    shearwarp::ShearWarpOptions options;
    if (view == 2) options.termination_opacity = 0.9;
    EXPECT_GT(expect_same_render(p, camera, options, "voxel colours, view " + std::to_string(view)), 0);
  }
}

// The layout itself: per axis the same voxels as the style runs of the voxel lists, in the same
// order, every span a row of consecutive columns, the palette holding each voxel's own floats.
TEST(CompactLists, SpansAndFieldsHoldTheVoxelsOfTheStyleRuns) {
  std::mt19937 rng(47);
  auto volume = test::random_field({26, 30, 22}, rng);
  for (float& x : volume->values) x = std::round(x * 255.0f) / 255.0f;
  volume->update_range();
  const LabelVolume labels = test::random_labels(volume->grid, rng, 3);
  const json objects = json::array({{{"label", 1}, {"mode", "dvr"}}, {{"label", 2}, {"mode", "mip"}},
                                    {{"label", 3}, {"mode", "dvr"}, {"opacity", 0.5}}});
  const json plane = {{"point", {13, 15, 11}}, {"normal", {0.6, 0.0, 0.8}}, {"clipped", "drop"}};
  const BothLayouts p({{"objects", objects}, {"clip_planes", json::array({plane})}}, volume, labels, 2);
  ASSERT_TRUE(p.compact->palette_coded());
  EXPECT_LE(p.compact->palette().size(), 3 * 256u);  // per style, at most one classification per 8-bit value
  for (int axis = 0; axis < 3; ++axis) {
    const shearwarp::RenderList& in = p.lists->list(axis);
    const shearwarp::CompactList& out = p.compact->list(axis);
    std::vector<const shearwarp::ListVoxel*> expected;
    std::vector<int> expected_style;
    for (const auto& e : in.entries)
      for (const auto& run : e.runs)
        for (std::uint32_t n = run.begin; n < run.end; ++n) expected.push_back(&in.voxels[n]), expected_style.push_back(run.style);
    ASSERT_EQ(out.voxel_count(), expected.size()) << "axis " << axis;
    ASSERT_FALSE(out.value.empty());  // the mip object reads values
    std::size_t n = 0, spans = 0;
    for (const auto& e : out.entries)
      for (std::uint32_t r = e.run_begin; r < e.run_end; ++r)
        for (std::uint32_t s = out.runs[r].span_begin; s < out.runs[r].span_end; ++s, ++spans) {
          ASSERT_EQ(out.spans[s].first, n);
          ASSERT_GT(out.span_length(s), 0u);
          for (std::uint32_t i = 0; i < out.span_length(s); ++i, ++n) {
            const shearwarp::ListVoxel& v = *expected[n];
            ASSERT_EQ(out.runs[r].style, expected_style[n]);
            ASSERT_EQ(v.row, out.spans[s].row);
            ASSERT_EQ(v.column, out.spans[s].column + i);
            ASSERT_EQ(v.normal, out.voxels[n].normal);
            ASSERT_EQ(v.value, out.value[n]);
            ASSERT_EQ(v.run_before, out.voxels[n].run_before);
            ASSERT_EQ(v.run_after, out.voxels[n].run_after);
            ASSERT_EQ(0, std::memcmp(v.sample.data(), p.compact->palette()[out.voxels[n].code].data(), sizeof(v.sample)));
          }
        }
    EXPECT_EQ(n, expected.size());
    EXPECT_EQ(spans + 1, out.spans.size());
    EXPECT_LT(2 * spans, n) << "axis " << axis << ": spans of a random blob hold more than 2 voxels on average";
  }
  // The voxels of the clipped part are not stored: fewer than the lists hold.
  EXPECT_LT(p.compact->stored(), p.lists->stored());
  EXPECT_LT(3 * p.compact->bytes(), p.lists->bytes());
}

// Bundled scenes through the registered variants at a small size: shearwarp-compact(-ert) gives
// the image of shearwarp(-ert), at 1 and 2 threads, and smaller lists.
TEST(CompactShearWarp, BundledScenesThroughTheVariants) {
  for (const char* name : {"neghip.json"}) {
    Scene scene = Scene::load(std::filesystem::path(FCV_SOURCE_ROOT) / "scenes" / "twolevel" / name);
    scene.width = scene.height = 64;
    for (const auto& [plain, compact] : {std::pair{"shearwarp", "shearwarp-compact"}, std::pair{"shearwarp-ert", "shearwarp-compact-ert"}}) {
      auto a = VariantRegistry::find("twolevel", plain).create();
      a->prepare(scene, RenderSettings{1});
      const Image expected = a->render().image;
      for (int threads : {1, 2}) {
        auto b = VariantRegistry::find("twolevel", compact).create();
        b->prepare(scene, RenderSettings{threads});
        EXPECT_TRUE(same_image(expected, b->render().image)) << name << ", " << compact << ", " << threads << " thread(s)";
        EXPECT_LT(2 * b->model_bytes(), a->model_bytes()) << name;
      }
    }
  }
}

}  // namespace
}  // namespace fcv
