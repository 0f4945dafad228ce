// The flow mappings (reference/flowfc/mappings.h; thesis §4.4.1-4.4.2, §4.5) and the modes that
// show them: the gradient window and colour by hand, triplet and quintuplet iso-values and
// opacities by hand for both modes and both spacings, the gradient and the iso voxels of linear
// fields (exactly the layer the rule says), the iso mix, bad "mappings" naming the field, the
// isosurface mode (reference against the analytic temperature; the fast variant against the
// reference; 1 and 2 threads bit for bit), the overlap rules of the composition on a hand-made
// case, and the render mode (reference against the fast variant, PSNR bound; threads).
#include "core/error.h"
#include "core/json_fields.h"
#include "core/metrics.h"
#include "core/registry.h"
#include "core/scene.h"
#include "reference/flowfc/flowfc_scene.h"
#include "reference/flowfc/mapping_compose.h"
#include "reference/flowfc/mappings.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

namespace fcv::test::mappings_test {

using nlohmann::json;
using namespace fcv::flowfc;

// ---- Gradient window and colour ----

TEST(FlowMappings, GradientOpacityByHand) {
  const GradientOpacity g{1.0, 3.0, 0.2, 0.8};
  EXPECT_DOUBLE_EQ(gradient_opacity(0.0, g), 0.2);   // below g_min: α_min
  EXPECT_DOUBLE_EQ(gradient_opacity(1.0, g), 0.2);
  EXPECT_DOUBLE_EQ(gradient_opacity(2.0, g), 0.5);   // halfway
  EXPECT_DOUBLE_EQ(gradient_opacity(2.5, g), 0.65);  // 0.2 + 0.6 * 0.75
  EXPECT_DOUBLE_EQ(gradient_opacity(9.0, g), 0.8);   // above g_max: α_max
  EXPECT_DOUBLE_EQ(gradient_opacity(std::nan(""), g), 0.2);
}

TEST(FlowMappings, GradientColourGreenYellowRed) {
  auto near = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (a - b).norm() < 1e-12; };
  EXPECT_TRUE(near(gradient_colour(0.0, 0, 4), {0, 1, 0}));    // small: green
  EXPECT_TRUE(near(gradient_colour(1.0, 0, 4), {0.5, 1, 0}));
  EXPECT_TRUE(near(gradient_colour(2.0, 0, 4), {1, 1, 0}));    // medium: yellow
  EXPECT_TRUE(near(gradient_colour(3.0, 0, 4), {1, 0.5, 0}));
  EXPECT_TRUE(near(gradient_colour(8.0, 0, 4), {1, 0, 0}));    // large: red
}

// ---- Stacks ----

TEST(FlowMappings, TripletReferenceInsideOnDoi) {
  // The thesis' DOI triplet: v_ref just below 1, v_diff = 0.25: 100%, 75%, 50% interest.
  const auto s = stack_surfaces(3, StackMode::ReferenceInside, StackSpacing::Equidistant, 0.99, 0.25, 0.6, 0.2, 0, 1, "t");
  ASSERT_EQ(s.size(), 3u);
  EXPECT_DOUBLE_EQ(s[0].value, 0.99);
  EXPECT_DOUBLE_EQ(s[1].value, 0.74);
  EXPECT_DOUBLE_EQ(s[2].value, 0.49);
  EXPECT_DOUBLE_EQ(s[0].alpha, 0.6);  // increasing inwards: α_1 < α_2 < α_ref
  EXPECT_NEAR(s[1].alpha, 0.4, 1e-15);
  EXPECT_NEAR(s[2].alpha, 0.2, 1e-15);
  EXPECT_EQ(s[0].colour, Eigen::Vector3d(1, 0, 0));  // reference red
  EXPECT_EQ(s[1].colour, Eigen::Vector3d(0, 1, 0));  // inner green
  EXPECT_EQ(s[2].colour, Eigen::Vector3d(0, 0, 1));  // outer blue
}

