// The pictures `fcv run --images` saves for outputs that are not images (bench/runner/previews.h).
#include "bench/runner/previews.h"

#include <gtest/gtest.h>

namespace fcv::test {
namespace {

TEST(Previews, AGridShowsItsMiddleSliceAsPanelsOfCellsThenArraysThenTheDoi) {
  RenderOutput out;
  VoxelGrid& g = out.grid;
  g.dims = {3, 2, 3};
  g.cell.assign(g.voxels(), 7);
  g.cell[g.index(0, 0, 1)] = kOutsideCell;                                   // outside, in the middle slice
  g.arrays = {GridArray{"doi", 1, FloatArray(g.voxels(), 0.0f)}, GridArray{"p", 1, FloatArray(g.voxels(), 0.0f)}};
  g.arrays[0].values[g.index(2, 1, 1)] = 1.0f;                               // the DOI's maximum, top right of its panel
  const Image im = preview_picture(out);
  ASSERT_EQ(im.width, 3 * 3 + 2 * 4);
  ASSERT_EQ(im.height, 2);
  EXPECT_EQ(im.at(0, 1)[3], 0.0f);   // (0, 0) is the bottom-left pixel: outside stays transparent
  EXPECT_EQ(im.at(1, 1)[3], 1.0f);   // a cell
  const int doi_x0 = 2 * (3 + 4);     // "p" first, the DOI moved last
  const float* top = im.at(doi_x0 + 2, 0);
  const float* low = im.at(doi_x0 + 1, 0);
  EXPECT_GT(top[0] + top[1] + top[2], low[0] + low[1] + low[2]);  // the ramp's bright end at the maximum
}

TEST(Previews, ImagesPassThroughAndBoxesAreOutlined) {
  RenderOutput out;
  out.boxes = {Box{"a", 2, 2, 6, 5}};
  const Image boxes = preview_picture(out);
  ASSERT_GE(boxes.width, 7);
  EXPECT_EQ(boxes.at(2, 2)[0], 1.0f);   // a corner is drawn
  EXPECT_EQ(boxes.at(4, 3)[0], 0.0f);   // the inside is not
  out.image = Image(4, 3);
  EXPECT_EQ(preview_picture(out).width, 4);
  EXPECT_TRUE(preview_picture(RenderOutput{}).pixels.empty());
}

}  // namespace
}  // namespace fcv::test
