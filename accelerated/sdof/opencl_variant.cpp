// Variant "opencl" of technique "sdof": each object's canvas blurred by the running sums in an
// OpenCL kernel (opencl_blur.h), composed as the reference composes (compose_frame). One kernel,
// "box_pass", serves both passes: work-item l walks line l (a row: consecutive pixels; a column:
// a stride of one row), so neighbouring work-items of the column pass read neighbouring pixels
// (what a GPU coalesces and PoCL vectorizes across a work-group). Each output is written by
// one work-item in a fixed order, so the image does not depend on how the device schedules them.
// The canvas is wrapped in place (CL_MEM_USE_HOST_PTR: no copy on a CPU device) and the row
// pass writes a scratch buffer kept between canvases while large enough.
// PoCL runs its own pthread pool over all cores: settings.threads is not applied to the device
// (the CPU fallback uses it).
#include "accelerated/sdof/opencl_blur.h"

#include "accelerated/sdof/fast_blur.h"
#include "accelerated/sdof/sdof_variant.h"

#include <iostream>
#include <memory>
#include <mutex>
#include <set>

namespace fcv::sdof {

SdofOpenClHooks& sdof_opencl_test_hooks() {
  static SdofOpenClHooks hooks;
  return hooks;
}

namespace opencl_detail {

// One line on stderr per reason, however many frames fall back.
void say_opencl_fallback(const std::string& reason) {
  static std::mutex mutex;
  static std::set<std::string> said;
  std::lock_guard<std::mutex> lock(mutex);
  if (said.insert(reason).second) std::cerr << "fcv: sdof/opencl: " << reason << "; blurring with the CPU running sums\n";
}

}  // namespace opencl_detail

}  // namespace fcv::sdof

#if FCV_SDOF_OPENCL
#define CL_HPP_ENABLE_EXCEPTIONS
#include <CL/opencl.hpp>

#include <cstring>
#include <stdexcept>
#include <vector>

namespace fcv::sdof {

namespace opencl_detail {

const char* kBoxPassSource = R"CLC(
// Kahan-compensated add of v to (sum, comp): comp carries the rounding error of the last add.
inline void compensated_add(float4* sum, float4* comp, float4 v) {
  const float4 y = v - *comp;
  const float4 t = *sum + y;
  *comp = (t - *sum) - y;
  *sum = t;
}

// Line l: n pixels at in[l * line_stride + i * step], zero outside. Output i: inner * (window
// i - m .. i + m) + border * (pixels i - m - 1 and i + m + 1).
kernel void box_pass(global const float4* in, global float4* out, int lines, int n, int line_stride, int step,
                     int m, float inner, float border) {
  const int l = get_global_id(0);
  if (l >= lines) return;
  global const float4* line = in + (size_t)l * (size_t)line_stride;
  global float4* dst = out + (size_t)l * (size_t)line_stride;
#define AT(i) (((i) >= 0 && (i) < n) ? line[(size_t)(i) * (size_t)step] : (float4)(0.0f))
  float4 sum = (float4)(0.0f), comp = (float4)(0.0f);
  for (int k = max(0, -m); k <= min(n - 1, m); ++k) compensated_add(&sum, &comp, AT(k));
  for (int i = 0; i < n; ++i) {
    const float4 entering = AT(i + m + 1);
    dst[(size_t)i * (size_t)step] = inner * (sum - comp) + border * (AT(i - m - 1) + entering);
    compensated_add(&sum, &comp, entering);
    compensated_add(&sum, &comp, -AT(i - m));
  }
#undef AT
}
)CLC";

struct FoundClDevice {
  cl::Platform platform;
  cl::Device device;
  std::string why;  // non-empty: none usable
};

FoundClDevice find_cl_device() {
  FoundClDevice found;
  if (sdof_opencl_test_hooks().hide_platforms) {
    found.why = "no OpenCL platform (hidden by the test hook)";
    return found;
  }
  std::vector<cl::Platform> platforms;
  try {
    cl::Platform::get(&platforms);
  } catch (const cl::Error& e) {
    found.why = "no OpenCL platform (clGetPlatformIDs: error " + std::to_string(e.err()) + ")";
    return found;
  }
  bool have = false;
  for (const cl::Platform& p : platforms) {
    std::vector<cl::Device> devices;
    try { p.getDevices(CL_DEVICE_TYPE_ALL, &devices); } catch (const cl::Error&) { continue; }
    for (const cl::Device& d : devices) {
      const bool gpu = d.getInfo<CL_DEVICE_TYPE>() & CL_DEVICE_TYPE_GPU;
      if (!have || gpu) {  // the first device, or a GPU
        found.platform = p;
        found.device = d;
        have = true;
        if (gpu) return found;
      }
    }
  }
  if (!have) found.why = platforms.empty() ? "no OpenCL platform" : "no OpenCL device";
  return found;
}

}  // namespace opencl_detail

struct OpenClBoxBlur::Device {
  cl::Context context;
  cl::CommandQueue queue;
  cl::Program program;
  cl::Kernel pass;
  cl::Buffer scratch;
  std::size_t scratch_bytes = 0;
};