TEST(FlowMappings, TripletIntermediateEquidistantAndProportional) {
  const auto e = stack_surfaces(3, StackMode::IntermediateReference, StackSpacing::Equidistant, 4, 1.5, 0.7, 0.4, 0, 10, "t");
  ASSERT_EQ(e.size(), 3u);
  EXPECT_DOUBLE_EQ(e[0].value, 4);
  EXPECT_DOUBLE_EQ(e[1].value, 5.5);  // inner
  EXPECT_DOUBLE_EQ(e[2].value, 2.5);  // outer
  EXPECT_NEAR(e[1].alpha, 0.3, 1e-15);  // α_1 = α_2 = α_ref − α_diff
  EXPECT_NEAR(e[2].alpha, 0.3, 1e-15);
  EXPECT_EQ(e[1].colour, Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(e[2].colour, Eigen::Vector3d(0, 0, 1));
  // Proportional, f = 1/2 on [0, 10]: the outer halfway to the minimum, the inner halfway to the
  // maximum: (v_ref − v_1) / (v_ref − v_min) = (v_2 − v_ref) / (v_max − v_ref) = 1/2.
  const auto p = stack_surfaces(3, StackMode::IntermediateReference, StackSpacing::Proportional, 4, 0.5, 0.7, 0.4, 0, 10, "t");
  EXPECT_DOUBLE_EQ(p[1].value, 7);
  EXPECT_DOUBLE_EQ(p[2].value, 2);
}

TEST(FlowMappings, Quintuplets) {
  const auto r = stack_surfaces(5, StackMode::ReferenceInside, StackSpacing::Equidistant, 1, 0.2, 0.9, 0.2, 0, 1, "q");
  ASSERT_EQ(r.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(r[std::size_t(k)].value, 1 - 0.2 * k, 1e-15);
    EXPECT_NEAR(r[std::size_t(k)].alpha, 0.9 - 0.2 * k, 1e-15);
  }
  EXPECT_EQ(r[2].colour, Eigen::Vector3d(0, 1, 0));  // the middle one green, the outermost blue
  EXPECT_EQ(r[4].colour, Eigen::Vector3d(0, 0, 1));
  const auto i = stack_surfaces(5, StackMode::IntermediateReference, StackSpacing::Proportional, 2, 0.25, 0.8, 0.3, 0, 10, "q");
  ASSERT_EQ(i.size(), 5u);
  EXPECT_DOUBLE_EQ(i[1].value, 4);    // 2 + 0.25 * 8
  EXPECT_DOUBLE_EQ(i[2].value, 1.5);  // 2 − 0.25 * 2
  EXPECT_DOUBLE_EQ(i[3].value, 6);    // 2 + 2 * 0.25 * 8
  EXPECT_DOUBLE_EQ(i[4].value, 1);
  EXPECT_NEAR(i[3].alpha, 0.2, 1e-15);
  EXPECT_EQ(i[3].colour, Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(i[4].colour, Eigen::Vector3d(0, 0, 1));
  EXPECT_THROW(stack_surfaces(3, StackMode::ReferenceInside, StackSpacing::Equidistant, 1, 0.2, 0.3, 0.2, 0, 1, "q"), InputError);
}

// ---- Gradient and iso voxels on linear fields ----

VoxelGrid linear_grid(std::array<int, 3> dims, double h, const Eigen::Vector3d& a, double b) {
  VoxelGrid g;
  g.dims = dims;
  g.origin = {0.5 * h, 0.5 * h, 0.5 * h};
  g.spacing = {h, h, h};
  g.cell.assign(g.voxels(), 0);
  GridArray f{"f", 1, {}};
  f.values.resize(g.voxels());
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i) {
        const auto c = g.centre(i, j, k);
        f.values[g.index(i, j, k)] = float(a.dot(Eigen::Vector3d(c[0], c[1], c[2])) + b);
      }
  g.arrays.push_back(std::move(f));
  return g;
}

TEST(FlowMappings, GradientOfLinearFieldIsExactEverywhere) {
  const Eigen::Vector3d a(2, -1, 0.5);
  VoxelGrid g = linear_grid({6, 5, 5}, 0.25, a, 1);
  g.arrays[0].values[g.index(2, 2, 2)] = std::nanf("");  // a hole: its neighbours take one-sided differences
  const GridArray grad = grid_gradient(g, g.arrays[0], 2);
  EXPECT_EQ(grad.components, 3);
  for (std::size_t v = 0; v < g.voxels(); ++v) {
    if (v == g.index(2, 2, 2)) {
      EXPECT_TRUE(std::isnan(grad.values[v * 3]));
      continue;
    }
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(grad.values[v * 3 + std::size_t(c)], a[c], 2e-4) << v;
  }
}

TEST(FlowMappings, IsoVoxelsOfAPlaneAreOneLayer) {
  // f = x: voxel centres at x = (i + 1/2) / 4; iso-value 1.1 lies between i = 3 (0.875) and
  // i = 4 (1.125): the iso voxels are exactly the layer i = 4 (the high side).
  const VoxelGrid g = linear_grid({10, 4, 3}, 0.25, {1, 0, 0}, 0);
  const auto iso = iso_voxel_indices(g, g.arrays[0], 1.1, 2);
  ASSERT_EQ(iso.size(), 12u);
  for (std::size_t v : iso) EXPECT_EQ(v % 10, 4u);
  // A value on a centre (f = 1.125 at i = 4) belongs to the high side too: still i = 4.
  for (std::size_t v : iso_voxel_indices(g, g.arrays[0], 1.125, 1)) EXPECT_EQ(v % 10, 4u);
  // Below every value or above every value: no surface.
  EXPECT_TRUE(iso_voxel_indices(g, g.arrays[0], 0.0, 1).empty());
  EXPECT_TRUE(iso_voxel_indices(g, g.arrays[0], 5.0, 1).empty());
}

TEST(FlowMappings, IsoVoxelsOfAnObliquePlane) {
  // f = a.x with a = (1, 0.5, 0.25), h = 0.1: away from the low borders, x is an iso voxel iff
  // v <= f(x) < v + max_axis |a_axis| h = v + 0.1 (its −x neighbour is below v).
  const Eigen::Vector3d a(1, 0.5, 0.25);
  const VoxelGrid g = linear_grid({20, 12, 8}, 0.1, a, 0);
  const double v = 1.234;
  const auto iso = iso_voxel_indices(g, g.arrays[0], v, 2);
  std::vector<char> is(g.voxels(), 0);
  for (std::size_t x : iso) is[x] = 1;
  std::size_t checked = 0;
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 12; ++j)
      for (int i = 1; i < 20; ++i) {
        const std::size_t x = g.index(i, j, k);
        const double f = g.arrays[0].values[x];
        EXPECT_EQ(bool(is[x]), f >= v && f < v + 0.1 - 1e-6) << i << " " << j << " " << k << " f " << f;
        checked += is[x];
      }
  EXPECT_GT(checked, 50u);
}

