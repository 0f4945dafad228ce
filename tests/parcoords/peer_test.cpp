// The parcoords peers (accelerated/parcoords/vtk_chart_peer.cpp, plotly_peer.cpp): each draws a
// small random table without brushes (every DOI 0: the colour and opacity model both peers share
// with fcv exactly, see docs/techniques/parcoords.md "Peers") and its image must resemble fcv's
// reference: a PSNR and a Pearson correlation of the luminance at least the peer's bounds
// (bounds_of), where a blank frame (axes only) scores far lower (checked as a negative control). Setups a
// peer gives up on must fail in prepare with an InputError naming the field. Every test name
// holds "Peer" (the sanitizer preset leaves them out: child processes, a browser).
// Skips (GTEST_SKIP, with the reason) when the fcv executable (the VTK peer's child), xvfb-run
// (no $DISPLAY), chromium, node or peers/plotly/node_modules are missing.
#include "core/error.h"
#include "core/files.h"
#include "core/metrics.h"
#include "core/registry.h"
#include "tests/parcoords/parcoords_test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace fcv::test::peer_test {
namespace {

using nlohmann::json;

// Bounds per peer, measured on this scene (docs/techniques/parcoords.md "Peers"): vtk-chart
// 22.8 dB and a luminance correlation of 0.93, plotly 17.3 dB and 0.83 (both draw aliased 1-px
// GL lines: darker on diagonals than fcv's exact coverage); the axes alone score 10.3 dB and 0.31.
struct Bounds {
  double psnr_db, correlation;
};
Bounds bounds_of(const std::string& variant) { return variant == "vtk-chart" ? Bounds{20.0, 0.85} : Bounds{15.0, 0.75}; }

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::string p = path;
  for (std::size_t start = 0; start <= p.size();) {
    const std::size_t end = std::min(p.find(':', start), p.size());
    if (end > start && std::filesystem::exists(std::filesystem::path(p.substr(start, end - start)) / program)) return true;
    start = end + 1;
  }
  return false;
}

std::string why_no_vtk() {
  if (!std::filesystem::exists(FCV_EXE)) return std::string("the fcv executable (") + FCV_EXE + ") is not built: the VTK peer renders in a child fcv";
  const char* display = std::getenv("DISPLAY");
  if (!(display && *display) && !on_path("xvfb-run")) return "no $DISPLAY and no xvfb-run (apt-get install xvfb xauth)";
  return "";
}

std::string why_no_plotly() {
  const auto dir = fcv_root() / "peers" / "plotly" / "node_modules";
  if (!on_path("node")) return "no node on PATH";
  if (!std::filesystem::exists(dir / "puppeteer-core") || !std::filesystem::exists(dir / "plotly.js-dist-min"))
    return "no " + dir.string() + " (npm ci in peers/plotly; scripts/install-deps.sh)";
  const char* c = std::getenv("FCV_CHROMIUM");
  const std::string chromium = c && *c ? c : "/usr/bin/chromium";
  if (!std::filesystem::exists(chromium)) return "no chromium at " + chromium + " (apt-get install chromium; scripts/install-deps.sh)";
  return "";
}

class ParcoordsPeer : public ::testing::Test {
 protected:
  // The VTK peer runs in a child fcv process (bench/runner/peer_process.h): this program is not fcv.
  static void SetUpTestSuite() { ::setenv("FCV_PEER_EXE", FCV_EXE, 0); }
};

json small_scene() {
  return {{"technique", "parcoords"}, {"dataset", "table:rows=1000,dims=5,seed=11"}, {"image", {320, 240}}, {"padding", 16}, {"line_width", 1}};
}


// Pearson correlation of the luminance of two images of one size.
double correlation(const Image& a, const Image& b) {
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  const std::size_t n = std::size_t(a.width) * std::size_t(a.height);
  for (std::size_t i = 0; i < n; ++i) {
    const float* p = &a.pixels[4 * i];
    const float* q = &b.pixels[4 * i];
    const double x = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2], y = 0.2126 * q[0] + 0.7152 * q[1] + 0.0722 * q[2];
    sa += x, sb += y, saa += x * x, sbb += y * y, sab += x * y;
  }
  const double cov = sab - sa * sb / double(n), va = saa - sa * sa / double(n), vb = sbb - sb * sb / double(n);
  return va > 0 && vb > 0 ? cov / std::sqrt(va * vb) : 0.0;
}

