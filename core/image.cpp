#include "core/image.h"

#include "core/error.h"
#include "core/files.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>

namespace fcv {

static std::string lower_extension(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e;
}

void write_image(const Image& image, const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  if (ext != ".png" && ext != ".exr")
    fail_input(path.string(), "unsupported image extension '" + ext + "', expected .png or .exr");
  if (image.width <= 0 || image.height <= 0) fail_input(path.string(), "cannot write an empty image");
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    auto out = OIIO::ImageOutput::create(tmp.string());
    if (!out) throw InputError(path.string() + ": cannot create image writer: " + OIIO::geterror());
    const bool png = ext == ".png";
    OIIO::ImageSpec spec(image.width, image.height, 4, png ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
    if (png) {
      spec.attribute("oiio:ColorSpace", "linear");  // stored as computed, no transfer curve
      // PNG stores straight (unassociated) alpha. We divide by alpha here in float and tell OIIO
      // the data is already unassociated: OIIO's own conversion quantizes the premultiplied
      // colour to 8 bits before dividing, which loses up to ~1.5 steps on semi-transparent pixels.
      spec.attribute("oiio:UnassociatedAlpha", 1);
    }
    if (!out->open(tmp.string(), spec)) throw InputError(path.string() + ": " + out->geterror());
    std::vector<float> straight;
    const float* data = image.pixels.data();
    if (png) {  // PNG: straight alpha, clamped to [0,1]
      straight.resize(image.pixels.size());
      for (std::size_t p = 0; p < image.pixels.size(); p += 4) {
        const float a = std::clamp(image.pixels[p + 3], 0.0f, 1.0f);
        for (int c = 0; c < 3; ++c) straight[p + c] = a > 0 ? std::clamp(image.pixels[p + c] / a, 0.0f, 1.0f) : 0.0f;
        straight[p + 3] = a;
      }
      data = straight.data();
    }
    if (!out->write_image(OIIO::TypeDesc::FLOAT, data) || !out->close())
      throw InputError(path.string() + ": " + out->geterror());
  });
}

Image read_image(const std::filesystem::path& path) {
  // Files with straight alpha (PNG) are read unassociated and premultiplied here in float (see
  // write_image); OIIO's own conversion works on the 8-bit values.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path.string(), &config);
  if (!in) fail_input(path.string(), "cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  const bool straight = spec.get_int_attribute("oiio:UnassociatedAlpha", 0) != 0;
  // A header's size is checked before anything is allocated (a corrupt or hostile file).
  constexpr long kMaxSide = 65536, kMaxPixels = 1L << 28;
  if (spec.width < 1 || spec.height < 1 || spec.width > kMaxSide || spec.height > kMaxSide ||
      long(spec.width) * long(spec.height) > kMaxPixels || spec.nchannels < 1 || spec.nchannels > 64)
    fail_input(path.string(), "image size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + "x" +
                                  std::to_string(spec.nchannels) + ": expected 1 to 65536 pixels a side, at most 2^28 pixels, 1 to 64 channels");
  Image image(spec.width, spec.height);
  std::vector<float> buf(std::size_t(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, buf.data()))
    fail_input(path.string(), in->geterror());
  const int nc = spec.nchannels;
  for (std::size_t p = 0; p < std::size_t(spec.width) * spec.height; ++p) {
    const float* src = &buf[p * std::size_t(nc)];
    float* dst = &image.pixels[p * 4];
    if (nc <= 2) {  // grey, or grey + alpha
      dst[0] = dst[1] = dst[2] = src[0];
      dst[3] = nc == 2 ? src[1] : 1.0f;
    } else {
      for (int c = 0; c < 4; ++c) dst[c] = c < nc ? src[c] : 1.0f;
    }
    if (straight && nc != 1 && nc != 3)
      for (int c = 0; c < 3; ++c) dst[c] *= dst[3];
  }
  return image;
}

}  // namespace fcv
