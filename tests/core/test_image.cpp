// Image files (core/image.h): EXR round trips exactly, PNG within one 8-bit step, unsupported
// extensions and failed writes are InputErrors that leave no file behind.
#include "core/error.h"
#include "core/image.h"

#include <OpenImageIO/imageio.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

using namespace fcv;
namespace fs = std::filesystem;
using ::testing::HasSubstr;

namespace {

// A fresh empty folder under the build tree's test scratch space.
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(FCV_TEST_TMP) / "core_image" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename());
  return out;
}

// Valid premultiplied RGBA (colour <= alpha), including fully transparent and opaque pixels.
Image premultiplied_image(int w, int h) {
  Image im(w, h);
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> u(0, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float a = u(rng);
      if (x == 0) a = 0;
      if (x == 1) a = 1;
      im.set(x, y, {u(rng) * a, u(rng) * a, u(rng) * a, a});
    }
  return im;
}

}  // namespace

TEST(ImageIO, ExrRoundTripIsExact) {
  const fs::path dir = scratch("exr");
  Image im = premultiplied_image(13, 7);
  im.pixels[5] = 3.75f;    // values above 1 and below 0 survive in EXR
  im.pixels[6] = -0.125f;
  write_image(im, dir / "a.exr");
  const Image back = read_image(dir / "a.exr");
  ASSERT_EQ(back.width, 13);
  ASSERT_EQ(back.height, 7);
  EXPECT_EQ(back.pixels, im.pixels);
  EXPECT_EQ(files_in(dir), std::vector<fs::path>{"a.exr"});  // no temporary left
}

TEST(ImageIO, PngRoundTripWithinOneStep) {
  const fs::path dir = scratch("png");
  const Image im = premultiplied_image(16, 9);
  write_image(im, dir / "b.PNG");  // the extension is case-insensitive
  const Image back = read_image(dir / "b.PNG");
  ASSERT_EQ(back.width, 16);
  ASSERT_EQ(back.height, 9);
  double worst = 0;
  for (std::size_t i = 0; i < im.pixels.size(); ++i) worst = std::max(worst, double(std::abs(back.pixels[i] - im.pixels[i])));
  EXPECT_LE(worst, 1.0 / 255 + 1e-6);
  // Opaque pixels (column 1) only round to the nearest 8-bit step.
  for (int y = 0; y < 9; ++y)
    for (int c = 0; c < 4; ++c) EXPECT_LE(std::abs(back.at(1, y)[c] - im.at(1, y)[c]), 0.5 / 255 + 1e-6);
  // Row order: the top row of the image is the top row of the file.
  EXPECT_NEAR(back.at(1, 0)[3], 1.0f, 1e-6);
}

TEST(ImageIO, PngClampsOutOfRangeValues) {
  const fs::path dir = scratch("png_clamp");
  Image im(2, 1);
  im.set(0, 0, {2, -1, 0.5f, 1});
  im.set(1, 0, {0, 0, 0, 1});
  write_image(im, dir / "c.png");
  const Image back = read_image(dir / "c.png");
  EXPECT_FLOAT_EQ(back.at(0, 0)[0], 1);
  EXPECT_FLOAT_EQ(back.at(0, 0)[1], 0);
  EXPECT_NEAR(back.at(0, 0)[2], 0.5f, 1.0 / 255);
}

TEST(ImageIO, UnsupportedExtensionIsInputErrorAndWritesNothing) {
  const fs::path dir = scratch("bad_ext");
  try {
    write_image(Image(4, 4), dir / "d.jpg");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("d.jpg"));
    EXPECT_THAT(e.what(), HasSubstr(".jpg"));
  }
  EXPECT_THROW(write_image(Image(4, 4), dir / "noext"), InputError);
  EXPECT_TRUE(files_in(dir).empty());
}

TEST(ImageIO, FailedWritesLeaveNoFileBehind) {
  const fs::path dir = scratch("failed");
  // Empty image.
  EXPECT_THROW(write_image(Image(0, 0), dir / "e.png"), InputError);
  // Missing output folder.
  try {
    write_image(Image(2, 2), dir / "missing" / "f.png");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("does not exist"));
  }
  EXPECT_TRUE(files_in(dir).empty());
  // The target is a folder: the temporary is written, the rename fails, the temporary goes.
  fs::create_directory(dir / "g.exr");
  EXPECT_ANY_THROW(write_image(Image(2, 2), dir / "g.exr"));
  EXPECT_EQ(files_in(dir), std::vector<fs::path>{"g.exr"});
  EXPECT_TRUE(fs::is_directory(dir / "g.exr"));
}

TEST(ImageIO, OverwriteReplacesAtomically) {
  const fs::path dir = scratch("overwrite");
  Image a(3, 2), b(3, 2);
  a.set(0, 0, {1, 0, 0, 1});
  b.set(0, 0, {0, 1, 0, 1});
  write_image(a, dir / "h.exr");
  write_image(b, dir / "h.exr");
  EXPECT_EQ(read_image(dir / "h.exr").pixels, b.pixels);
  EXPECT_EQ(files_in(dir).size(), 1u);
}

TEST(ImageIO, ReadMissingFileIsInputError) {
  const fs::path dir = scratch("missing");
  try {
    read_image(dir / "nope.png");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("nope.png"));
  }
}

TEST(ImageIO, ReadsGreyAndGreyAlphaFiles) {
  // Files fcv did not write: 1-channel grey and 2-channel grey + (straight) alpha PNGs.
  const fs::path dir = scratch("grey");
  for (int nc : {1, 2}) {
    const fs::path file = dir / ("g" + std::to_string(nc) + ".png");
    auto out = OIIO::ImageOutput::create(file.string());
    ASSERT_TRUE(out);
    OIIO::ImageSpec spec(2, 1, nc, OIIO::TypeDesc::UINT8);
    if (nc == 2) spec.alpha_channel = 1;
    ASSERT_TRUE(out->open(file.string(), spec));
    const unsigned char px[4] = {255, 128, 51, 255};  // nc 1: two grey pixels; nc 2: (grey, alpha) pairs
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, px));
    ASSERT_TRUE(out->close());
    const Image im = read_image(file);
    if (nc == 1) {
      EXPECT_FLOAT_EQ(im.at(0, 0)[0], 1);
      EXPECT_FLOAT_EQ(im.at(1, 0)[2], 128 / 255.0f);
      EXPECT_FLOAT_EQ(im.at(1, 0)[3], 1);
    } else {
      // Premultiplied on reading: grey 1.0 at alpha 128/255, grey 0.2 at alpha 1.
      EXPECT_NEAR(im.at(0, 0)[0], 128 / 255.0f, 1e-6);
      EXPECT_NEAR(im.at(0, 0)[1], 128 / 255.0f, 1e-6);
      EXPECT_NEAR(im.at(0, 0)[3], 128 / 255.0f, 1e-6);
      EXPECT_NEAR(im.at(1, 0)[2], 0.2f, 1e-6);
      EXPECT_NEAR(im.at(1, 0)[3], 1.0f, 1e-6);
    }
  }
}
