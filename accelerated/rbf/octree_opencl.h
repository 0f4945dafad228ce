// What the variants "octree-opencl" and "octree-opencl-half" (octree_opencl.cpp) expose besides
// their registration: the kernels' source and hooks for the tests in tests/rbf.
//
// Every frame says which code ran (RenderOutput::code_path "opencl: <platform> / <device>", or
// "cpu") and, when it is not the variant's own kernels, why (RenderOutput::fallback: "no OpenCL
// platform", "no OpenCL device on ...", "this build has no OpenCL ..."). A fallback is only for a
// machine without OpenCL: a kernel that does not build (or lacks an entry point) is a bug, and
// prepare() throws std::runtime_error with the build log instead of rendering with the CPU.
#pragma once
#include <cstddef>
#include <optional>
#include <string>

namespace fcv::rbf {

// Environment (read at prepare()):
//   FCV_OPENCL_PLATFORM=TEXT   use only the OpenCL platforms whose name or vendor contains TEXT
//                              (case-insensitive: "nvidia", "pocl", "intel"); none matching is bad
//                              input (InputError naming the variable and the platforms there are).
//                              Unset: every platform, a GPU first.
//   FCV_OPENCL_CHUNK_TILES=N   tiles (CellTraversal::kTile² pixels) per chunk of a frame: the host
//                              builds chunk c + 1's batches while the device evaluates chunk c. Default:
//                              a quarter of the frame on a GPU, the whole frame (no overlap) on a CPU
//                              device; not a number ≥ 1: bad input.
// A frame's counters add the FMAs issued ("gaussian_fmas") and where its time went (host_*_ms,
// kernel_ms, kernel_span_ms: first kernel start to last kernel end, render_ms) and the FMA rates
// (kernel_fma_gflop_per_s, frame_fma_gflop_per_s: 2 flops per FMA).

// The OpenCL C source of the "reconstruct" and "gradient" kernels (empty in a build without OpenCL).
const std::string& opencl_kernel_source();

// Test hooks, read by every later prepare() of an OpenCL variant; tests set them and restore them.
struct OpenClTestHooks {
  std::optional<std::string> kernel_source;  // built instead of opencl_kernel_source()
  bool hide_platforms = false;               // behave as if clGetPlatformIDs found no platform
  std::size_t chunk_tiles = 0;               // tiles per chunk of a frame (0: the variant's default)
  bool write_buffers = false;                // upload and read back as on a GPU (writes and reads, not maps)
};
OpenClTestHooks& opencl_test_hooks();

// FCV_OPENCL_PLATFORM's value ("" when unset), and whether a platform of that name and vendor is chosen by it.
std::string opencl_platform_choice();
bool opencl_platform_matches(const std::string& wanted, const std::string& name, const std::string& vendor);

}  // namespace fcv::rbf
