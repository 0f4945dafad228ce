// What the variants "octree-opencl" and "octree-opencl-half" (octree_opencl.cpp) expose besides
// their registration: the kernels' source and hooks for the tests in tests/rbf.
//
// Every frame says which code ran (RenderOutput::code_path "opencl: <platform> / <device>", or
// "cpu") and, when it is not the variant's own kernels, why (RenderOutput::fallback: "no OpenCL
// platform", "no OpenCL device on ...", "this build has no OpenCL ..."). A fallback is only for a
// machine without OpenCL: a kernel that does not build (or lacks an entry point) is a bug, and
// prepare() throws std::runtime_error with the build log instead of rendering with the CPU.
#pragma once
#include <optional>
#include <string>

namespace fcv::rbf {

// The OpenCL C source of the "reconstruct" and "gradient" kernels (empty in a build without OpenCL).
const std::string& opencl_kernel_source();

// Test hooks, read by every later prepare() of an OpenCL variant; tests set them and restore them.
struct OpenClTestHooks {
  std::optional<std::string> kernel_source;  // built instead of opencl_kernel_source()
  bool hide_platforms = false;               // behave as if clGetPlatformIDs found no platform
};
OpenClTestHooks& opencl_test_hooks();

}  // namespace fcv::rbf
