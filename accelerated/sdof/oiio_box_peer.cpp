// Peers "oiio-box" and "oiio-box-2d" of technique "sdof": OpenImageIO's ImageBufAlgo::convolve
// (OIIO 2.4) with box kernels from ImageBufAlgo::make_kernel("box", ...), normalized, on each
// object's canvas copied into a 4-channel float ImageBuf with a zero border (OIIO's convolve
// clamps at the image edge; the border makes it read zeros outside). OIIO 2.4 has no box blur
// of its own and no separable convolve, so the speed-aware way is two 1D passes: "oiio-box"
// convolves with a k x 1 kernel, then a 1 x k one; "oiio-box-2d" is the plain k x k kernel (the
// issue's "OIIO 2D convolution"). k = peer_box_size(b) (peer_blur.h; OIIO makes even sizes odd,
// k + 1).
// OIIO treats RGBA as premultiplied, as the canvases are; a convolution is linear per channel
// either way. Threads: convolve's nthreads argument (0 = OIIO's pool of all cores).
#include "accelerated/sdof/peer_blur.h"
#include "accelerated/sdof/sdof_variant.h"
#include "core/parallel.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

namespace fcv::sdof {

namespace oiio_box_detail {

constexpr int kOiioChannels = 4;

OIIO::ROI canvas_roi(const Image& canvas) { return OIIO::ROI(0, canvas.width, 0, canvas.height, 0, 1, 0, kOiioChannels); }

// The canvas inside a zero border of `pad` pixels on each side, in the canvas's coordinates
// (data window [-pad, w + pad) x [-pad, h + pad)): OIIO's convolve clamps at the data window's
// edge (it repeats the edge pixels), so zero outside takes an explicit border, as an OIIO user
// wanting black edges would add.
OIIO::ImageBuf padded(const Image& canvas, int pad) {
  OIIO::ImageSpec spec(canvas.width + 2 * pad, canvas.height + 2 * pad, kOiioChannels, OIIO::TypeDesc::FLOAT);
  spec.x = -pad;
  spec.y = -pad;
  OIIO::ImageBuf buf(spec, OIIO::InitializePixels::Yes);
  if (!buf.set_pixels(canvas_roi(canvas), OIIO::TypeDesc::FLOAT, canvas.pixels.data()))
    throw std::runtime_error("sdof/oiio-box: set_pixels: " + buf.geterror());
  return buf;
}

OIIO::ImageBuf box_kernel(int width, int height) {
  OIIO::ImageBuf kernel = OIIO::ImageBufAlgo::make_kernel("box", float(width), float(height), 1.0f, true);
  if (kernel.has_error()) throw std::runtime_error("sdof/oiio-box: make_kernel: " + kernel.geterror());
  return kernel;
}

void convolve_into(OIIO::ImageBuf& dst, const OIIO::ImageBuf& src, const OIIO::ImageBuf& kernel, OIIO::ROI roi, int threads) {
  if (!OIIO::ImageBufAlgo::convolve(dst, src, kernel, true, roi, resolve_threads(threads)))
    throw std::runtime_error("sdof/oiio-box: convolve: " + dst.geterror());
}

// The result's canvas region back into the canvas's pixels.
void copy_back(const OIIO::ImageBuf& result, Image& canvas) {
  if (!result.get_pixels(canvas_roi(canvas), OIIO::TypeDesc::FLOAT, canvas.pixels.data()))
    throw std::runtime_error("sdof/oiio-box: get_pixels: " + result.geterror());
}

}  // namespace oiio_box_detail

void oiio_box_blur(Image& canvas, double b, int threads) {
  using namespace oiio_box_detail;
  const int k = peer_box_size(b);
  if (k == 1 || canvas.width == 0 || canvas.height == 0) return;
  const int pad = k / 2 + 1;
  const OIIO::ImageBuf src = padded(canvas, pad);
  OIIO::ImageBuf rows, columns;
  // Rows over the canvas's columns and all padded rows (the zero rows the column pass reads).
  convolve_into(rows, src, box_kernel(k, 1), OIIO::ROI(0, canvas.width, -pad, canvas.height + pad, 0, 1, 0, kOiioChannels), threads);
  convolve_into(columns, rows, box_kernel(1, k), canvas_roi(canvas), threads);
  copy_back(columns, canvas);
}

void oiio_box_2d_blur(Image& canvas, double b, int threads) {
  using namespace oiio_box_detail;
  const int k = peer_box_size(b);
  if (k == 1 || canvas.width == 0 || canvas.height == 0) return;
  const OIIO::ImageBuf src = padded(canvas, k / 2 + 1);
  OIIO::ImageBuf result;
  convolve_into(result, src, box_kernel(k, k), canvas_roi(canvas), threads);
  copy_back(result, canvas);
}

namespace oiio_box_detail {

class SdofOiioBox : public SdofBlurVariant {
 public:
  explicit SdofOiioBox(bool two_d) : two_d_(two_d) {}

 protected:
  BoxBlur box_blur() override {
    if (two_d_) return [this](Image& canvas, double b) { oiio_box_2d_blur(canvas, b, threads_); };
    return [this](Image& canvas, double b) { oiio_box_blur(canvas, b, threads_); };
  }
  void finish(RenderOutput& out) override { out.code_path = std::string("openimageio ") + OIIO_VERSION_STRING; }

 private:
  bool two_d_;
};

}  // namespace oiio_box_detail

FCV_REGISTER_VARIANT_FOR_MODES(sdof_oiio_box, "sdof", "oiio-box",
                               "OpenImageIO ImageBufAlgo::convolve, a k x 1 then a 1 x k box kernel (k the integer nearest b)",
                               true, std::vector<std::string>{"render"},
                               [] { return std::make_unique<oiio_box_detail::SdofOiioBox>(false); });
FCV_REGISTER_VARIANT_FOR_MODES(sdof_oiio_box_2d, "sdof", "oiio-box-2d",
                               "OpenImageIO ImageBufAlgo::convolve with one k x k box kernel (k the integer nearest b)",
                               true, std::vector<std::string>{"render"},
                               [] { return std::make_unique<oiio_box_detail::SdofOiioBox>(true); });

}  // namespace fcv::sdof
