// Peer "opencv-box" of technique "sdof": OpenCV's cv::boxFilter (Debian libopencv-imgproc-dev
// 4.6) in place on each object's canvas as a CV_32FC4 matrix over the canvas's own pixels, normalized,
// BORDER_CONSTANT (0: the canvas is zero outside, the reference's border rule), kernel size the
// integer nearest b (peer_blur.h: OpenCV has no fractional box; for even sizes the anchor sits
// at k / 2, one sample left of the centre). Threads: cv::setNumThreads(settings.threads) before
// every frame (OpenCV's own pool, parallel over row stripes; 0 = OpenCV's default of all cores).
#include "accelerated/sdof/peer_blur.h"
#include "accelerated/sdof/sdof_variant.h"
#include "core/parallel.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <memory>

namespace fcv::sdof {

int peer_box_size(double b) { return std::max(1, int(std::lround(b))); }

void opencv_box_blur(Image& canvas, double b, int threads) {
  const int k = peer_box_size(b);
  if (k == 1 || canvas.width == 0 || canvas.height == 0) return;
  cv::setNumThreads(resolve_threads(threads));
  cv::Mat image(canvas.height, canvas.width, CV_32FC4, canvas.pixels.data());
  cv::boxFilter(image, image, CV_32F, cv::Size(k, k), cv::Point(-1, -1), true, cv::BORDER_CONSTANT);  // in place
}

namespace opencv_box_detail {

class SdofOpenCvBox : public SdofBlurVariant {
 protected:
  BoxBlur box_blur() override {
    return [this](Image& canvas, double b) { opencv_box_blur(canvas, b, threads_); };
  }
  void finish(RenderOutput& out) override { out.code_path = "opencv " CV_VERSION; }
};

}  // namespace opencv_box_detail

FCV_REGISTER_VARIANT_FOR_MODES(sdof_opencv_box, "sdof", "opencv-box",
                               "OpenCV cv::boxFilter, CV_32FC4, BORDER_CONSTANT 0, size the integer nearest b", true,
                               std::vector<std::string>{"render"},
                               [] { return std::make_unique<opencv_box_detail::SdofOpenCvBox>(); });

}  // namespace fcv::sdof
