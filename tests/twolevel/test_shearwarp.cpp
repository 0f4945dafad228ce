// The shear-warp variant against the reference ray caster (issue "Two-level and contour
// rendering, accelerated"): every local and global mode on random scenes and views away
// from 45 degrees, the per-pixel object order, clipping by the end mark, thread counts.
//
// PSNR bounds (dB, against the reference, 96x96 images of ~48^3 random fields, views within
// 25 degrees of a principal axis). Every image must beat the reference moved by one pixel
// (test_shearwarp_util.h: nearest-voxel projection moves a voxel by at most 0.4 pixel here),
// the bound that makes each test reject a broken image; blank and recoloured images are
// checked to fall below it (negative controls). kPsnrBound adds a floor per mode: measured
// values minus 2-5 dB (measured, not derived: shear-warp also shades with 12-bit gradient
// directions, so modes that pick one sample, MIP, LMIP, surface and contours, lose more than
// the integrating DVR and x-ray); it only matters where the one-pixel bound is lower (DVR
// images with wide flat regions), and guards against a uniform loss of accuracy there.
#include "tests/twolevel/test_shearwarp_util.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <map>

namespace fcv {
namespace {

using nlohmann::json;
using test::ShearWarpPair;

constexpr int kImage = 96;
const std::map<std::string, double> kPsnrBound = {{"dvr", 35}, {"mip", 27}, {"surface", 29},
                                                  {"xray", 45}, {"contour", 25}, {"lmip", 27}};

Image reference_image(const ShearWarpPair& p, const Camera& camera) { return p.reference->render(camera, 0); }

bool identical(const Image& a, const Image& b) {
  return a.width == b.width && a.height == b.height &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

// One local mode for all objects in turn, on random fields and labels, with random views.
// Contour-only images are one-pixel lines on black: PSNR scores a line moved by a fraction of a
// pixel (shear-warp's rounding, with the 12-bit gradient directions raised to the power n = 4
// of eq. 3.1) like one moved by a whole pixel (measured: 27.9-29.2 dB against 26.3-29.6 for
// the reference moved one pixel), so their control is the reference moved two pixels (23-26 dB).
TEST(ShearWarpModes, EveryLocalModeAgainstTheReference) {
  std::mt19937 rng(7);
  for (int scene = 0; scene < 2; ++scene) {
    auto volume = test::random_field({48, 44, 40}, rng);
    const LabelVolume labels = test::random_labels(volume->grid, rng, 3);
    for (const auto& [mode, bound] : kPsnrBound) {
      json objects = json::array();
      for (int l = 1; l <= 3; ++l) objects.push_back({{"label", l}, {"mode", mode}});
      const json fields = {{"objects", objects}, {"global", mode == "mip" ? "mip" : "dvr"}};
      ShearWarpPair p(fields, volume, labels);
      for (int view = 0; view < 2; ++view) {
        const Camera camera(test::random_view(rng), volume->grid.bounding_radius(), kImage, kImage);
        test::expect_psnr_above_controls(reference_image(p, camera), p.shear_warp(camera), bound,
                                         mode + ", azimuth " + std::to_string(camera.spec().azimuth_deg) +
                                             ", elevation " + std::to_string(camera.spec().elevation_deg),
                                         mode == "contour" ? 2 : 1);
      }
    }
  }
}

// Random objects in random local modes, both global modes, parallel and perspective views.
// Global MIP ("MIP of MIP") is defined only over objects that are maxima of one quantity
// (twolevel_scene.cpp): its scenes draw mip and lmip objects.
TEST(ShearWarpModes, MixedObjectsBothGlobalModesAndProjections) {
  std::mt19937 rng(11);
  const std::vector<std::string> modes = {"dvr", "mip", "surface", "xray", "contour", "lmip"};
  const std::vector<std::string> mip_modes = {"mip", "lmip"};
  std::uniform_int_distribution<int> pick(0, int(modes.size()) - 1);
  std::uniform_real_distribution<double> opacity(0.4, 1.0);
  for (int scene = 0; scene < 6; ++scene) {
    auto volume = test::random_field({44, 48, 40}, rng);
    const LabelVolume labels = test::random_labels(volume->grid, rng, 3);
    const bool global_mip = scene % 3 == 2;
    json objects = json::array();
    double bound = 100;
    for (int l = 1; l <= 3; ++l) {
      const int n = pick(rng);
      const std::string mode = global_mip ? mip_modes[std::size_t(n) % 2] : modes[std::size_t(n)];
      objects.push_back({{"label", l}, {"mode", mode}, {"opacity", opacity(rng)}});
      bound = std::min(bound, kPsnrBound.at(mode));
    }
    const Projection projection = scene % 2 ? Projection::Perspective : Projection::Orthographic;
    ShearWarpPair p({{"objects", objects}, {"global", global_mip ? "mip" : "dvr"}}, volume, labels);
    const Camera camera(test::random_view(rng, 25, projection), volume->grid.bounding_radius(), kImage, kImage);
    const double perspective_allowance = projection == Projection::Perspective ? 2 : 0;
    test::expect_psnr_above_controls(reference_image(p, camera), p.shear_warp(camera), bound - perspective_allowance,
                      objects.dump() + (global_mip ? " global mip" : " global dvr") +
                          (projection == Projection::Perspective ? " perspective" : " parallel"));
  }
}

// Transfer functions, modulation and object opacity on a DVR scene with anisotropic spacing.
TEST(ShearWarpModes, DvrWithModulationAndAnisotropicSpacing) {
  std::mt19937 rng(5);
  auto base = test::random_field({40, 36, 30}, rng);
  auto volume = test::make_volume({40, 36, 30}, [&](const Eigen::Vector3d&) { return 0.0; }, {1.0, 1.0, 1.6});
  volume->values = base->values;
  volume->update_range();
  const LabelVolume labels = test::random_labels(volume->grid, rng, 2);
  const json tf = {{"points", {{0.0, 1, 0.8, 0.6, 0.0}, {0.3, 1, 0.5, 0.2, 0.05}, {1.0, 0.9, 0.9, 1.0, 0.4}}}};
  const json objects = json::array({{{"label", 1}, {"mode", "dvr"}, {"tf", tf}, {"opacity", 0.7},
                                     {"modulate", {{"by", "gradient"}, {"range", {0.0, 0.3}}}}},
                                    {{"label", 2}, {"mode", "dvr"}, {"modulate", {{"by", "distance"}, {"to", 1}}}}});
  ShearWarpPair p({{"objects", objects}}, volume, labels);
  for (int view = 0; view < 3; ++view) {
    const Camera camera(test::random_view(rng), volume->grid.bounding_radius(), kImage, kImage);
    test::expect_psnr_above_controls(reference_image(p, camera), p.shear_warp(camera), kPsnrBound.at("dvr"),
                      "dvr with modulation, view " + std::to_string(view));
  }
}

// Contour compositing options (thesis §3.2) as a local mode.
TEST(ShearWarpModes, ContourCompositingOptions) {
  std::mt19937 rng(3);
  auto volume = test::random_field({44, 44, 44}, rng);
  const LabelVolume labels = test::random_labels(volume->grid, rng, 2);
  for (const json& contour : {json{{"compositing", "mip-depth"}}, json{{"compositing", "lmip"}},
                              json{{"compositing", "blend"}}, json{{"compositing", "blend"}, {"blend_opacity", "surfaceness"}},
                              json{{"compositing", "mip"}, {"level_lines", {{"axis", "z"}, {"every", 8}, {"thickness", 2}}}}}) {
    const json objects = json::array({{{"label", 1}, {"mode", "contour"}, {"contour", contour}},
                                      {{"label", 2}, {"mode", "contour"}, {"contour", contour}}});
    ShearWarpPair p({{"objects", objects}}, volume, labels);
    const Camera camera(test::random_view(rng), volume->grid.bounding_radius(), kImage, kImage);
    test::expect_psnr_above_controls(reference_image(p, camera), p.shear_warp(camera), kPsnrBound.at("contour"), contour.dump());
  }
}

// The order in which a ray meets objects: its drawn segments' styles with repeats in a row
// merged. (A repeat is the same object left and re-entered through undrawn space: the
// reference walks every cell a ray touches, shear-warp one voxel per slice, so a ray grazing a
// concave corner may leave the object for one and not the other.)
std::vector<int> objects_met(const std::vector<int>& styles) {
  std::vector<int> out;
  for (int s : styles)
    if (out.empty() || out.back() != s) out.push_back(s);
  return out;
}

// The local/global buffer rule keeps the reference's segment order: for opaque surfaces with
// every member voxel on the surface (iso below all values), the styles flushed into a base-plane
// pixel are the drawn segments of the ray through it, in ray order. Checked where the pixel's
// 3x3 base-plane neighbourhood agrees (away from object boundaries, where nearest-voxel
// projection and the reference's exact segments may differ by a pixel).
TEST(ShearWarpOrder, PerPixelObjectOrderEqualsReferenceSegments) {
  std::mt19937 rng(19);
  for (int scene = 0; scene < 3; ++scene) {
    auto volume = test::random_field({40, 40, 40}, rng);
    const LabelVolume labels = test::random_labels(volume->grid, rng, 4);
    json objects = json::array();
    for (int l = 1; l <= 4; ++l) objects.push_back({{"label", l}, {"mode", "surface"}, {"iso", -1.0}, {"opacity", 1.0}});
    ShearWarpPair p({{"objects", objects}}, volume, labels);
    const Camera camera(test::random_view(rng), volume->grid.bounding_radius(), 64, 64);
    shearwarp::ShearWarpOptions options;
    options.record_order = true;
    shearwarp::ShearWarpRenderer renderer(*p.bound, *p.lists, options);
    renderer.render(camera, 0);
    const auto& f = renderer.factorization();
    const auto& order = renderer.order();
    int checked = 0, multi = 0;
    for (int y = 0; y < camera.height(); ++y)
      for (int x = 0; x < camera.width(); ++x) {
        const Eigen::Vector2d b = f.base_position(x + 0.5, y + 0.5);
        const int bx = int(std::lround(b.x())), by = int(std::lround(b.y()));
        if (bx < 1 || by < 1 || bx >= f.width - 1 || by >= f.height - 1) continue;
        const auto& here = order[std::size_t(by) * std::size_t(f.width) + std::size_t(bx)];
        bool uniform = true;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
            uniform = uniform && order[std::size_t(by + dy) * std::size_t(f.width) + std::size_t(bx + dx)] == here;
        if (!uniform) continue;
        std::vector<int> expected;
        for (const Segment& s : p.reference->segments(camera.ray(x + 0.5, y + 0.5)))
          if (s.style >= 0) expected.push_back(s.style);
        EXPECT_EQ(objects_met(here), objects_met(expected)) << "pixel " << x << ", " << y;
        ++checked;
        multi += here.size() > 1;
      }
    EXPECT_GT(checked, camera.width() * camera.height() / 4);
    EXPECT_GT(multi, 20);  // rays crossing several objects (or one object twice) were checked
  }
}

// Clipping by the end mark equals lists built without the clipped voxels (their label
// removed), and a clipped part drawn in another style equals that part as its own object:
// both sides project the same voxels in the same order with the same classification, so the
// images are the same bit for bit. Negative control: the scene without the plane differs.
TEST(ShearWarpClipping, EndMarkEqualsRebuiltLists) {
  std::mt19937 rng(23);
  auto volume = test::random_field({40, 42, 38}, rng);
  const LabelVolume labels = test::random_labels(volume->grid, rng, 3);
  const Eigen::Vector3d point(20, 21, 19), normal = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  const json tf = {{"points", {{0.0, 1, 0.7, 0.5, 0.0}, {1.0, 1, 0.9, 0.8, 0.3}}}};
  json objects = json::array({{{"label", 1}, {"mode", "dvr"}, {"tf", tf}, {"opacity", 0.8}, {"color", {1, 0.5, 0.2}}},
                              {{"label", 2}, {"mode", "surface"}, {"iso", 0.3}, {"opacity", 0.6}, {"color", {0.2, 0.6, 1}}},
                              {{"label", 3}, {"mode", "mip"}, {"opacity", 0.5}}});
  const json plane = {{"point", {point.x(), point.y(), point.z()}}, {"normal", {normal.x(), normal.y(), normal.z()}},
                      {"objects", {1, 2}}};
  auto clipped = [&](std::uint16_t label, int i, int j, int k) {
    return (label == 1 || label == 2) && (Eigen::Vector3d(i, j, k) - point).dot(normal) > 0;
  };
  const Grid& g = volume->grid;

  // Dropped.
  json drop_plane = plane;
  drop_plane["clipped"] = "drop";
  ShearWarpPair by_mark({{"objects", objects}, {"clip_planes", json::array({drop_plane})}}, volume, labels);
  LabelVolume removed = labels;
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i)
        if (clipped(labels.at(i, j, k), i, j, k)) removed.labels[g.index(i, j, k)] = 0;
  ShearWarpPair rebuilt({{"objects", objects}}, volume, removed);
  ShearWarpPair unclipped({{"objects", objects}}, volume, labels);
  for (int view = 0; view < 3; ++view) {
    const Camera camera(test::random_view(rng), g.bounding_radius(), kImage, kImage);
    const Image a = by_mark.shear_warp(camera);
    EXPECT_TRUE(identical(rebuilt.shear_warp(camera), a)) << "dropped, view " << view;
    EXPECT_FALSE(identical(unclipped.shear_warp(camera), a)) << "dropped, view " << view << ": the plane cut nothing";
  }

  // Shown in another style: the clipped parts as objects 11 and 12 of that style.
  json shown_plane = plane;
  shown_plane["clipped"] = {{"mode", "xray"}, {"xray_scale", 0.05}};
  ShearWarpPair shown({{"objects", objects}, {"clip_planes", json::array({shown_plane})}}, volume, labels);
  LabelVolume relabelled = labels;
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i)
        if (clipped(labels.at(i, j, k), i, j, k)) relabelled.labels[g.index(i, j, k)] = std::uint16_t(10 + labels.at(i, j, k));
  json with_parts = objects;
  with_parts.push_back({{"label", 11}, {"mode", "xray"}, {"xray_scale", 0.05}, {"opacity", 0.8}, {"color", {1, 0.5, 0.2}}});
  with_parts.push_back({{"label", 12}, {"mode", "xray"}, {"xray_scale", 0.05}, {"opacity", 0.6}, {"color", {0.2, 0.6, 1}}});
  ShearWarpPair parts({{"objects", with_parts}}, volume, relabelled);
  for (int view = 0; view < 3; ++view) {
    const Camera camera(test::random_view(rng), g.bounding_radius(), kImage, kImage);
    const Image a = shown.shear_warp(camera);
    EXPECT_TRUE(identical(parts.shear_warp(camera), a)) << "shown, view " << view;
    EXPECT_FALSE(identical(unclipped.shear_warp(camera), a)) << "shown, view " << view << ": the plane cut nothing";
  }
}

// Bands of scanlines per thread: the same image for any thread count.
TEST(ShearWarpThreads, SameImageForOneTwoAndThreeThreads) {
  std::mt19937 rng(29);
  auto volume = test::random_field({40, 40, 40}, rng);
  const LabelVolume labels = test::random_labels(volume->grid, rng, 3);
  const json objects = json::array({{{"label", 1}, {"mode", "dvr"}}, {{"label", 2}, {"mode", "contour"}},
                                    {{"label", 3}, {"mode", "surface"}, {"opacity", 0.5}}});
  ShearWarpPair p({{"objects", objects}}, volume, labels);
  for (Projection projection : {Projection::Orthographic, Projection::Perspective}) {
    const Camera camera(test::random_view(rng, 25, projection), volume->grid.bounding_radius(), kImage, kImage);
    std::map<std::string, double> c1, c2;
    const Image one = p.shear_warp(camera, 1, {}, &c1);
    EXPECT_TRUE(identical(one, p.shear_warp(camera, 2, {}, &c2)));
    EXPECT_TRUE(identical(one, p.shear_warp(camera, 3)));
    EXPECT_EQ(c1.at("voxels_processed"), c2.at("voxels_processed"));
    EXPECT_GT(c1.at("voxels_processed"), 0);
    EXPECT_LE(c1.at("voxels_processed"), c1.at("voxels_stored"));
  }
}

// Early ray termination skips voxels behind opaque base-plane pixels and changes the image
// by no more than the remaining transparency.
TEST(ShearWarpTermination, SkipsVoxelsAndKeepsTheImage) {
  std::mt19937 rng(31);
  auto volume = test::random_field({48, 48, 48}, rng);
  const LabelVolume labels = test::uniform_labels(volume->grid);
  const json tf = {{"points", {{0.0, 1, 1, 1, 0.0}, {0.3, 1, 0.8, 0.6, 0.4}, {1.0, 1, 1, 1, 1.0}}}};
  ShearWarpPair p({{"objects", json::array({{{"label", 1}, {"mode", "dvr"}, {"tf", tf}}})}}, volume, labels);
  const Camera camera(test::random_view(rng), volume->grid.bounding_radius(), kImage, kImage);
  std::map<std::string, double> all, terminated;
  const Image full = p.shear_warp(camera, 0, {}, &all);
  shearwarp::ShearWarpOptions ert;
  ert.termination_opacity = 0.99;
  const Image early = p.shear_warp(camera, 0, ert, &terminated);
  EXPECT_LT(terminated.at("voxels_processed"), 0.9 * all.at("voxels_processed"));
  // What a terminated pixel leaves out is at most its remaining transparency times the
  // brightest shaded colour, ambient + diffuse + specular = 1.2 for a white transfer function.
  const PhongMaterial m;
  EXPECT_LE(compare_images(full, early).max_abs, (1 - ert.termination_opacity) * (m.ambient + m.diffuse + m.specular));
}

// The opaque pixel links only change how the voxels behind opaque pixels are passed over: the
// same voxels are projected, the image is bit for bit the same, fewer list entries are read;
// for parallel and perspective views, and for 1 and 2 threads.
TEST(ShearWarpTermination, OpaquePixelLinksKeepTheImageAndReadFewerVoxels) {
  std::mt19937 rng(37);
  auto volume = test::random_field({48, 48, 48}, rng);
  const LabelVolume labels = test::random_labels(volume->grid, rng, 3);
  const json tf = {{"points", {{0.0, 1, 1, 1, 0.0}, {0.2, 1, 0.8, 0.6, 0.6}, {1.0, 1, 1, 1, 1.0}}}};
  const json objects = json::array({{{"label", 1}, {"mode", "dvr"}, {"tf", tf}}, {{"label", 2}, {"mode", "surface"}},
                                    {{"label", 3}, {"mode", "dvr"}, {"tf", tf}, {"opacity", 0.7}}});
  ShearWarpPair p({{"objects", objects}}, volume, labels);
  for (Projection projection : {Projection::Orthographic, Projection::Perspective}) {
    CameraSpec spec = test::random_view(rng, 25, projection);
    spec.distance = 4;
    const Camera camera(spec, volume->grid.bounding_radius(), kImage, kImage);
    shearwarp::ShearWarpOptions plain, linked;
    plain.termination_opacity = linked.termination_opacity = 0.95;
    plain.skip_opaque_runs = false;
    std::map<std::string, double> c_plain, c_linked, c_two;
    const Image a = p.shear_warp(camera, 1, plain, &c_plain);
    const Image b = p.shear_warp(camera, 1, linked, &c_linked);
    EXPECT_TRUE(identical(a, b));
    EXPECT_TRUE(identical(b, p.shear_warp(camera, 2, linked, &c_two)));
    EXPECT_EQ(c_plain.at("voxels_processed"), c_linked.at("voxels_processed"));
    EXPECT_EQ(c_linked.at("voxels_visited"), c_two.at("voxels_visited"));
    EXPECT_EQ(c_plain.at("voxels_visited"), c_plain.at("voxels_stored"));
    EXPECT_LT(c_linked.at("voxels_visited"), 0.8 * c_plain.at("voxels_visited"));
    EXPECT_GE(c_linked.at("voxels_visited"), c_linked.at("voxels_processed"));
  }
}


// The volume boundary (Lacroute & Levoy §3: a voxel is a sample at its centre; the
// reconstructed field exists between the outermost centres, as the reference samples it within
// [0, dims - 1]). A constant volume, bright up to its faces, seen along an axis: the x-ray
// integral is (dims - 1) voxels long (the front and back slices stand for half a slice step
// each) and the image ends exactly where the reference's does. Before the convention was
// shared, shear-warp integrated dims slices (0.77 against 0.73 here) and its silhouette took a
// one-voxel bilinear ramp outside the reference's edge.
TEST(ShearWarpBoundary, AxisViewOfAConstantVolumeEqualsTheReference) {
  auto volume = test::make_volume({24, 20, 18}, [](const Eigen::Vector3d&) { return 1.0; });
  const LabelVolume labels = test::uniform_labels(volume->grid);
  const json objects = json::array({{{"label", 1}, {"mode", "xray"}, {"xray_scale", 1.0 / 30}}});
  ShearWarpPair p({{"objects", objects}}, volume, labels);
  CameraSpec spec;  // azimuth 0, elevation 0: along -x
  spec.azimuth_deg = 0;
  spec.elevation_deg = 0;
  const Camera camera(spec, volume->grid.bounding_radius(), 61, 53);
  const Image ref = reference_image(p, camera), sw = p.shear_warp(camera);
  int inside = 0, outside = 0;
  double worst = 0;
  for (int y = 0; y < camera.height(); ++y)
    for (int x = 0; x < camera.width(); ++x) {
      const float a = ref.at(x, y)[3], b = sw.at(x, y)[3];
      worst = std::max(worst, double(std::abs(a - b)));
      (a > 0 ? inside : outside) += 1;
      if (a > 0) {
        EXPECT_NEAR(a, 23.0 / 30, 1e-6) << x << ", " << y;
      }
    }
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(inside, 100);
  EXPECT_GT(outside, 100);
}

// The same volume as DVR, its faces seen nearly edge-on (azimuth 89: the worst neghip view
// before the fix) and at other views away from 45 degrees: what remains is the nearest-voxel
// rounding of each slice's shear (half a voxel, which moves a ray's chord through a face tilted
// by 1 degree by up to 0.5 / tan(1 degree) = 29 voxels, before Slice::outside_columns). Measured
// 42.3, 31.1, 42.0 and 46.0 dB (42.8, 27.2, 40.4 and 32.7 without Slice::outside_columns).
TEST(ShearWarpBoundary, FacesSeenEdgeOnAgainstTheReference) {
  auto volume = test::make_volume({32, 30, 28}, [](const Eigen::Vector3d& q) { return 0.8 + 0.2 * std::cos(0.3 * q.x()); });
  const LabelVolume labels = test::uniform_labels(volume->grid);
  const json tf = {{"points", json::array({json::array({0, 1, 0.9, 0.8, 0.04}), json::array({1, 1, 0.9, 0.8, 0.04})})}};
  const json objects = json::array({{{"label", 1}, {"mode", "dvr"}, {"tf", tf}}});
  ShearWarpPair p({{"objects", objects}}, volume, labels);
  struct View { double azimuth, elevation, bound; };
  for (const auto& [azimuth, elevation, bound] : std::vector<View>{{89, 0, 38}, {1, 2, 29}, {89, 20, 38}, {30, 10, 40}}) {
    CameraSpec spec;
    spec.azimuth_deg = azimuth;
    spec.elevation_deg = elevation;
    const Camera camera(spec, volume->grid.bounding_radius(), kImage, kImage);
    test::expect_psnr_above_controls(reference_image(p, camera), p.shear_warp(camera), bound,
                      "edge-on boundary, azimuth " + std::to_string(azimuth) + ", elevation " + std::to_string(elevation));
  }
}

}  // namespace
}  // namespace fcv
