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
    if (png) spec.attribute("oiio:ColorSpace", "linear");  // stored as computed, no transfer curve
    if (!out->open(tmp.string(), spec)) throw InputError(path.string() + ": " + out->geterror());
    std::vector<float> clamped;
    const float* data = image.pixels.data();
    if (png) {  // PNG: clamp to [0,1]; OIIO converts premultiplied RGBA to PNG's straight alpha
      clamped.resize(image.pixels.size());
      std::transform(image.pixels.begin(), image.pixels.end(), clamped.begin(),
                     [](float v) { return std::clamp(v, 0.0f, 1.0f); });
      data = clamped.data();
    }
    if (!out->write_image(OIIO::TypeDesc::FLOAT, data) || !out->close())
      throw InputError(path.string() + ": " + out->geterror());
  });
}

Image read_image(const std::filesystem::path& path) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) fail_input(path.string(), "cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  Image image(spec.width, spec.height);
  std::vector<float> buf(std::size_t(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, buf.data()))
    fail_input(path.string(), in->geterror());
  for (std::size_t p = 0; p < std::size_t(spec.width) * spec.height; ++p) {
    for (int c = 0; c < 4; ++c) {
      float v;
      if (spec.nchannels == 1) v = c < 3 ? buf[p] : 1.0f;
      else if (c < spec.nchannels) v = buf[p * spec.nchannels + c];
      else v = 1.0f;
      image.pixels[p * 4 + c] = v;
    }
  }
  return image;
}

}  // namespace fcv
