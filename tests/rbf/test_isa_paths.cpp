// The ISA paths of the Gaussian batch (gaussian_batch.h, gaussian_paths.cpp): every path this CPU
// runs (scalar, AVX2+FMA, AVX-512F where present), at every compiled batch width, against the
// double sum of the same float inputs within a stated bound, and against each other (the vector
// paths do the same operations per lane, so they agree bit for bit); the run-time choice and
// FCV_ISA; octree-cpu's code_path and its field under a forced path.
#include "accelerated/rbf/gaussian_batch.h"
#include "core/error.h"
#include "core/registry.h"
#include "core/scene.h"
#include "reference/rbf/rbf_model.h"
#include "tests/rbf/float_bound.h"
#include "tests/rbf/synthetic.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <vector>

namespace fcv::rbf::isa_paths_test {

// Random Gaussians of one cell (cell-relative float coordinates, as octree.cpp stores them):
// centres and points in [−2, 2]^3, a = log2(e)/(2σ²) for σ in [0.3, 2], weights of either sign.
struct Cell {
  std::vector<float> cx, cy, cz, a, w;
  std::vector<float> px, py, pz;  // points
};

Cell random_cell(unsigned seed, unsigned rbfs, std::size_t points) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> pos(-2, 2), sigma(0.3f, 2.0f), weight(-1, 1);
  Cell c;
  for (unsigned j = 0; j < rbfs; ++j) {
    c.cx.push_back(pos(rng));
    c.cy.push_back(pos(rng));
    c.cz.push_back(pos(rng));
    const float s = sigma(rng);
    c.a.push_back(float(1.4426950408889634 / (2.0 * double(s) * double(s))));
    c.w.push_back(weight(rng));
  }
  for (std::size_t p = 0; p < points; ++p) {
    c.px.push_back(pos(rng));
    c.py.push_back(pos(rng));
    c.pz.push_back(pos(rng));
  }
  return c;
}

// The path's sums at every point, in batches of path.lanes.
std::vector<float> run_path(const GaussianPath& path, const Cell& c) {
  const std::size_t W = std::size_t(path.lanes), n = c.px.size();
  std::vector<float> out(n);
  std::vector<float> xyz(3 * W);
  alignas(64) float acc[kMaxLanes];
  for (std::size_t b = 0; b < n; b += W) {
    for (std::size_t p = 0; p < W; ++p) {
      const std::size_t i = std::min(b + p, n - 1);
      xyz[p] = c.px[i];
      xyz[W + p] = c.py[i];
      xyz[2 * W + p] = c.pz[i];
      acc[p] = 0.25f;  // a running sum from an earlier pass
    }
    path.fn(c.cx.data(), c.cy.data(), c.cz.data(), c.a.data(), c.w.data(), unsigned(c.w.size()), xyz.data(), acc);
    for (std::size_t p = 0; p < W && b + p < n; ++p) out[b + p] = acc[p];
  }
  return out;
}

// The exact sum of the same float inputs (in double) and the bound on the float path's error:
// per term t_j = w_j 2^(−e_j), e_j = a_j ‖d_j‖² (clamped at 126 as the paths do), the float
// e_j is off by at most 6u e_j (d: 1 rounding per axis, doubled in d², 2 in the sum, 1 in · a), so t_j
// by ln2 · 6u e_j |t_j|, plus the 2^x polynomial (kExp2Rel) and 2 roundings (· 2^n, · w); the
// sequential float sum of n terms adds at most γ_n Σ|partial sums| ≤ γ_n (|acc0| + Σ|t_j|) n / n.
struct Exact {
  double value, bound;
};

Exact exact_sum(const Cell& c, std::size_t i, double acc0) {
  constexpr double u = test::kFloatU;
  double sum = acc0, abs_terms = std::abs(acc0), bound = 0;
  for (std::size_t j = 0; j < c.w.size(); ++j) {
    const double dx = double(c.px[i]) - c.cx[j], dy = double(c.py[i]) - c.cy[j], dz = double(c.pz[i]) - c.cz[j];
    const double e = std::min(double(c.a[j]) * (dx * dx + dy * dy + dz * dz), 126.0);
    const double t = double(c.w[j]) * std::exp2(-e);
    sum += t;
    abs_terms += std::abs(t);
    bound += std::abs(t) * (std::log(2.0) * 6 * u * e + test::kExp2Rel + 3 * u);
  }
  bound += test::gamma(double(c.w.size() + 1), u) * abs_terms * double(c.w.size() + 1);
  return {sum, bound};
}

std::vector<GaussianPath> runnable_paths() {
  std::vector<GaussianPath> out;
  for (const GaussianPath& p : gaussian_paths())
    if (isa_supported(p.isa)) out.push_back(p);
  return out;
}

TEST(RbfIsaPaths, EveryRunnablePathMatchesTheExactSumWithinTheBound) {
  const std::vector<GaussianPath> paths = runnable_paths();
  ASSERT_FALSE(paths.empty());
  for (unsigned seed : {1u, 2u, 3u})
    for (unsigned rbfs : {1u, 7u, 50u, 125u}) {
      const Cell c = random_cell(seed * 1000 + rbfs, rbfs, 203);  // 203: partial last batches at every width
      std::vector<Exact> exact;
      for (std::size_t i = 0; i < c.px.size(); ++i) exact.push_back(exact_sum(c, i, 0.25));
      for (const GaussianPath& path : paths) {
        const std::vector<float> got = run_path(path, c);
        double worst = 0;  // largest error as a fraction of its bound
        for (std::size_t i = 0; i < got.size(); ++i) {
          const double err = std::abs(double(got[i]) - exact[i].value);
          ASSERT_LE(err, exact[i].bound) << path.describe() << ", seed " << seed << ", " << rbfs << " RBFs, point " << i
                                         << ": " << got[i] << " vs " << exact[i].value;
          worst = std::max(worst, err / exact[i].bound);
        }
        EXPECT_GT(worst, 0.0) << path.describe() << ": float sums that equal the double ones everywhere?";
      }
    }
}

