// Axis histograms (reference/parcoords/axis_histograms.h): the counts against a count by hand,
// NaN cells left out, and the bars drawn where the layout puts them (right of each axis, left of
// the last, length proportional to the count) for every variant alike.
#include "core/error.h"
#include "core/registry.h"
#include "reference/parcoords/axis_histograms.h"
#include "reference/parcoords/parcoords_scene.h"
#include "tests/parcoords/parcoords_test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace fcv::test {
namespace {

using nlohmann::json;

json scene_json(int bins) {
  json j = {{"technique", "parcoords"}, {"dataset", "table:rows=500,dims=3,seed=4,nan=0.1"}, {"image", {200, 100}}, {"padding", 10},
            {"line_width", 0}, {"axis_width", 0}, {"axis_color", {1, 1, 1}}};
  if (bins > 0) j["histogram_bins"] = bins;
  return j;
}

parcoords::ParcoordsScene load(const json& j, int threads = 1) { return parcoords::load_parcoords_scene(Scene::parse(j, "test.json"), threads); }


TEST(AxisHistograms, CountsEqualACountByHandWithNanCellsLeftOut) {
  const auto s = load(scene_json(8), 2);
  ASSERT_EQ(s.histograms.size(), 3u);
  for (std::size_t a = 0; a < 3; ++a) {
    std::vector<double> by_hand(8, 0.0);
    double present = 0;
    for (std::size_t r = 0; r < s.table->rows(); ++r) {
      const double y = s.y(a, r);
      if (std::isnan(y)) continue;
      ++present;
      by_hand[std::size_t(std::min(7.0, std::floor(y * 8)))] += 1;
    }
    EXPECT_EQ(s.histograms[a], by_hand) << "axis " << a;
    EXPECT_LT(present, double(s.table->rows()));  // nan=0.1 blanked some cells
  }
  EXPECT_TRUE(load(scene_json(0)).histograms.empty());
}

TEST(AxisHistograms, BarsLieBesideTheirAxesWithLengthsProportionalToTheCounts) {
  const auto s = load(scene_json(4));
  const Image with = render_parcoords("reference", scene_json(4)).image, without = render_parcoords("reference", scene_json(0)).image;
  double top = 0;
  for (const auto& h : s.histograms)
    for (double c : h) top = std::max(top, c);
  const int narrowest = s.layout.axis_x[1] - s.layout.axis_x[0];
  for (std::size_t a = 0; a < 3; ++a)
    for (int b = 0; b < 4; ++b) {
      const int y = int(s.layout.pixel_y((b + 0.5) / 4));
      const double len = 0.4 * narrowest * s.histograms[a][std::size_t(b)] / top;
      const int dir = a < 2 ? 1 : -1, x = s.layout.axis_x[a];
      // a pixel well inside the bar is lighter than without histograms, one past its end is not
      if (len > 2) {
        EXPECT_GT(with.at(x + dir * 1 - (dir < 0), y)[0], without.at(x + dir * 1 - (dir < 0), y)[0] + 0.1f) << a << " " << b;
      }
      const int past = x + dir * int(std::ceil(len) + 1) - (dir < 0);
      EXPECT_EQ(with.at(past, y)[0], without.at(past, y)[0]) << a << " " << b;
    }
  // the fast variants draw the same bars (finish_frame is shared): the images agree where no line is
  EXPECT_EQ(std::memcmp(render_parcoords("scanline", scene_json(4)).image.pixels.data(), with.pixels.data(), with.pixels.size() * sizeof(float)), 0);
}

TEST(AxisHistograms, BadBinCountsAndOpacitiesNameTheField) {
  json j = scene_json(4);
  j["histogram_bins"] = -1;
  try {
    load(j);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("histogram_bins"), std::string::npos) << e.what();
  }
  j = scene_json(4);
  j["histogram_opacity"] = 2;
  EXPECT_THROW(load(j), InputError);
}

}  // namespace
}  // namespace fcv::test