OpenClBoxBlur::OpenClBoxBlur(int threads) : threads_(threads) {
  using namespace opencl_detail;
  const FoundClDevice found = find_cl_device();
  fallback_ = found.why;
  if (!fallback_.empty()) {
    say_opencl_fallback(fallback_);
    return;
  }
  auto d = std::make_unique<Device>();
  try {
    d->context = cl::Context(found.device);
    d->queue = cl::CommandQueue(d->context, found.device);
  } catch (const cl::Error& e) {
    fallback_ = "OpenCL device " + found.device.getInfo<CL_DEVICE_NAME>() + " unusable (error " + std::to_string(e.err()) + ")";
    say_opencl_fallback(fallback_);
    return;
  }
  code_path_ = "opencl: " + found.platform.getInfo<CL_PLATFORM_NAME>() + " / " + found.device.getInfo<CL_DEVICE_NAME>();
  try {
    d->program = cl::Program(d->context, std::string(kBoxPassSource));
    try {
      d->program.build(std::vector<cl::Device>{found.device});  // IEEE adds: the compensation needs them
    } catch (const cl::BuildError&) {
      throw std::runtime_error("sdof/opencl: kernel build failed on " + code_path_ + ": " +
                               d->program.getBuildInfo<CL_PROGRAM_BUILD_LOG>(found.device));
    }
    d->pass = cl::Kernel(d->program, "box_pass");
  } catch (const cl::Error& e) {
    throw std::runtime_error("sdof/opencl: " + std::string(e.what()) + " failed on " + code_path_ + " (error " + std::to_string(e.err()) + ")");
  }
  device_ = std::move(d);
}

OpenClBoxBlur::~OpenClBoxBlur() = default;

void OpenClBoxBlur::blur(Image& canvas, double b) {
  if (!device_) {
    box_blur_running_sums(canvas, b, threads_);
    return;
  }
  const BoxTaps taps = box_taps(b);
  if (canvas.width == 0 || canvas.height == 0 || (taps.interior == 0 && taps.border == 0.0)) return;
  Device& d = *device_;
  const std::size_t bytes = canvas.bytes();
  try {
    cl::Buffer image(d.context, CL_MEM_READ_WRITE | CL_MEM_USE_HOST_PTR, bytes, canvas.pixels.data());
    if (bytes > d.scratch_bytes) {
      d.scratch = cl::Buffer(d.context, CL_MEM_READ_WRITE, bytes);
      d.scratch_bytes = bytes;
    }
    const int w = canvas.width, h = canvas.height;
    auto run = [&](const cl::Buffer& in, const cl::Buffer& out, int lines, int n, int line_stride, int step) {
      int arg = 0;
      d.pass.setArg(arg++, in);
      d.pass.setArg(arg++, out);
      for (int v : {lines, n, line_stride, step, taps.interior}) d.pass.setArg(arg++, cl_int(v));
      d.pass.setArg(arg++, cl_float(taps.inner));
      d.pass.setArg(arg++, cl_float(taps.border));
      d.queue.enqueueNDRangeKernel(d.pass, cl::NullRange, cl::NDRange(std::size_t(lines)));
    };
    run(image, d.scratch, h, w, w, 1);  // rows
    run(d.scratch, image, w, h, 1, w);  // columns
    void* mapped = d.queue.enqueueMapBuffer(image, CL_TRUE, CL_MAP_READ, 0, bytes);
    if (mapped != canvas.pixels.data()) std::memcpy(canvas.pixels.data(), mapped, bytes);
    d.queue.enqueueUnmapMemObject(image, mapped);
    d.queue.finish();
  } catch (const cl::Error& e) {
    throw std::runtime_error("sdof/opencl: " + std::string(e.what()) + " failed on " + code_path_ + " (error " + std::to_string(e.err()) + ")");
  }
}

}  // namespace fcv::sdof

#else  // a build without OpenCL: the CPU running sums, always

namespace fcv::sdof {

struct OpenClBoxBlur::Device {};

OpenClBoxBlur::OpenClBoxBlur(int threads) : threads_(threads) {
  fallback_ = "this build has no OpenCL (FCV_WITH_OPENCL=OFF)";
  opencl_detail::say_opencl_fallback(fallback_);
}
OpenClBoxBlur::~OpenClBoxBlur() = default;
void OpenClBoxBlur::blur(Image& canvas, double b) { box_blur_running_sums(canvas, b, threads_); }

}  // namespace fcv::sdof

#endif

namespace fcv::sdof {

const std::string& OpenClBoxBlur::code_path() const { return code_path_; }
const std::string& OpenClBoxBlur::fallback() const { return fallback_; }

namespace opencl_detail {

class SdofOpenCl : public SdofBlurVariant {
 protected:
  void prepare_blur(const Scene&, const RenderSettings& settings) override { blur_ = std::make_unique<OpenClBoxBlur>(settings.threads); }
  BoxBlur box_blur() override {
    return [this](Image& canvas, double b) { blur_->blur(canvas, b); };
  }
  void finish(RenderOutput& out) override {
    out.code_path = blur_->code_path();
    out.fallback = blur_->fallback();
    if (!out.fallback.empty()) out.counters["opencl_fallback"] = 1;
  }

 private:
  std::unique_ptr<OpenClBoxBlur> blur_;
};

}  // namespace opencl_detail

FCV_REGISTER_VARIANT_FOR_MODES(sdof_opencl, "sdof", "opencl",
                               "running sums (Kahan-compensated float) in an OpenCL kernel, a work-item per row then per "
                               "column; CPU running sums without a device",
                               false, std::vector<std::string>{"render"},
                               [] { return std::make_unique<opencl_detail::SdofOpenCl>(); });

}  // namespace fcv::sdof
