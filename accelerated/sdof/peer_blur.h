// The peers' box filters on the sdof canvases (premultiplied float RGBA, zero outside), each
// configured as its own users would for speed. Neither library has a box of non-integer size:
// both use k = peer_box_size(b), the integer nearest b, so at fractional b (and at even b, whose
// generalized box has half-weight border samples) they compute a different filter, and their
// error against the reference is what it is.
//
//   opencv_box_peer.cpp  cv::boxFilter, CV_32FC4, normalize, BORDER_CONSTANT 0, anchor (-1, -1):
//                        for even k OpenCV's centre is k / 2, so the window covers offsets
//                        -k/2 .. k/2 - 1 (one more sample left/above than right/below).
//                        Threads: cv::setNumThreads.
//   oiio_box_peer.cpp    ImageBufAlgo::convolve with make_kernel("box", ...): OIIO rounds a
//                        kernel up to odd resolution centred on the pixel, so even k becomes the
//                        k + 1 box. Separable (a k x 1 then a 1 x k kernel: "oiio-box") or one
//                        k x k kernel ("oiio-box-2d"). convolve clamps at the image's edge, so the
//                        canvas is copied into a buffer with a zero border first (the reference's
//                        border rule). Threads: convolve's nthreads.
#pragma once
#include "core/image.h"

namespace fcv::sdof {

// The integer box size the peers use for b (>= 1; 1 = the identity).
int peer_box_size(double b);

void opencv_box_blur(Image& canvas, double b, int threads);
void oiio_box_blur(Image& canvas, double b, int threads);
void oiio_box_2d_blur(Image& canvas, double b, int threads);

}  // namespace fcv::sdof