TEST(FlowMappings, IsoMixIsPreIntegration) {
  MixedVoxel m;
  mix_iso_voxel(m, 0.5f, {1, 0, 0});
  mix_iso_voxel(m, 0.5f, {0, 0, 1});
  EXPECT_FLOAT_EQ(m.alpha, 0.75f);  // 1 − (1 − 0.5)(1 − 0.5)
  EXPECT_FLOAT_EQ(m.colour.x(), 0.5f);
  EXPECT_FLOAT_EQ(m.colour.z(), 0.5f);
  MixedVoxel w;
  mix_iso_voxel(w, 0.6f, {0, 1, 0});
  mix_iso_voxel(w, 0.2f, {1, 0, 0});
  EXPECT_FLOAT_EQ(w.alpha, 1 - 0.4f * 0.8f);
  EXPECT_FLOAT_EQ(w.colour.y(), 0.75f);  // α-weighted: 0.6 / 0.8
  EXPECT_FLOAT_EQ(w.colour.x(), 0.25f);
}

// ---- Scenes: parsing, the isosurface mode ----

json brushes() {
  return {{"brushes", json::array({{{"name", "warm"}, {"type", "range"}, {"axis", "temperature"}, {"range", {312, 318}}, {"smooth", 30}},
                                   {{"name", "fast"}, {"type", "range"}, {"axis", "|velocity|"}, {"range", {0.4, 0.8}}, {"smooth", 30}}})},
          {"doi", "warm"}};
}

json iso_scene(const json& mappings, int grid = 20) {
  return {{"technique", "flowfc"},           {"mode", "isosurface"}, {"dataset", "flow:cells=3000,field=rotation,jitter=0.3,seed=3"},
          {"grid", grid},                    {"lookup", {"velocity", "temperature"}},
          {"brushes", brushes()},            {"mappings", mappings}};
}