// The vector paths evaluate the same operations per lane in the same order: every width of every
// vector ISA gives the same bits. (The scalar path differs only in the compiler's FMA contraction.)
TEST(RbfIsaPaths, VectorPathsAgreeBitForBitAtEveryWidth) {
  const Cell c = random_cell(77, 64, 500);
  std::vector<float> first;
  std::string first_name;
  int compared = 0;
  for (const GaussianPath& path : runnable_paths()) {
    if (path.isa == Isa::scalar) continue;
    const std::vector<float> got = run_path(path, c);
    if (first.empty()) {
      first = got;
      first_name = path.describe();
      continue;
    }
    ++compared;
    for (std::size_t i = 0; i < got.size(); ++i)
      ASSERT_EQ(got[i], first[i]) << path.describe() << " vs " << first_name << " at point " << i;
  }
  if (!isa_supported(Isa::avx2)) GTEST_SKIP() << "this CPU has no AVX2: no vector path to compare";
  EXPECT_GE(compared, 2) << "the AVX2 path is compiled at several widths";
}

TEST(RbfIsaPaths, TheChoiceIsTheWidestIsaTheCpuHasAndFcvIsaForcesOne) {
  const GaussianPath best = best_gaussian_path();
  const Isa widest = isa_supported(Isa::avx512) ? Isa::avx512 : isa_supported(Isa::avx2) ? Isa::avx2 : Isa::scalar;
  EXPECT_EQ(best.isa, widest);
  EXPECT_EQ(parse_gaussian_path("").isa, widest);
  EXPECT_EQ(parse_gaussian_path("auto").isa, widest);
  EXPECT_EQ(parse_gaussian_path("scalar").isa, Isa::scalar);
  const GaussianPath s16 = parse_gaussian_path("scalar:16");
  EXPECT_EQ(s16.lanes, 16);
  EXPECT_THROW(parse_gaussian_path("sse9"), InputError);
  EXPECT_THROW(parse_gaussian_path("scalar:7"), InputError);  // no such width compiled
  EXPECT_THROW(parse_gaussian_path("avx2:"), InputError);
  EXPECT_THROW(parse_gaussian_path("avx2:x"), InputError);
  for (Isa isa : {Isa::avx2, Isa::avx512}) {
    const std::string name = isa_name(isa);
    if (isa_supported(isa)) {
      EXPECT_EQ(parse_gaussian_path(name).isa, isa) << name;
    } else {
      try {
        parse_gaussian_path(name);
        ADD_FAILURE() << "FCV_ISA=" << name << " accepted on a CPU without it";
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("lacks"), std::string::npos) << e.what();
      }
    }
  }
  // Compiled whether or not this CPU runs them.
  EXPECT_NO_THROW(gaussian_path(Isa::avx2, 16));
  EXPECT_NO_THROW(gaussian_path(Isa::avx512, 32));
}

// octree-cpu under FCV_ISA: the record's code_path names the forced path, and the field matches
// the default path's to float rounding.
TEST(RbfIsaPaths, OctreeCpuReportsItsPathAndAForcedPathGivesTheSameField) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(FCV_TEST_TMP) / ("rbf_isa_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  write_model(dir / "isa_model.json", test::random_model(41));
  const nlohmann::json j = {{"technique", "rbf"}, {"dataset", "gaussian-blob"}, {"model", {{"path", "isa_model.json"}}},
                            {"mode", "slices"},   {"slices", 16},               {"image", {40, 36}},
                            {"octree", {{"epsilon", 1e-3}, {"max_rbfs_per_cell", 20}}}};
  const Scene scene = Scene::parse(j, dir / "isa.scene.json");
  auto render = [&](const char* isa) {
    if (isa) ::setenv("FCV_ISA", isa, 1);
    else ::unsetenv("FCV_ISA");
    auto v = VariantRegistry::find("rbf", "octree-cpu").create();
    v->prepare(scene, RenderSettings{2});
    RenderOutput out = v->render();
    ::unsetenv("FCV_ISA");
    return out;
  };
  const RenderOutput def = render(nullptr);
  EXPECT_EQ(def.code_path, "cpu: " + best_gaussian_path().describe());
  EXPECT_GT(def.counters.at("gaussian_flops"), 0.0);
  EXPECT_EQ(def.counters.at("gaussian_flops"), 25 * def.counters.at("gaussian_lane_slots"));
  double range = 0;
  for (double v : def.field) range = std::max(range, std::abs(v));
  ASSERT_GT(range, 0.0);
  for (const char* isa : {"scalar", "avx2:8", "avx2:32", "avx512"}) {
    const std::string name = std::string(isa).substr(0, std::string(isa).find(':'));
    if (!isa_supported(name == "scalar" ? Isa::scalar : name == "avx2" ? Isa::avx2 : Isa::avx512)) continue;
    const RenderOutput out = render(isa);
    EXPECT_EQ(out.code_path, "cpu: " + parse_gaussian_path(isa).describe() + " (FCV_ISA)") << isa;
    ASSERT_EQ(out.field.size(), def.field.size());
    double worst = 0;
    for (std::size_t i = 0; i < out.field.size(); ++i) worst = std::max(worst, std::abs(out.field[i] - def.field[i]));
    EXPECT_LE(worst, 1e-5 * range) << isa;  // float rounding of sums of at most ~100 terms
  }
}

}  // namespace fcv::rbf::isa_paths_test
