// The OpenCL octree variants' host side (accelerated/rbf/octree_opencl.cpp): frames cut into chunks
// of tiles, two in flight, must give the very field and image of one chunk per frame, for 1 and 2
// threads and frame after frame; the FMA counter counts what the batches issue; FCV_OPENCL_PLATFORM
// and FCV_OPENCL_CHUNK_TILES choose and fail as documented; the traversal's batches hold each
// leaf's fragments exactly (octree_fragments.h).
#include "accelerated/rbf/gaussian_batch.h"
#include "accelerated/rbf/octree.h"
#include "accelerated/rbf/octree_fragments.h"
#include "accelerated/rbf/octree_opencl.h"
#include "core/error.h"
#include "core/registry.h"
#include "core/scene.h"
#include "reference/rbf/rbf_model.h"
#include "reference/rbf/rbf_scene.h"
#include "reference/rbf/render_frame.h"
#include "tests/rbf/opencl_platforms.h"
#include "tests/rbf/synthetic.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

namespace fcv::rbf {
namespace {

namespace fs = std::filesystem;

// A scene of random_model(seed) in `mode`, 100 × 70 pixels (4 × 3 tiles of CellTraversal::kTile).
Scene host_scene(unsigned seed, const std::string& mode, const nlohmann::json& octree) {
  const fs::path dir = fs::path(FCV_TEST_TMP) / ("rbf_cl_host_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string name = "host" + std::to_string(seed);
  write_model(dir / (name + ".json"), test::random_model(seed));
  nlohmann::json j = {{"technique", "rbf"},         {"dataset", "gaussian-blob"}, {"model", {{"path", name + ".json"}}},
                      {"mode", mode},               {"slices", 20},               {"image", {100, 70}},
                      {"camera", {{"azimuth", 40}, {"elevation", 15}}},            {"octree", octree},
                      {"isovalue", 0.3},            {"plane", {{"normal", {1, 0.4, 0.2}}, {"offset", 10}}}};
  return Scene::parse(j, dir / (name + "." + mode + ".scene.json"));
}

// Restores the OpenCL test hooks and an environment variable when a test ends.
class HostTestGuard {
 public:
  explicit HostTestGuard(const char* variable = nullptr) : variable_(variable) {
    if (variable_)
      if (const char* v = std::getenv(variable_)) saved_ = v;
  }
  ~HostTestGuard() {
    opencl_test_hooks() = {};
    if (!variable_) return;
    if (saved_)
      ::setenv(variable_, saved_->c_str(), 1);
    else
      ::unsetenv(variable_);
  }

 private:
  const char* variable_;
  std::optional<std::string> saved_;
};

// `frames` frames of one prepared variant, `chunk_tiles` tiles per chunk (0: the variant's default);
// `written`: buffers written and read as on a GPU (a CPU device maps them).
std::vector<RenderOutput> render_frames(const Scene& scene, const std::string& variant, int threads, std::size_t chunk_tiles,
                                        int frames = 1, bool written = false) {
  HostTestGuard restore;
  opencl_test_hooks().chunk_tiles = chunk_tiles;
  opencl_test_hooks().write_buffers = written;
  auto v = VariantRegistry::find("rbf", variant).create();
  v->prepare(scene, RenderSettings{threads});
  std::vector<RenderOutput> out;
  for (int f = 0; f < frames; ++f) out.push_back(v->render());
  return out;
}

bool kernels_run() { return test::opencl_platforms() > 0; }

// Chunks of 1 tile on 1 thread (mapped buffers) and of 5 tiles on 2 threads (written and read
// buffers, as on a GPU) — 12 and 3 chunks, two in flight — against one chunk on 2 threads: the
// same field and image bit for bit, in every mode, float and half storage, with and without corner
// errors; and the second frame of a prepared variant (re-used buffers) equal to its first.
TEST(RbfOpenClHost, ChunkedFramesEqualOneChunkBitForBit) {
  if (!kernels_run()) GTEST_SKIP() << "clGetPlatformIDs found no OpenCL platform on this machine";
  const std::size_t whole = 1000;  // more than the frame's 12 tiles: one chunk
  const std::vector<std::pair<std::string, bool>> cases = {{"slices", false}, {"slices", true}, {"plane", true}, {"iso", false}};
  for (const auto& mode_truncated : cases) {
    const std::string& mode = mode_truncated.first;
    const bool truncated = mode_truncated.second;
    {
      nlohmann::json octree = {{"epsilon", 1e-3}, {"max_rbfs_per_cell", 20}};
      if (truncated) octree["most_significant"] = 10;  // corner errors: the host adds their interpolation
      const Scene scene = host_scene(truncated ? 61 : 60, mode, octree);
      for (const std::string variant : {"octree-opencl", "octree-opencl-half"}) {
        const std::string what = variant + " " + mode + (truncated ? " n=10" : "");
        const RenderOutput one = render_frames(scene, variant, 2, whole).front();
        ASSERT_EQ(one.fallback, "") << what;
        EXPECT_EQ(one.counters.at("chunks"), 1) << what;
        std::size_t nonzero = 0;
        for (double f : one.field) nonzero += f != 0;
        ASSERT_GT(nonzero, one.field.size() / 4) << what << ": the frame must have fragments that the kernel computed";
        for (const std::size_t chunk : {std::size_t(1), std::size_t(5)}) {
          const int threads = chunk == 1 ? 1 : 2;
          const bool written = chunk == 5;  // the GPU's uploads (writes, reads) on this device too
          {
            const std::vector<RenderOutput> frames = render_frames(scene, variant, threads, chunk, 2, written);
            EXPECT_EQ(frames[0].counters.at("chunks"), double((12 + chunk - 1) / chunk)) << what;
            for (const RenderOutput& f : frames) {
              ASSERT_EQ(f.field.size(), one.field.size()) << what;
              for (std::size_t i = 0; i < f.field.size(); ++i)
                ASSERT_EQ(f.field[i], one.field[i]) << what << ", chunks of " << chunk << ", " << threads << " threads, fragment " << i;
              EXPECT_EQ(f.image.pixels, one.image.pixels) << what << ", chunks of " << chunk << ", " << threads << " threads";
              EXPECT_EQ(f.counters.at("gaussian_lane_slots"), one.counters.at("gaussian_lane_slots")) << what;
            }
          }
        }
      }
    }
  }
}

// The FMA counter is what the batches issue: kFmasPerGaussian (8) per lane slot, the same for
// every chunking; the kernel's and the frame's FMA rates and the host phases are reported.
TEST(RbfOpenClHost, FmaCounterCountsTheIssuedLaneSlots) {
  if (!kernels_run()) GTEST_SKIP() << "clGetPlatformIDs found no OpenCL platform on this machine";
  const Scene scene = host_scene(62, "slices", {{"epsilon", 1e-3}, {"max_rbfs_per_cell", 24}});
  const RenderOutput out = render_frames(scene, "octree-opencl", 2, 2).front();
  ASSERT_GT(out.counters.at("gaussian_lane_slots"), 0);
  EXPECT_EQ(out.counters.at("gaussian_fmas"), 8 * out.counters.at("gaussian_lane_slots"));
  EXPECT_EQ(out.counters.at("gaussian_fmas"), kFmasPerGaussian * out.counters.at("gaussian_lane_slots"));
  // Lane slots ≥ the Gaussians of real fragments (idle lanes of partial batches add to them).
  EXPECT_GE(out.counters.at("gaussian_lane_slots"), out.counters.at("gaussians_evaluated"));
  for (const char* c : {"kernel_ms", "kernel_span_ms", "host_traversal_ms", "host_upload_ms", "host_wait_ms", "host_results_ms",
                        "host_compose_ms", "render_ms", "kernel_fma_gflop_per_s", "frame_fma_gflop_per_s"})
    EXPECT_EQ(out.counters.count(c), 1u) << c;
  EXPECT_GT(out.counters.at("kernel_ms"), 0);
  // The kernels ran within the frame: their sum and their span are at most the frame's wall time.
  EXPECT_LE(out.counters.at("kernel_span_ms"), out.counters.at("render_ms"));
}

// Platform names: case-insensitive substrings of the name or the vendor.
TEST(RbfOpenClHost, PlatformChoiceMatchesNameOrVendor) {
  EXPECT_TRUE(opencl_platform_matches("", "Portable Computing Language", "The pocl project"));
  EXPECT_TRUE(opencl_platform_matches("pocl", "Portable Computing Language", "The pocl project"));
  EXPECT_TRUE(opencl_platform_matches("PoCL", "Portable Computing Language", "The pocl project"));
  EXPECT_TRUE(opencl_platform_matches("nvidia", "NVIDIA CUDA", "NVIDIA Corporation"));
  EXPECT_FALSE(opencl_platform_matches("nvidia", "Portable Computing Language", "The pocl project"));
  EXPECT_FALSE(opencl_platform_matches("amd", "NVIDIA CUDA", "NVIDIA Corporation"));
}

// FCV_OPENCL_PLATFORM naming no platform is bad input naming the variable; naming this machine's
// platform runs on it. A bad FCV_OPENCL_CHUNK_TILES is bad input too.
TEST(RbfOpenClHost, EnvironmentChoosesThePlatformAndChunks) {
  if (!kernels_run()) GTEST_SKIP() << "clGetPlatformIDs found no OpenCL platform on this machine";
  const Scene scene = host_scene(63, "slices", {{"epsilon", 1e-3}, {"max_rbfs_per_cell", 24}});
  {
    HostTestGuard restore("FCV_OPENCL_PLATFORM");
    ::setenv("FCV_OPENCL_PLATFORM", "no-such-platform-anywhere", 1);
    try {
      render_frames(scene, "octree-opencl", 2, 0);
      ADD_FAILURE() << "a platform that is not there must be bad input";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("FCV_OPENCL_PLATFORM"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("no-such-platform-anywhere"), std::string::npos) << e.what();
    }
    ::unsetenv("FCV_OPENCL_PLATFORM");
    const RenderOutput any = render_frames(scene, "octree-opencl", 2, 0).front();
    ASSERT_EQ(any.code_path.rfind("opencl: ", 0), 0u) << any.code_path;
    const std::string platform = any.code_path.substr(8, any.code_path.find(" / ") - 8);  // "opencl: <platform> / <device>"
    ::setenv("FCV_OPENCL_PLATFORM", platform.c_str(), 1);
    const RenderOutput chosen = render_frames(scene, "octree-opencl", 2, 0).front();
    EXPECT_EQ(chosen.code_path, any.code_path);
    EXPECT_EQ(chosen.field, any.field);
  }
  {
    HostTestGuard restore("FCV_OPENCL_CHUNK_TILES");
    for (const char* bad : {"0", "-3", "many", "4x"}) {
      ::setenv("FCV_OPENCL_CHUNK_TILES", bad, 1);
      EXPECT_THROW(render_frames(scene, "octree-opencl", 2, 0), InputError) << bad;
    }
    ::setenv("FCV_OPENCL_CHUNK_TILES", "5", 1);
    EXPECT_EQ(render_frames(scene, "octree-opencl", 2, 0).front().counters.at("chunks"), 3);  // 12 tiles
  }
}

// Each tile's batches: per leaf exactly the fragments of the tile's pixels that leaf_of() puts
// there, a leaf's batches consecutive and full but for its last, whose unused lanes repeat a
// fragment of that batch; leaves front to back.
TEST(RbfOpenClHost, TraversalBatchesHoldEachLeafsFragmentsExactly) {
  const Scene scene = host_scene(64, "slices", {{"epsilon", 1e-3}, {"max_rbfs_per_cell", 16}});
  const LoadedRbfScene loaded = load_rbf_scene(scene, 2);
  const RenderFrame& frame = *loaded.frame;
  const Octree octree(*loaded.model, loaded.rbf.octree);
  ASSERT_GT(octree.leaf_count(), 20);
  const CellTraversal traversal(octree, frame);
  const bool perspective = frame.camera().spec().projection == Projection::Perspective;  // as CellTraversal orders them
  const Eigen::Vector3d eye = frame.camera().eye() + 0.5 * (frame.box_lo() + frame.box_hi());
  const std::vector<int> order = octree.leaves_front_to_back(frame.camera().view_dir(), perspective ? &eye : nullptr);
  std::map<int, std::size_t> rank;
  for (std::size_t r = 0; r < order.size(); ++r) rank[order[r]] = r;
  const int tiles_x = (frame.width() + CellTraversal::kTile - 1) / CellTraversal::kTile;
  for (const int width : {kBatch, 8}) {
    for (std::size_t t = 0; t < traversal.tiles(); ++t) {
      std::map<int, std::size_t> expected;  // leaf → fragments
      const int x0 = int(t % std::size_t(tiles_x)) * CellTraversal::kTile, y0 = int(t / std::size_t(tiles_x)) * CellTraversal::kTile;
      for (int y = y0; y < std::min(frame.height(), y0 + CellTraversal::kTile); ++y)
        for (int x = x0; x < std::min(frame.width(), x0 + CellTraversal::kTile); ++x)
          for (int k = frame.span(x, y).begin; k < frame.span(x, y).end; ++k) ++expected[octree.leaf_of(frame.fragment(x, y, k))];
      const FragmentBatches b = traversal.tile(t, width);
      ASSERT_EQ(b.width, width);
      std::map<int, std::size_t> got;
      for (std::size_t i = 0; i < b.size(); ++i) {
        got[b.leaf[i]] += std::size_t(b.lanes[i]);
        ASSERT_GE(b.lanes[i], 1);
        if (i + 1 < b.size() && b.leaf[i + 1] == b.leaf[i]) {
          ASSERT_EQ(b.lanes[i], width) << "only a leaf's last batch is partial";
        }
        if (i > 0 && b.leaf[i - 1] != b.leaf[i]) {
          ASSERT_LT(rank.at(b.leaf[i - 1]), rank.at(b.leaf[i])) << "leaves front to back, each leaf's batches together";
        }
        for (int p = b.lanes[i]; p < width; ++p) {
          const std::size_t W = std::size_t(width), last = i * W + std::size_t(b.lanes[i]) - 1;
          ASSERT_EQ(b.field_index[i * W + std::size_t(p)], b.field_index[last]);
          for (std::size_t a = 0; a < 3; ++a) ASSERT_EQ(b.xyz[i * 3 * W + a * W + std::size_t(p)], b.xyz[i * 3 * W + a * W + std::size_t(b.lanes[i]) - 1]);
        }
      }
      EXPECT_EQ(got, expected) << "tile " << t << ", width " << width;
    }
  }
}

}  // namespace
}  // namespace fcv::rbf
