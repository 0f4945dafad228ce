// The VolPack peer (accelerated/twolevel/volpack_peer.cpp) with the thresholds of
// shearwarp-ert (issue 11, "VolPack runs without early ray termination"): VolPack's
// VP_MAX_RAY_OPACITY defaults to 1.0 and never terminates a ray, which made the peer slower
// than it is when its users set it. The peer must terminate rays at kTerminationOpacity, keep
// the voxels the shear-warp keeps (VP_MIN_VOXEL_OPACITY 0), say both in its record's
// "details" and its description, and still render within the paper suite's budget.
#include "accelerated/twolevel/shearwarp_variant.h"
#include "core/registry.h"
#include "tests/twolevel/test_shearwarp_util.h"

#include <gtest/gtest.h>

#include <sstream>

namespace fcv {
namespace {

#ifdef FCV_HAVE_VOLPACK

using nlohmann::json;
using shearwarp::kTerminationOpacity;

// The paper suite's neghip-dvr-512 case (bench/suites/paper.json) at 128²: a single-object
// DVR scene, orthographic, the only kind the peer renders.
Scene neghip_dvr() {
  return Scene::parse({{"technique", "twolevel"},
                       {"dataset", "neghip"},
                       {"camera", {{"azimuth", 30}, {"elevation", 20}}},
                       {"image", {128, 128}},
                       {"objects", json::array({{{"label", 1}, {"mode", "dvr"}}})},
                       {"budget", {{"psnr_db_min", 30}}}},
                      "volpack-test.json");
}

RenderOutput render(const std::string& variant, const Scene& scene) {
  auto v = VariantRegistry::find("twolevel", variant).create();
  v->prepare(scene, RenderSettings{1});
  return v->render();
}

TEST(VolPackPeer, TerminatesRaysAtTheShearWarpThresholdWithinTheBudget) {
  const Scene scene = neghip_dvr();
  const RenderOutput peer = render("volpack", scene), reference = render("reference", scene);
  // The thresholds as VolPack's context holds them (read back with vpGetd).
  ASSERT_TRUE(peer.details.is_object()) << "the peer's record says no thresholds";
  EXPECT_EQ(peer.details.value("max_ray_opacity", -1.0), kTerminationOpacity);
  EXPECT_EQ(peer.details.value("min_voxel_opacity", -1.0), 0.0);
  // Within the scene's budget (psnr_db_min 30, as the paper suite's VolPack cases) and nearer
  // the reference than the reference moved one pixel (33 dB here; measured: 35.5 dB), which
  // blank and recoloured images are not (test_shearwarp_util.h).
  test::expect_psnr_above_controls(reference.image, peer.image, 30, "volpack");
}

TEST(VolPackPeer, DescriptionNamesTheTerminationThreshold) {
  std::ostringstream threshold;
  threshold << "early ray termination at opacity " << kTerminationOpacity;
  const std::string d = VariantRegistry::find("twolevel", "volpack").description;
  EXPECT_NE(d.find(threshold.str()), std::string::npos) << d;
  EXPECT_NE(d.find("VP_MAX_RAY_OPACITY"), std::string::npos) << d;
}

#else

TEST(VolPackPeer, NotBuilt) { GTEST_SKIP() << "built without VolPack (libvolpack1-dev)"; }

#endif

}  // namespace
}  // namespace fcv
