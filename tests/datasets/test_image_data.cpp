// 2D images as data sets (semantic depth of field's input): PNG and EXR read through
// OpenImageIO into a Picture, premultiplied float RGBA; NaN/Inf and impossible sizes rejected
// with the file named; written back by `fcv convert`'s writer.
#include "core/error.h"
#include "datasets/readers.h"
#include "datasets/registry.h"
#include "tests/common/input_error.h"
#include "tests/common/test_files.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace fcv {
namespace {



namespace fs = std::filesystem;
using ::testing::HasSubstr;


Image gradient(int w, int h) {
  Image im(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) im.set(x, y, {float(x) / float(w - 1), float(y) / float(h - 1), 0.25f, 1.0f});
  return im;
}

TEST(ImageData, PngAndExrReadAsPictures) {
  const fs::path dir = testing_files::fresh_test_dir("image_data");
  const Image im = gradient(7, 5);
  write_image(im, dir / "g.exr");
  write_image(im, dir / "g.png");
  EXPECT_EQ(format_of_file(dir / "g.png"), "image");
  const Dataset exr = read_data_file(dir / "g.exr");
  ASSERT_NE(exr.picture(), nullptr);
  EXPECT_STREQ(exr.kind(), "image");
  EXPECT_EQ(exr.picture()->image.width, 7);
  EXPECT_EQ(exr.picture()->image.height, 5);
  EXPECT_EQ(exr.picture()->image.pixels, im.pixels);  // float EXR: exact
  const Dataset png = read_data_file(dir / "g.png");
  for (std::size_t i = 0; i < im.pixels.size(); ++i)
    ASSERT_NEAR(png.picture()->image.pixels[i], im.pixels[i], 0.5 / 255 + 1e-6) << i;  // 8 bits
  write_data_file(exr, dir / "back.exr");
  EXPECT_EQ(read_data_file(dir / "back.exr").picture()->image.pixels, im.pixels);
  EXPECT_THAT(input_error([&] { write_data_file(exr, dir / "back.vti"); }), HasSubstr("cannot write an image as '.vti'"));
}

TEST(ImageData, NonFiniteValuesAreRejectedWithTheirPosition) {
  const fs::path dir = testing_files::fresh_test_dir("image_data");
  Image im = gradient(4, 3);
  im.at(2, 1)[1] = std::numeric_limits<float>::quiet_NaN();
  im.at(3, 2)[0] = std::numeric_limits<float>::infinity();
  write_image(im, dir / "nan.exr");
  const std::string e = input_error([&] { read_data_file(dir / "nan.exr"); });
  EXPECT_THAT(e, HasSubstr("nan.exr"));
  EXPECT_THAT(e, HasSubstr("2 NaN/Inf values, the first at pixel (2, 1)"));
}

TEST(ImageData, ATruncatedOrForeignFileNamesTheFile) {
  const fs::path dir = testing_files::fresh_test_dir("image_data");
  write_image(gradient(16, 16), dir / "ok.png");
  std::ifstream in(dir / "ok.png", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir / "cut.png", std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  EXPECT_THAT(input_error([&] { read_data_file(dir / "cut.png"); }), HasSubstr("cut.png"));
  std::ofstream(dir / "text.png") << "not an image\n";
  EXPECT_THAT(input_error([&] { read_data_file(dir / "text.png"); }), HasSubstr("text.png"));
}

}  // namespace
}  // namespace fcv