void expect_resembles_reference(const std::string& variant) {
  const json scene = small_scene();
  const RenderOutput ref = render_parcoords("reference", scene, 1, true);
  const RenderOutput peer = render_parcoords(variant, scene, 1, true);
  ASSERT_EQ(peer.image.width, ref.image.width);
  ASSERT_EQ(peer.image.height, ref.image.height);
  const double psnr = compare_images(ref.image, peer.image).psnr_db;
  const double corr = correlation(ref.image, peer.image);
  ::testing::Test::RecordProperty("psnr_db", std::to_string(psnr));
  ::testing::Test::RecordProperty("correlation", std::to_string(corr));
  std::cout << variant << ": PSNR " << psnr << " dB, luminance correlation " << corr << " against the reference\n";
  const Bounds b = bounds_of(variant);
  EXPECT_GE(psnr, b.psnr_db);
  EXPECT_GE(corr, b.correlation);
  // negative control: the axes alone (no lines) must fail both bounds
  json blank = scene;
  blank["line_width"] = 0;
  const RenderOutput axes_only = render_parcoords("reference", blank, 1, true);
  EXPECT_LT(compare_images(ref.image, axes_only.image).psnr_db, b.psnr_db);
  EXPECT_LT(correlation(ref.image, axes_only.image), b.correlation);
  EXPECT_EQ(peer.counters.at("rows_left_out"), 0);
}

// prepare() must throw an InputError whose message names `field` and `words`.
void expect_gives_up(const std::string& variant, const json& scene, const std::string& field, const std::string& words) {
  auto v = VariantRegistry::find("parcoords", variant).create();
  try {
    v->prepare(Scene::parse(scene, "peer_test.json"), RenderSettings{1});
    ADD_FAILURE() << variant << " accepted a scene it should give up on (" << field << ")";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(field), std::string::npos) << m;
    EXPECT_NE(m.find(words), std::string::npos) << m;
  }
}

TEST_F(ParcoordsPeer, VtkChartResemblesTheReference) {
  if (const auto why = why_no_vtk(); !why.empty()) GTEST_SKIP() << why;
  expect_resembles_reference("vtk-chart");
}

TEST_F(ParcoordsPeer, VtkChartGivesUpWithAClearError) {
  if (const auto why = why_no_vtk(); !why.empty()) GTEST_SKIP() << why;
  json density = small_scene();
  density["blend"] = "density";
  expect_gives_up("vtk-chart", density, "blend", "over blending only");
  json no_lines = small_scene();
  no_lines["line_width"] = 0;
  expect_gives_up("vtk-chart", no_lines, "line_width", "width > 0");
}

TEST_F(ParcoordsPeer, PlotlyResemblesTheReference) {
  if (const auto why = why_no_plotly(); !why.empty()) GTEST_SKIP() << why;
  expect_resembles_reference("plotly");
}

// These are checked before the browser starts: no chromium needed.
TEST_F(ParcoordsPeer, PlotlyGivesUpWithAClearError) {
  json density = small_scene();
  density["blend"] = "density";
  expect_gives_up("plotly", density, "blend", "over blending only");
  json many_axes = small_scene();
  many_axes["dataset"] = "table:rows=10,dims=60";
  expect_gives_up("plotly", many_axes, "axes", "2 to 59 axes");
  json many_rows = small_scene();
  many_rows["dataset"] = "table:rows=300001,dims=2";
  expect_gives_up("plotly", many_rows, "dataset", "gives up above 300000 rows");
}

TEST_F(ParcoordsPeer, PlotlyWithoutItsRuntimeFailsNamingTheInstallStep) {
  ::setenv("FCV_CHROMIUM", "/nonexistent/chromium", 1);
  auto v = VariantRegistry::find("parcoords", "plotly").create();
  try {
    v->prepare(Scene::parse(small_scene(), "peer_test.json"), RenderSettings{1});
    ADD_FAILURE() << "prepared without a browser";
  } catch (const std::exception& e) {
    const std::string m = e.what();
    EXPECT_TRUE(m.find("chromium") != std::string::npos || m.find("npm ci") != std::string::npos) << m;
  }
  ::unsetenv("FCV_CHROMIUM");
}

}  // namespace
}  // namespace fcv::test::peer_test