RenderOutput render(const std::string& variant, const json& doc, int threads) {
  auto v = VariantRegistry::find("flowfc", variant).create();
  v->prepare(Scene::parse(doc, "m.json"), RenderSettings{threads});
  return v->render();
}

std::string prepare_error(const json& doc, const std::string& variant = "reference") {
  try {
    auto v = VariantRegistry::find("flowfc", variant).create();
    v->prepare(Scene::parse(doc, "m.json"), RenderSettings{1});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

json temperature_iso() {
  return {{"type", "iso"}, {"attribute", "temperature"}, {"value", 313.3}, {"gradient", {{"g_min", 0}, {"g_max", 20}, {"alpha_min", 0.1}, {"alpha_max", 0.9}}},
          {"colour", "gradient"}};
}

TEST(FlowMappings, BadMappingsNameTheField) {
  auto error = [&](const json& m) { return prepare_error(iso_scene(json::array({m}))); };
  json t = {{"type", "triplet"}, {"attribute", "doi"}, {"reference", 0.99}, {"difference", 0.0}};
  EXPECT_NE(error(t).find("m.json: mappings[0].difference: expected a number > 0"), std::string::npos) << error(t);
  t["difference"] = 0.25;
  t["alpha_reference"] = 1.5;
  EXPECT_NE(error(t).find("mappings[0].alpha_reference: expected an opacity in [0, 1]"), std::string::npos) << error(t);
  t["alpha_reference"] = 0.5;
  t["alpha_difference"] = 0.3;  // 0.5 − 2 * 0.3 < 0
  EXPECT_NE(error(t).find("mappings[0].alpha_difference"), std::string::npos) << error(t);
  json g = temperature_iso();
  g["gradient"]["g_max"] = 0;
  EXPECT_NE(error(g).find("mappings[0].gradient.g_max: expected g_max > g_min"), std::string::npos) << error(g);
  g = temperature_iso();
  g["attribute"] = "entropy";
  EXPECT_NE(error(g).find("mappings[0].attribute: unknown attribute 'entropy'"), std::string::npos) << error(g);
  g["attribute"] = "velocity";
  EXPECT_NE(error(g).find("mappings[0].attribute: 'velocity' has 3 components"), std::string::npos) << error(g);
  EXPECT_NE(error({{"type", "surface"}}).find("mappings[0].type"), std::string::npos);
  EXPECT_NE(error({{"type", "doi-volume"}, {"doi", "cold"}}).find("mappings[0].doi: the scene's brushes have no brush named 'cold'"),
            std::string::npos);
  EXPECT_NE(error({{"type", "doi-volume"}, {"max_opacity", -0.1}}).find("mappings[0].max_opacity"), std::string::npos);
  EXPECT_NE(prepare_error(iso_scene(json::array({{{"type", "doi-volume"}}}))).find("needs an \"iso\""), std::string::npos);
  EXPECT_EQ(error(temperature_iso()), "");
}

TEST(FlowMappings, IsosurfaceModeOnTheAnalyticTemperature) {
  // Temperature = 300 + 10x + 5y + 2z, looked up cell-constant: the iso voxels lie within a cell
  // and a voxel of the analytic plane T = 313.3; their opacity is the gradient window of |∇T|.
  const RenderOutput out = render("reference", iso_scene(json::array({temperature_iso()})), 2);
  const VoxelGrid& g = out.grid;
  const GridArray* alpha = g.find("iso_alpha");
  const GridArray* surface = g.find("iso_surface");
  ASSERT_TRUE(alpha && surface);
  EXPECT_EQ(g.arrays.size(), 2u);
  std::size_t n = 0;
  for (std::size_t v = 0; v < g.voxels(); ++v) {
    if (surface->values[v] < 0) {
      EXPECT_EQ(alpha->values[v], 0.0f);
      continue;
    }
    ++n;
    const int i = int(v % std::size_t(g.dims[0])), j = int(v / std::size_t(g.dims[0]) % std::size_t(g.dims[1])),
              k = int(v / (std::size_t(g.dims[0]) * std::size_t(g.dims[1])));
    const auto c = g.centre(i, j, k);
    const double t = 300 + 10 * c[0] + 5 * c[1] + 2 * c[2];
    // A cell of the 3000-tet flow is ~1/6 wide (jittered): its temperature is within ~2.5 of the centre's.
    EXPECT_NEAR(t, 313.3, 4.0) << v;
    EXPECT_GT(alpha->values[v], 0.1f);
    EXPECT_LE(alpha->values[v], 0.9f);
  }
  EXPECT_GT(n, 100u);
  EXPECT_EQ(out.counters.at("iso_voxels"), double(n));
}

bool same_grid_arrays(const VoxelGrid& a, const VoxelGrid& b) {
  if (a.cell != b.cell || a.arrays.size() != b.arrays.size()) return false;
  for (std::size_t i = 0; i < a.arrays.size(); ++i)
    if (a.arrays[i].name != b.arrays[i].name || a.arrays[i].values.size() != b.arrays[i].values.size() ||
        std::memcmp(a.arrays[i].values.data(), b.arrays[i].values.data(), a.arrays[i].values.size() * sizeof(float)) != 0)
      return false;
  return true;
}

json triplet_mappings() {
  return json::array({temperature_iso(),
                      {{"type", "triplet"}, {"attribute", "doi"}, {"reference", 0.99}, {"difference", 0.25}, {"alpha_reference", 0.6},
                       {"alpha_difference", 0.2}},
                      {{"type", "triplet"}, {"attribute", "doi:fast"}, {"mode", "intermediate-reference"}, {"spacing", "proportional"},
                       {"reference", 0.5}, {"difference", 0.5}}});
}

TEST(FlowMappings, IsosurfaceModeThreadsBitIdentical) {
  const json doc = iso_scene(triplet_mappings());
  const RenderOutput one = render("reference", doc, 1), two = render("reference", doc, 2);
  EXPECT_TRUE(same_grid_arrays(one.grid, two.grid));
  EXPECT_EQ(one.counters.at("surfaces"), 7.0);
  EXPECT_GT(one.counters.at("iso_voxels"), 100.0);
}

// ---- Composition: the overlap rules on a hand-made case ----

// A 8x4x4 grid with f = x (iso at 1.1: the layer i = 4 at h = 0.25) and a DOI volume of 0.5 everywhere.
VoxelGrid overlap_grid() {
  VoxelGrid g = linear_grid({8, 4, 4}, 0.25, {1, 0, 0}, 0);
  GridArray doi{"doi", 1, {}};
  doi.values.assign(g.voxels(), 0.5f);
  g.arrays.push_back(std::move(doi));
  return g;
}

MappingSpec iso_f(double alpha, Eigen::Vector3d colour) {
  MappingSpec m;
  m.type = MappingType::Iso;
  m.attribute = "f";
  m.value = 1.1;
  m.alpha = alpha;
  m.colour = colour;
  return m;
}
MappingSpec volume(double hue, double max_opacity, const std::string& brush = "") {
  MappingSpec m;
  m.type = MappingType::DoiVolume;
  m.hue = hue;
  m.max_opacity = max_opacity;
  m.doi_brush = brush;
  return m;
}
MappingSpec line_mapping() {
  MappingSpec m;
  m.type = MappingType::Streamlines;
  m.colour = {1, 1, 0};
  return m;
}

// Two line voxels: (4, 1, 1) on the iso layer and (1, 1, 1) off it.
LineVoxels two_line_voxels(const VoxelGrid& g) {
  LineVoxels l;
  for (std::size_t v : {g.index(1, 1, 1), g.index(4, 1, 1)}) {
    l.voxel.push_back(std::uint32_t(v));
    l.coverage.push_back(0.8f);
    l.tangent.push_back({0, 0, 1});
    l.doi.push_back(0.5f);
    l.line.push_back(0);
  }
  return l;
}

TEST(FlowCompose, OverlapRules) {
  const VoxelGrid g = overlap_grid();
  const LineVoxels lines = two_line_voxels(g);
  const Eigen::Vector3d view(0, 0, -1);
  const std::size_t on_both = g.index(4, 1, 1), line_only = g.index(1, 1, 1), iso_only = g.index(4, 2, 2), volume_only = g.index(6, 2, 2);
  {  // volume, iso, streamlines: the streamlines are later than the iso mapping and win where both are
    ComposeCounters cc;
    const VoxelObjects o = compose_voxel_objects(g, {volume(0, 0.8), iso_f(0.5, {0, 1, 0}), line_mapping()}, &lines, view, 2, &cc);
    EXPECT_EQ(o.objects.size(), 3u);
    EXPECT_EQ(o.labels[volume_only], 1);
    EXPECT_FLOAT_EQ(o.rgba[volume_only][3], 0.4f);  // DOI 0.5 x max_opacity 0.8
    EXPECT_EQ(o.labels[iso_only], 2);                // iso over volume
    EXPECT_FLOAT_EQ(o.rgba[iso_only][3], 0.5f);
    EXPECT_EQ(o.labels[on_both], 3);                 // the later mapping: the line
    EXPECT_FLOAT_EQ(o.rgba[on_both][3], 0.4f);       // coverage 0.8 x DOI 0.5
    EXPECT_EQ(o.labels[line_only], 3);               // line over volume
    EXPECT_EQ(cc.line_over_iso, 1u);
    EXPECT_EQ(cc.iso_voxels, 16u - 1u);
    EXPECT_EQ(cc.line_voxels, 2u);
    EXPECT_EQ(cc.volume_overridden, 17u);
    EXPECT_EQ(cc.volume_voxels, g.voxels() - 17u);
  }
  {  // streamlines before the iso mapping: the iso voxel wins where both are
    ComposeCounters cc;
    const VoxelObjects o = compose_voxel_objects(g, {volume(0, 0.8), line_mapping(), iso_f(0.5, {0, 1, 0})}, &lines, view, 1, &cc);
    EXPECT_EQ(o.labels[on_both], 3);
    EXPECT_EQ(o.labels[line_only], 2);
    EXPECT_EQ(cc.iso_over_line, 1u);
  }
  {  // two iso surfaces in the same voxels are mixed; the label is the more opaque one's
    const VoxelObjects o = compose_voxel_objects(g, {iso_f(0.5, {1, 1, 1}), iso_f(0.75, {1, 1, 1})}, nullptr, view, 1);
    EXPECT_FLOAT_EQ(o.rgba[iso_only][3], 1 - 0.5f * 0.25f);
    EXPECT_EQ(o.labels[iso_only], 2);
    EXPECT_EQ(o.labels[volume_only], 0);
  }
}

TEST(FlowCompose, TwoDoiObjectsTheMoreOpaqueWins) {
  VoxelGrid g = overlap_grid();
  GridArray other{"doi:b", 1, {}};
  other.values.assign(g.voxels(), 0.5f);
  other.values[0] = 0.9f;
  g.arrays.push_back(std::move(other));
  const VoxelObjects o = compose_voxel_objects(g, {volume(0, 1), volume(240, 1, "b")}, nullptr, {0, 0, -1}, 1);
  EXPECT_EQ(o.labels[0], 2);  // 0.9 > 0.5
  EXPECT_EQ(o.labels[1], 1);  // a tie: the earlier mapping
  // Lit by Phong with the DOI gradient as normal: the hue kept (blue has no red or green).
  EXPECT_LT(o.rgba[0][0], 0.01f);  // the white highlight only
  EXPECT_GT(o.rgba[0][2], 0.2f);
}

// ---- The render mode ----

json render_scene(int grid = 24) {
  json doc = iso_scene(json::array({{{"type", "doi-volume"}, {"doi", "warm"}, {"hue", 0}, {"max_opacity", 0.3}},
                                     {{"type", "doi-volume"}, {"doi", "fast"}, {"hue", 220}, {"max_opacity", 0.3}},
                                     temperature_iso(),
                                     {{"type", "streamlines"}, {"colour", {1, 0.9, 0.2}}}}),
                       grid);
  doc["mode"] = "render";
  doc["image"] = {64, 48};
  doc["camera"] = {{"azimuth", 30}, {"elevation", 25}};
  doc["streamlines"] = {{"separation", 0.35}, {"max_lines", 5}, {"width", 1.0}};
  return doc;
}

// The harness' image metric (core/metrics.h): PSNR on RGB composited over black.
double psnr(const Image& a, const Image& b) { return compare_images(a, b).psnr_db; }

bool same_image(const Image& a, const Image& b) {
  return a.pixels.size() == b.pixels.size() && std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

TEST(FlowRender, ReferenceAndFastAgreeAndThreadsBitIdentical) {
  // Fresh jittered meshes (seeds 5 and 11); the bound: 25 dB (measured 28.8 and 29.6 dB on these
  // small grids, where shear-warp's nearest-voxel projection and the 4x4x4 coverage differ most).
  for (const int seed : {5, 11}) {
  SCOPED_TRACE(seed);
  json doc = render_scene();
  doc["dataset"] = "flow:cells=3000,field=rotation,jitter=0.3,seed=" + std::to_string(seed);
  const RenderOutput ref1 = render("reference", doc, 1), ref2 = render("reference", doc, 2);
  const RenderOutput fast1 = render("table-shearwarp", doc, 1), fast2 = render("table-shearwarp", doc, 2);
  EXPECT_TRUE(same_image(ref1.image, ref2.image));
  EXPECT_TRUE(same_image(fast1.image, fast2.image));
  EXPECT_GT(ref1.counters.at("volume_voxels"), 100.0);
  EXPECT_GT(ref1.counters.at("iso_voxels"), 50.0);
  EXPECT_GT(ref1.counters.at("line_voxels"), 10.0);
  std::printf("reference: %g volume, %g iso, %g line voxels; table-shearwarp: %g, %g, %g\n", ref1.counters.at("volume_voxels"),
              ref1.counters.at("iso_voxels"), ref1.counters.at("line_voxels"), fast1.counters.at("volume_voxels"),
              fast1.counters.at("iso_voxels"), fast1.counters.at("line_voxels"));
  for (const char* stage : {"doi_ms", "lookup_ms", "streamlines_ms", "raster_ms", "classify_ms", "frame_ms", "loop_ms"})
    EXPECT_TRUE(fast1.counters.count(stage)) << stage;
  const double p = psnr(ref1.image, fast1.image);
  std::printf("render reference vs table-shearwarp: PSNR %.2f dB\n", p);
  EXPECT_GT(p, 25.0);
  // Not trivially equal: a blank image is far from the reference.
  Image blank = ref1.image;
  std::fill(blank.pixels.begin(), blank.pixels.end(), 0.0f);
  EXPECT_LT(psnr(ref1.image, blank), p - 5);
  }
}

TEST(FlowIsosurface, FastVariantEqualsReferenceOnTetrahedra) {
  for (const int seed : {4, 9}) {
  SCOPED_TRACE(seed);
  json doc = iso_scene(triplet_mappings());
  doc["dataset"] = "flow:cells=3000,field=abc,jitter=0.3,seed=" + std::to_string(seed);
  const RenderOutput ref = render("reference", doc, 2), fast1 = render("table-shearwarp", doc, 1), fast2 = render("table-shearwarp", doc, 2);
  EXPECT_TRUE(same_grid_arrays(fast1.grid, fast2.grid));
  // The table finds the reference's cell for every voxel of a tetrahedral mesh and the blocked
  // brush the reference's DOI: the same iso voxels bit for bit.
  EXPECT_TRUE(same_grid_arrays(ref.grid, fast1.grid));
  EXPECT_GT(ref.counters.at("iso_voxels"), 100.0);
  }
}

TEST(FlowRender, ConformanceCasesMeetTheirBudgetsForTheFastVariant) {
  const auto cases = mapping_conformance_cases();
  ASSERT_EQ(cases.size(), 2u);
  for (const ConformanceCase& c : cases) {
    json doc = c.scene;
    const RenderOutput ref = render("reference", doc, 2), fast = render("table-shearwarp", doc, 2);
    if (doc["mode"] == "isosurface") {
      EXPECT_TRUE(same_grid_arrays(ref.grid, fast.grid)) << c.name;
      EXPECT_GT(ref.counters.at("iso_voxels"), 100.0);
    } else {
      const double p = psnr(ref.image, fast.image);
      Image blank = ref.image;
      std::fill(blank.pixels.begin(), blank.pixels.end(), 0.0f);
      std::printf("%s: table-shearwarp %.2f dB, blank %.2f dB against the reference\n", c.name.c_str(), p, psnr(ref.image, blank));
      EXPECT_GE(p, c.budget.at("psnr_db_min").get<double>()) << c.name;
      EXPECT_LT(psnr(ref.image, blank), c.budget.at("psnr_db_min").get<double>()) << c.name;
    }
  }
}

}  // namespace fcv::test::mappings_test
