// The OpenCL box filter of the sdof variant "opencl" (opencl_variant.cpp): the generalized box of
// size b (box_taps, fast_blur.h) as running sums in one OpenCL kernel, run once along the rows
// and once along the columns, a work-item per line. Portable OpenCL C (float only, no fp64), run
// on PoCL's CPU device here.
//
// The window sum is a float sum updated by one add and one subtract per pixel; it is
// compensated (Kahan: the rounding error of each update carried into the next), so it does not
// drift with the line length. Against box_blur_reference: |error| <= kOpenClErrorUlps
// FLT_EPSILON max|canvas| (two passes, each rounding the compensated sum and the weighted output).
//
// Without an OpenCL platform or device, or in a build without OpenCL (FCV_WITH_OPENCL=OFF), the
// blur runs the CPU running sums (box_blur_running_sums), `fallback()` says why and `code_path()`
// is "cpu"; with a device code_path is "opencl: <platform> / <device>". A kernel that does not
// build is a bug, not a missing platform: the constructor throws std::runtime_error with the log.
#pragma once
#include "core/image.h"

#include <memory>
#include <string>

namespace fcv::sdof {

constexpr double kOpenClErrorUlps = 4.0;

// Test hook read by every later OpenClBoxBlur: behave as if clGetPlatformIDs found no platform.
struct SdofOpenClHooks {
  bool hide_platforms = false;
};
SdofOpenClHooks& sdof_opencl_test_hooks();

class OpenClBoxBlur {
 public:
  explicit OpenClBoxBlur(int threads);
  ~OpenClBoxBlur();
  OpenClBoxBlur(const OpenClBoxBlur&) = delete;
  OpenClBoxBlur& operator=(const OpenClBoxBlur&) = delete;

  // In place, the canvas zero outside.
  void blur(Image& canvas, double b);
  const std::string& code_path() const;
  const std::string& fallback() const;  // empty: the OpenCL kernels ran

 private:
  struct Device;
  int threads_;
  std::string code_path_ = "cpu";
  std::string fallback_;
  std::unique_ptr<Device> device_;
};

}  // namespace fcv::sdof
