// fcv report on a fixture result file: every table and chart is written, charts are valid
// PNG and SVG files, tables hold the fixture's numbers.
#include "tests/harness/harness_test_util.h"

#include <gtest/gtest.h>

namespace fcv::test {
namespace {

const std::filesystem::path kFixtures = std::filesystem::path(FCV_SOURCE_ROOT) / "tests" / "harness" / "fixtures";

bool is_png(const std::filesystem::path& f) {
  const std::string s = read_text(f);
  return s.size() > 100 && s.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

bool is_svg(const std::filesystem::path& f) {
  const std::string s = read_text(f);
  return s.size() > 100 && s.find("<svg") != std::string::npos && s.find("</svg>") != std::string::npos;
}

class Report : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(fresh_dir("report"));
    result_ = new CommandResult(run_fcv("report '" + (kFixtures / "results_fixture.json").string() + "' --out '" +
                                        dir_->string() + "' --bench '" + (kFixtures / "bench_fixture.json").string() + "'"));
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete result_;
  }
  static std::filesystem::path* dir_;
  static CommandResult* result_;
};
std::filesystem::path* Report::dir_ = nullptr;
CommandResult* Report::result_ = nullptr;

TEST_F(Report, Succeeds) { EXPECT_EQ(result_->exit_code, 0) << result_->output; }

TEST_F(Report, IndexHoldsATablePerTechniqueWithTheFixturesNumbers) {
  const std::string md = read_text(*dir_ / "index.md");
  for (const char* s : {"## twolevel", "## contour", "## rbf", "neghip", "64×64×64", "shearwarp", "vtk-fixedpoint",
                        "12.5", "38.2", "33.4", "66.6", "41.9", "0.0123", "Test CPU 9000", "BM_TrilinearSample/64",
                        "cannot open display"})
    EXPECT_NE(md.find(s), std::string::npos) << "index.md lacks " << s;
}

TEST_F(Report, ChartsArePngAndSvgPerTechniqueAndDataset) {
  for (const char* stem : {"speed-error-twolevel-neghip", "speed-error-twolevel-tooth_ct", "speed-error-contour-headsq",
                           "speed-error-rbf-gaussian-blob", "stability-neghip-azimuth"}) {
    EXPECT_TRUE(is_png(*dir_ / "charts" / (std::string(stem) + ".png"))) << stem;
    EXPECT_TRUE(is_svg(*dir_ / "charts" / (std::string(stem) + ".svg"))) << stem;
  }
  const std::string md = read_text(*dir_ / "index.md");
  EXPECT_NE(md.find("charts/speed-error-twolevel-neghip.png"), std::string::npos);
  EXPECT_NE(md.find("charts/stability-neghip-azimuth.png"), std::string::npos);
}

TEST_F(Report, StabilityCurveMarksTheBreakdownPoint) {
  const std::string md = read_text(*dir_ / "index.md");
  EXPECT_NE(md.find("breaks down at camera.azimuth = 90"), std::string::npos) << md;
}

TEST_F(Report, LatexTablesHoldTheNumbers) {
  const std::string tex = read_text(*dir_ / "tables" / "twolevel.tex");
  EXPECT_NE(tex.find("\\begin{tabular}"), std::string::npos);
  EXPECT_NE(tex.find("12.5"), std::string::npos);
  EXPECT_NE(tex.find("38.2"), std::string::npos);
  EXPECT_TRUE(std::filesystem::is_regular_file(*dir_ / "tables" / "contour.tex"));
  EXPECT_TRUE(std::filesystem::is_regular_file(*dir_ / "tables" / "rbf.tex"));
  EXPECT_NE(read_text(*dir_ / "tables" / "rbf.tex").find("0.0123"), std::string::npos);
  EXPECT_TRUE(std::filesystem::is_regular_file(*dir_ / "tables" / "stability-twolevel.tex"));
  EXPECT_TRUE(std::filesystem::is_regular_file(*dir_ / "tables" / "benchmarks.tex"));
}

TEST(ReportErrors, MalformedResultsAreExitTwo) {
  const auto dir = fresh_dir("report_bad");
  write_json(dir / "bad.json", {{"suite", "x"}});
  const auto r = run_fcv("report '" + (dir / "bad.json").string() + "' --out '" + (dir / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

}  // namespace
}  // namespace fcv::test
