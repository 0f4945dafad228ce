// The VTK peers through fcv run: they render the same view as the reference (same
// orientation, similar image), are marked as peers, and run under xvfb-run without a display.
#include "tests/harness/harness_test_util.h"

#include <gtest/gtest.h>

#include <cstdlib>

namespace fcv::test {
namespace {

bool can_open_display() {
  const char* display = std::getenv("DISPLAY");
  return (display && *display) || std::system("command -v xvfb-run > /dev/null 2>&1") == 0;
}

TEST(Peers, VtkMappersRenderTheReferencesView) {
  if (!can_open_display()) GTEST_SKIP() << "no DISPLAY and no xvfb-run (apt-get install xvfb)";
  const auto dir = fresh_dir("peers");
  const nlohmann::json scene = {{"technique", "twolevel"},
                                {"dataset", "neghip"},
                                {"camera", {{"azimuth", 30}, {"elevation", 20}}},
                                {"image", {64, 48}},
                                {"objects", {{{"label", 1}, {"mode", "dvr"}}}},
                                {"budget", {{"psnr_db_min", 20}}}};
  write_json(dir / "peers.json",
             {{"repeat", 2}, {"cases", {{{"name", "neghip-dvr"}, {"scene", scene}, {"variants", {"vtk-fixedpoint", "vtk-gpu"}}}}}});
  const auto r = run_fcv("run '" + (dir / "peers.json").string() + "' --out '" + (dir / "r.json").string() + "' --images '" +
                         (dir / "img").string() + "'");
  const auto results = read_json(dir / "r.json");
  ASSERT_EQ(results["records"].size(), 3u) << r.output;
  for (std::size_t i = 1; i < 3; ++i) {
    const auto& rec = results["records"][i];
    ASSERT_FALSE(rec["failed"].get<bool>()) << rec["variant"] << ": " << rec.value("message", "") << "\n" << r.output;
    EXPECT_TRUE(rec["peer"].get<bool>());
    EXPECT_GT(rec["model_bytes"].get<double>(), 0);
    // A mirrored or rotated view of neghip would be far below this; the models differ (bench/README.md).
    EXPECT_GT(rec["error"]["ssim"].get<double>(), 0.6) << rec["variant"] << " " << rec["error"].dump();
  }
  const char* display = std::getenv("DISPLAY");
  if (!(display && *display)) {
    EXPECT_NE(r.output.find("xvfb-run"), std::string::npos) << r.output;
  }
}

}  // namespace
}  // namespace fcv::test
