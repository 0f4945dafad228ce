// The inner loops of two-level volume rendering (thesis §2.3.2, §2.4) per variant and local
// mode, on an n^3 smooth volume (test_volumes.h) with one ball object (label 1, radius 0.45 n),
// one thread, an orthographic view at azimuth 30°, elevation 20°. Items = composite steps.
//   twolevel/<variant>/<mode>/<n>
// Variants:
//   reference      the reference ray caster's sample step (reference/twolevel/ray_caster.h):
//                  TwoLevelRayCaster::represent over the segments of the n rays of the image's
//                  middle row (segments found untimed); an item is one trilinear sample taken
//                  and reduced by the object's local mode (representative.h), including the
//                  extra samples that refine a maximum or an iso-surface hit;
//   shearwarp      the shear-warp composite step (accelerated/twolevel/shear_warp.h): a whole
//                  ShearWarpRenderer::render of an n x n image; an item is one voxel projected
//                  and composited into the local base-plane buffer (counter voxels_processed).
//                  The frame's factorization, final flush and warp are in the time too (the
//                  per-voxel loop, ShearWarpRenderer::project_run, is private);
//   shearwarp-ert  the same with early ray termination at opacity 0.99 (shearwarp_variant.h),
//                  dvr only: fewer items, each dearer (the opaque-pixel tests).
// Modes: dvr, mip, xray, surface, contour (the objects' "mode", scenes/twolevel/README.md), each
// with the scene defaults (transfer function, iso-value, contour window).
#include "accelerated/twolevel/shear_warp.h"
#include "accelerated/twolevel/shearwarp_variant.h"
#include "accelerated/twolevel/voxel_lists.h"
#include "bench/kernels/test_volumes.h"
#include "bench/kernels/variants.h"
#include "core/scene.h"
#include "reference/twolevel/bound_scene.h"
#include "reference/twolevel/ray_caster.h"

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace fcv::bench {
namespace {

// One mode's scene bound twice, to the reference and to the shear-warp lists, and the camera.
struct TwoLevelFixture {
  std::unique_ptr<TwoLevelRayCaster> reference;
  std::unique_ptr<BoundScene> bound;
  std::unique_ptr<shearwarp::VoxelLists> lists;
  std::unique_ptr<Camera> camera;
  std::vector<std::pair<Ray, Segment>> segments;  // the drawn segments of the middle row's rays
};

TwoLevelFixture make_fixture(int n, const std::string& mode) {
  auto volume = std::make_shared<Volume>(smooth_volume(n));
  LabelVolume labels;
  labels.name = "bench ball";
  labels.grid = volume->grid;
  labels.labels.resize(labels.grid.voxel_count());
  const double radius = 0.45 * n;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        labels.labels[labels.grid.index(i, j, k)] =
            (Eigen::Vector3d(i, j, k) - Eigen::Vector3d::Constant(0.5 * (n - 1))).norm() <= radius ? 1 : 0;

  const nlohmann::json fields = {{"technique", "twolevel"},
                                 {"dataset", "in-code"},
                                 {"global", mode == "mip" ? "mip" : "dvr"},
                                 {"objects", nlohmann::json::array({{{"label", 1}, {"mode", mode}}})}};
  const Scene scene = Scene::parse(fields, "bench-twolevel.json");
  TwoLevelFixture f;
  f.reference = std::make_unique<TwoLevelRayCaster>(parse_twolevel_scene(scene, LocalMode::Dvr), volume, labels,
                                                    scene.file.string(), 0);
  f.bound = std::make_unique<BoundScene>(
      bind_scene(parse_twolevel_scene(scene, LocalMode::Dvr), volume, labels, scene.file.string(), 0));
  f.lists = std::make_unique<shearwarp::VoxelLists>(*f.bound, 0);
  CameraSpec spec;
  spec.azimuth_deg = 30;
  spec.elevation_deg = 20;
  f.camera = std::make_unique<Camera>(spec, volume->grid.bounding_radius(), n, n);
  for (int x = 0; x < n; ++x) {
    const Ray ray = f.camera->ray(x + 0.5, 0.5 * n);
    for (const Segment& s : f.reference->segments(ray))
      if (s.style >= 0) f.segments.push_back({ray, s});
  }
  return f;
}

const TwoLevelFixture& fixture(int n, const std::string& mode) {
  return cached<TwoLevelFixture>(std::pair{n, mode}, [](const std::pair<int, std::string>& key) {
    return make_fixture(key.first, key.second);
  });
}

// ---- variants: run(fixture, state) times the loop and returns the items of one iteration.

// Flops and bytes per sample not stated: they depend on the mode's path through the
// representative (gradient lookups, refinement).
struct Reference {
  static constexpr const char* name = "reference";
  static constexpr bool dvr_only = false;
  static constexpr ItemCost cost{0, 0};
  static double run(const TwoLevelFixture& f, benchmark::State& state) {
    std::size_t samples = 0;
    for (auto _ : state)
      for (const auto& [ray, segment] : f.segments) {
        std::size_t taken = 0;
        benchmark::DoNotOptimize(f.reference->represent(segment, ray, &taken).rgba);
        samples += taken;
      }
    return state.iterations() ? double(samples) / double(state.iterations()) : 0.0;
  }
};

// The DVR composite step (shear_warp.cpp, kDvr): 1 mul (table position), 2 sub + 1 mul + 1 add
// (table interpolation), 1 sub + 1 mul (weight), 3 × (mul + add + mul + add) (shaded colour,
// accumulated), 1 add (opacity): 20 flops (with early ray termination 1 mul more for the
// opacity test, not counted); the other modes compare and select (no FLOP/s for
// them). Bytes: the 32-byte ListVoxel read per step.
template <bool Terminate>
struct ShearWarp {
  static constexpr const char* name = Terminate ? "shearwarp-ert" : "shearwarp";
  static constexpr bool dvr_only = Terminate;
  static constexpr ItemCost cost{sizeof(shearwarp::ListVoxel), 0};
  static constexpr ItemCost dvr_cost{sizeof(shearwarp::ListVoxel), 20};
  static double run(const TwoLevelFixture& f, benchmark::State& state) {
    shearwarp::ShearWarpOptions options;
    options.termination_opacity = Terminate ? shearwarp::kTerminationOpacity : 2.0;
    shearwarp::ShearWarpRenderer renderer(*f.bound, *f.lists, options);
    std::map<std::string, double> counters;
    for (auto _ : state) {
      counters.clear();
      benchmark::DoNotOptimize(renderer.render(*f.camera, 1, &counters));
    }
    return counters["voxels_processed"];
  }
};

// ---- the body

template <class V>
void BM_TwoLevel(benchmark::State& state, const std::string& mode) {
  const TwoLevelFixture& f = fixture(int(state.range(0)), mode);
  const double items = V::run(f, state);
  if constexpr (requires { V::dvr_cost; })
    set_counters(state, items, mode == "dvr" ? V::dvr_cost : V::cost);
  else
    set_counters(state, items, V::cost);
}

[[maybe_unused]] const bool registered = [] {
  const std::vector<std::string> modes = {"dvr", "mip", "xray", "surface", "contour"};
  for_each_variant(Variants<Reference, ShearWarp<false>, ShearWarp<true>>{}, [&](auto variant) {
    using V = typename decltype(variant)::type;
    for (const std::string& mode : modes) {
      if (V::dvr_only && mode != "dvr") continue;
      benchmark::RegisterBenchmark((std::string("twolevel/") + V::name + "/" + mode).c_str(), BM_TwoLevel<V>, mode)
          ->Arg(32)->Arg(64)->Arg(128)->Unit(benchmark::kMicrosecond);
    }
  });
  return true;
}();

}  // namespace
}  // namespace fcv::bench
