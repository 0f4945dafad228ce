// Variants "octree-opencl" and "octree-opencl-half" of technique "rbf": the octree's cell-wise
// reconstruction (octree_fragments.h) with the per-fragment sums of Fig. 5 in OpenCL kernels —
// slice and cutting-plane fragments ("reconstruct") and the analytic gradient for isosurface
// shading (§6.3, Eq. 4: "gradient"). Portable OpenCL C for any OpenCL 2+ device; run on PoCL here.
//
// A work-item evaluates one batch of 16 fragments of one leaf as float16 vectors (explicit
// vectors are what PoCL vectorizes well, TOOLCHAIN.md; on a GPU they are 16 independent lanes),
// work-groups of 8 batches on a CPU device, two warps on a GPU; every lane of a work-item reads
// the same RBF list, so there is no divergence and no per-fragment cell lookup on the device (the
// host groups fragments by leaf).
// 2^x is the polynomial of gaussian_batch.h (the same coefficients, passed as -D options) instead
// of the built-in exp2: PoCL's exp2 costs ~3× more here, and the rounding trick needs IEEE adds,
// so the program is built with -cl-mad-enable, not -cl-fast-relaxed-math.
// Coordinates are local to the leaf's centre, so that the half variant, which stores centres and
// fragment positions as half floats (vload_half: the paper's 16-bit registers, §7), keeps its
// 11-bit mantissa for the short distances inside a cell; its arithmetic stays float where the
// device has no cl_khr_fp16 (PoCL).
//
// The host's part of a frame (traversal and batching, octree_fragments.h; upload; bias and corner
// error; compositing) is cut into chunks of tiles with two chunks in flight: while the device
// evaluates chunk c, the host builds and uploads chunk c + 1 (non-blocking writes on a second
// queue), then reads back chunk c − 1 and adds its offsets. The per-chunk buffers are kept and
// grown while too small; on a CPU device they are host-visible and mapped instead (no copies). Every lane is its own sum, so the field does not depend on the chunking
// (tests/rbf/opencl_host_test.cpp). By default a GPU gets 4 chunks a frame, a CPU device one (its
// kernel and the host share the cores); FCV_OPENCL_CHUNK_TILES sets it (octree_opencl.h). The
// frame's counters say where the time went (host_*_ms, kernel_ms, kernel_span_ms, render_ms).
//
// Without an OpenCL platform or device at run time, or in a build without OpenCL
// (FCV_WITH_OPENCL=OFF), the variants render with octree-cpu, say so once on stderr, and every
// frame's RenderOutput says so too: code_path "cpu" and the reason in `fallback` (a record with a
// fallback fails its budget unless the scene allows it, bench/README.md). With a device, code_path
// is "opencl: <platform> / <device>". A kernel that does not build is not a missing platform: prepare()
// throws std::runtime_error with the build log (octree_opencl.h).
#include "accelerated/rbf/octree_opencl.h"

#include "accelerated/rbf/octree_cpu.h"

#include <cctype>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <set>
#include <string>

namespace fcv::rbf {

OpenClTestHooks& opencl_test_hooks() {
  static OpenClTestHooks hooks;
  return hooks;
}

std::string opencl_platform_choice() {
  const char* env = std::getenv("FCV_OPENCL_PLATFORM");
  return env ? std::string(env) : std::string();
}

bool opencl_platform_matches(const std::string& wanted, const std::string& name, const std::string& vendor) {
  if (wanted.empty()) return true;
  auto lower = [](std::string t) {
    for (char& ch : t) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    return t;
  };
  const std::string w = lower(wanted);
  return lower(name).find(w) != std::string::npos || lower(vendor).find(w) != std::string::npos;
}

namespace {

// One line on stderr per variant name and reason, however many cases fall back.
void say_fallback(const std::string& variant, const std::string& reason) {
  static std::mutex mutex;
  static std::set<std::string> said;
  std::lock_guard<std::mutex> lock(mutex);
  if (said.insert(variant + reason).second)
    std::cerr << "fcv: rbf/" << variant << ": " << reason << "; rendering with octree-cpu\n";
}

}  // namespace

}  // namespace fcv::rbf

#if FCV_RBF_OPENCL
#include "accelerated/rbf/octree_fragments.h"
#include "core/error.h"
#include "core/parallel.h"

#define CL_HPP_ENABLE_EXCEPTIONS
#include <CL/opencl.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace fcv::rbf {

namespace {

const char* kKernels = R"CLC(
#ifdef HALF_STORAGE
typedef half store_t;
#define LOAD16(i, p) vload_half16(i, p)
#define LOAD1(i, p) vload_half(i, p)
#else
typedef float store_t;
#define LOAD16(i, p) vload16(i, p)
#define LOAD1(i, p) (p)[i]
#endif

// 2^x for x <= 0 (gaussian_batch.h: clamp at -126, round by adding 1.5 * 2^23, degree-5
// polynomial, exponent bits; coefficients EXP2_C0..C5 and ROUND_MAGIC from the host). Needs IEEE
// adds (no -cl-fast-relaxed-math, which would fold (x + M) - M).
#define EXP2_BODY(x, T, UT, AS_T, AS_UT)                                      \
  x = fmax(x, -126.0f);                                                      \
  const T t = x + ROUND_MAGIC;                                               \
  const T f = x - (t - ROUND_MAGIC);                                         \
  T p = fma(f, (T)EXP2_C5, (T)EXP2_C4);                                      \
  p = fma(p, f, (T)EXP2_C3);                                                 \
  p = fma(p, f, (T)EXP2_C2);                                                 \
  p = fma(p, f, (T)EXP2_C1);                                                 \
  p = fma(p, f, (T)EXP2_C0);                                                 \
  return p * AS_T((AS_UT(t) << 23) + (UT)(127u << 23));
inline float16 exp2_16(float16 x) { EXP2_BODY(x, float16, uint16, as_float16, as_uint16) }
inline float exp2_1(float x) { EXP2_BODY(x, float, uint, as_float, as_uint) }

// One batch: 16 fragments of one leaf (x[16], y[16], z[16] relative to the leaf's origin), the
// leaf's RBFs in passes of at most pass_size (Fig. 3), the running sum in registers between passes.
// Terms w 2^(-a |x - mu|^2), a = log2(e) / (2 sigma^2) (Fig. 5).
kernel void reconstruct(global const store_t* frag, global const int* batch_leaf, global const uint2* leaf_rbfs,
                        global const store_t* cx, global const store_t* cy, global const store_t* cz,
                        global const float* a, global const float* w, uint pass_size, uint batches,
                        global float* out) {
  const size_t b = get_global_id(0);
  if (b >= batches) return;
  const float16 px = LOAD16(3 * b, frag), py = LOAD16(3 * b + 1, frag), pz = LOAD16(3 * b + 2, frag);
  const uint2 r = leaf_rbfs[batch_leaf[b]];  // offset, padded count
  float16 acc = 0.0f;
  for (uint first = 0; first < r.y; first += pass_size) {
    const uint end = r.x + min(r.y, first + pass_size);
    for (uint j = r.x + first; j < end; ++j) {
      const float16 dx = px - LOAD1(j, cx), dy = py - LOAD1(j, cy), dz = pz - LOAD1(j, cz);
      acc = fma((float16)w[j], exp2_16(fma(dx, dx, fma(dy, dy, dz * dz)) * -a[j]), acc);
    }
  }
  vstore16(acc, b, out);
}

// Eq. 4: grad f = sum -(w / sigma^2)(x - mu) e^(-|x - mu|^2 / 2 sigma^2) = sum -2 ln2 a w (x - mu) 2^(-a |x - mu|^2).
kernel void gradient(global const float4* points, global const int* point_leaf, global const uint2* leaf_rbfs,
                     global const store_t* cx, global const store_t* cy, global const store_t* cz,
                     global const float* a, global const float* w, global float4* out) {
  const size_t i = get_global_id(0);
  const float3 x = points[i].xyz;
  const uint2 r = leaf_rbfs[point_leaf[i]];
  float3 g = 0.0f;
  for (uint j = r.x; j < r.x + r.y; ++j) {
    const float3 d = x - (float3)(LOAD1(j, cx), LOAD1(j, cy), LOAD1(j, cz));
    g -= (2.0f * M_LN2_F * a[j] * w[j] * exp2_1(-a[j] * dot(d, d))) * d;
  }
  out[i] = (float4)(g, 0.0f);
}
)CLC";

}  // namespace

const std::string& opencl_kernel_source() {
  static const std::string source = kKernels;
  return source;
}

namespace {

// float → IEEE half bits (round to nearest even), for uploading half storage.
std::uint16_t to_half(float f) {
  std::uint32_t x;
  std::memcpy(&x, &f, 4);
  const std::uint32_t sign = (x >> 16) & 0x8000u;
  const int exponent = int((x >> 23) & 0xff) - 127 + 15;
  std::uint32_t mantissa = x & 0x7fffffu;
  if (exponent <= 0) {  // subnormal or zero
    if (exponent < -10) return std::uint16_t(sign);
    mantissa |= 0x800000u;
    const int shift = 14 - exponent;
    std::uint32_t h = mantissa >> shift;
    if ((mantissa >> (shift - 1)) & 1u && ((mantissa & ((1u << (shift - 1)) - 1)) || (h & 1u))) ++h;
    return std::uint16_t(sign | h);
  }
  if (exponent >= 31) return std::uint16_t(sign | 0x7c00u);
  std::uint32_t h = (std::uint32_t(exponent) << 10) | (mantissa >> 13);
  if ((mantissa & 0x1000u) && ((mantissa & 0x2fffu))) ++h;  // round half to even
  return std::uint16_t(sign | h);
}

// The OpenCL device a variant runs on: a GPU first, else any device, on the platforms that
// FCV_OPENCL_PLATFORM names (octree_opencl.h; unset: every platform). `why` is non-empty when the
// machine has none (no platform, no device): the only case in which the variants fall back.
struct FoundDevice {
  cl::Platform platform;
  cl::Device device;
  std::string why;
};

FoundDevice find_device() {
  FoundDevice found;
  if (opencl_test_hooks().hide_platforms) {
    found.why = "no OpenCL platform (hidden by the test hook)";
    return found;
  }
  std::vector<cl::Platform> platforms;
  try {
    cl::Platform::get(&platforms);
  } catch (const cl::Error& e) {  // CL_PLATFORM_NOT_FOUND_KHR (-1001) from the ICD loader: none installed
    found.why = "no OpenCL platform (clGetPlatformIDs: error " + std::to_string(e.err()) + ")";
    return found;
  }
  if (platforms.empty()) {
    found.why = "no OpenCL platform";
    return found;
  }
  const std::string wanted = opencl_platform_choice();
  std::vector<std::pair<cl::Platform, cl::Device>> devices;
  std::string names, all;
  for (const auto& p : platforms) {
    const std::string name = p.getInfo<CL_PLATFORM_NAME>();
    all += (all.empty() ? "\"" : ", \"") + name + "\" (" + p.getInfo<CL_PLATFORM_VENDOR>() + ")";
    if (!opencl_platform_matches(wanted, name, p.getInfo<CL_PLATFORM_VENDOR>())) continue;
    names += (names.empty() ? "" : ", ") + name;
    std::vector<cl::Device> d;
    try { p.getDevices(CL_DEVICE_TYPE_ALL, &d); } catch (const cl::Error&) { continue; }  // CL_DEVICE_NOT_FOUND
    for (const auto& dev : d) {
      if (dev.getInfo<CL_DEVICE_TYPE>() & CL_DEVICE_TYPE_GPU)
        devices.insert(devices.begin(), {p, dev});
      else
        devices.push_back({p, dev});
    }
  }
  if (!wanted.empty() && names.empty())
    fail_input("FCV_OPENCL_PLATFORM", "no OpenCL platform's name or vendor contains \"" + wanted + "\"; the platforms here: " + all);
  if (devices.empty()) {
    found.why = "no OpenCL device on the platforms " + names;
    return found;
  }
  found.platform = devices.front().first;
  found.device = devices.front().second;
  return found;
}

// The start of an OpenCL build log (a record's message stays readable; the whole log goes to stderr).
std::string log_excerpt(const std::string& log) {
  constexpr std::size_t kChars = 1500;
  std::string s = log.substr(0, log.find_last_not_of(" \n\r\t") + 1);
  return s.size() <= kChars ? s : s.substr(0, kChars) + " [... " + std::to_string(s.size() - kChars) + " more characters]";
}

class OctreeOpenCl : public Variant {
 public:
  explicit OctreeOpenCl(bool half) : half_(half) {}

  void prepare(const Scene& scene, const RenderSettings& settings) override {
    threads_ = settings.threads;
    scene_ = load_rbf_scene(scene, threads_);
    octree_ = std::make_unique<Octree>(*scene_.model, scene_.rbf.octree);
    fallback_.reset();
    const FoundDevice found = find_device();
    fallback_reason_ = found.why;
    if (fallback_reason_.empty()) {
      try {
        device_ = found.device;
        context_ = cl::Context(device_);
        queue_ = cl::CommandQueue(context_, device_, CL_QUEUE_PROFILING_ENABLE);
        io_queue_ = cl::CommandQueue(context_, device_);
      } catch (const cl::Error& e) {  // a device that cannot be used is the machine's problem, not the kernels'
        fallback_reason_ = "OpenCL device " + found.device.getInfo<CL_DEVICE_NAME>() + " unusable (" + e.what() +
                           ": error " + std::to_string(e.err()) + ")";
      }
    }
    if (!fallback_reason_.empty()) {
      say_fallback(name(), fallback_reason_);
      fallback_ = std::make_unique<OctreeCpu>();
      fallback_->prepare(scene, settings);
      return;
    }
    code_path_ = "opencl: " + found.platform.getInfo<CL_PLATFORM_NAME>() + " / " + device_.getInfo<CL_DEVICE_NAME>();
    gpu_ = device_.getInfo<CL_DEVICE_TYPE>() & CL_DEVICE_TYPE_GPU;
    mapped_ = !gpu_ && !opencl_test_hooks().write_buffers;
    env_chunk_tiles_ = chunk_tiles_from_environment();
    // From here on every failure is a bug (the kernels, the host code): thrown, never rendered around.
    const std::string& source = opencl_test_hooks().kernel_source ? *opencl_test_hooks().kernel_source : opencl_kernel_source();
    std::string step;
    try {
      step = "clCreateProgramWithSource";
      program_ = cl::Program(context_, source);
      // -cl-mad-enable only: -cl-fast-relaxed-math would let the compiler fold the rounding of exp2_16.
      std::ostringstream options;
      options << "-cl-mad-enable" << std::setprecision(10) << std::showpoint << " -DROUND_MAGIC=" << kRoundMagic << "f";
      for (int k = 0; k < 6; ++k) options << " -DEXP2_C" << k << "=" << kExp2Poly[k] << "f";
      if (half_) options << " -DHALF_STORAGE";
      step = "clBuildProgram";
      try {
        program_.build(std::vector<cl::Device>{device_}, options.str().c_str());
      } catch (const cl::BuildError&) {
        const std::string log = program_.getBuildInfo<CL_PROGRAM_BUILD_LOG>(device_);
        std::cerr << "fcv: rbf/" << name() << ": OpenCL build log on " << code_path_ << ":\n" << log << "\n";
        throw std::runtime_error("rbf/" + name() + ": kernel build failed on " + code_path_ + ": " + log_excerpt(log));
      }
      step = "clCreateKernel(reconstruct)";
      reconstruct_ = cl::Kernel(program_, "reconstruct");
      step = "clCreateKernel(gradient)";
      gradient_ = cl::Kernel(program_, "gradient");
      // Work-group size: kCpuLocal on a CPU device; on a GPU two of its preferred multiples (a warp
      // or wavefront each; 8 work-items would leave three quarters of a 32-wide warp idle).
      local_ = kCpuLocal;
      if (gpu_) {
        const std::size_t multiple = reconstruct_.getWorkGroupInfo<CL_KERNEL_PREFERRED_WORK_GROUP_SIZE_MULTIPLE>(device_);
        local_ = std::min(2 * std::max<std::size_t>(multiple, 1), reconstruct_.getWorkGroupInfo<CL_KERNEL_WORK_GROUP_SIZE>(device_));
      }
      step = "uploading the octree";
      upload_octree();
    } catch (const cl::Error& e) {
      throw std::runtime_error("rbf/" + name() + ": " + step + " failed on " + code_path_ + ": " + e.what() + " (error " +
                               std::to_string(e.err()) + ")");
    }
  }

  RenderOutput render() override {
    if (fallback_) {
      RenderOutput out = fallback_->render();
      out.fallback = fallback_reason_;
      out.counters["opencl_fallback"] = 1;
      return out;
    }
    const auto frame_start = Clock::now();
    const RenderFrame& frame = *scene_.frame;
    const CellTraversal traversal(*octree_, frame);
    RenderOutput out;
    out.code_path = code_path_;
    out.field.resize(frame.fragment_count());
    // The frame in chunks of tiles, two chunks in flight (file comment): while the device evaluates
    // chunk c, the host builds and uploads chunk c + 1, then takes chunk c − 1's values.
    const std::size_t chunk_tiles = tiles_per_chunk(traversal.tiles());
    const std::size_t chunks = (traversal.tiles() + chunk_tiles - 1) / chunk_tiles;
    FramePhases phases;
    OctreeWork work;
    try {
      for (std::size_t c = 0; c < chunks; ++c) {
        Chunk& chunk = chunks_[c % 2];
        build(traversal, c * chunk_tiles, std::min(traversal.tiles(), (c + 1) * chunk_tiles), chunk, work, phases);
        launch(chunk, phases);
        if (c > 0) finish(traversal, chunks_[(c - 1) % 2], out.field, phases);
      }
      if (chunks > 0) finish(traversal, chunks_[(chunks - 1) % 2], out.field, phases);
    } catch (const cl::Error& e) {
      throw std::runtime_error("rbf/" + name() + ": " + e.what() + " failed on " + code_path_ + " (error " + std::to_string(e.err()) + ")");
    }
    double kernel_ms = phases.kernel_ms;
    std::vector<Eigen::Vector3d> gradients;
    if (scene_.rbf.mode == RenderMode::Iso) kernel_ms += iso_gradients(out.field, gradients);
    const auto compose_start = Clock::now();
    std::size_t hits = 0;
    out.image = compose_image(frame, scene_.rbf, out.field,
                              [&](int x, int y, const Eigen::Vector3d&) { return gradients[std::size_t(y) * std::size_t(frame.width()) + std::size_t(x)]; },
                              threads_, &hits);
    const double compose_ms = ms_since(compose_start);
    add_octree_counters(*octree_, frame, work, hits, out);
    out.counters["chunks"] = double(chunks);
    // Where the frame's time went (host wall clock; kernel_ms from the device's profiling).
    out.counters["kernel_ms"] = kernel_ms;
    out.counters["kernel_span_ms"] = phases.kernel_span_ms();
    out.counters["host_traversal_ms"] = phases.traversal_ms;
    out.counters["host_upload_ms"] = phases.upload_ms;
    out.counters["host_wait_ms"] = phases.wait_ms;
    out.counters["host_results_ms"] = phases.results_ms;
    out.counters["host_compose_ms"] = compose_ms;
    const double render_ms = ms_since(frame_start);
    out.counters["render_ms"] = render_ms;
    // Throughput of the reconstruct kernel: the Gaussians its batches compute (idle lanes included) per second,
    // and the FMAs' GFLOP/s (2 flops an FMA) over the kernels alone and over the whole frame.
    if (phases.kernel_ms > 0) {  // the reconstruct kernels' own time (kernel_ms adds the isosurface gradients)
      out.counters["kernel_gaussians_per_s"] = work.lane_slots / (1e-3 * phases.kernel_ms);
      out.counters["kernel_fma_gflop_per_s"] = 2 * kFmasPerGaussian * work.lane_slots / (1e6 * phases.kernel_ms);
    }
    if (render_ms > 0) out.counters["frame_fma_gflop_per_s"] = 2 * kFmasPerGaussian * work.lane_slots / (1e6 * render_ms);
    return out;
  }

  std::size_t model_bytes() const override {
    if (fallback_) return fallback_->model_bytes();
    return octree_ ? octree_->bytes() - (half_ ? 3 * sizeof(std::uint16_t) * octree_->rbfs().size() : 0) : 0;
  }

 private:
  static constexpr std::size_t kCpuLocal = 8;  // work-items (batches of 16 fragments) per work-group on a CPU device
  static constexpr std::size_t kGpuChunks = 4;  // chunks per frame on a GPU (tiles_per_chunk)
  using Clock = std::chrono::steady_clock;
  static double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

  // One chunk of a frame: its tiles' batches on the host, packed into its device buffers (through
  // host arrays on a GPU; persistent, grown while too small), the event of its kernel.
  struct Chunk {
    std::vector<FragmentBatches> tiles;
    std::vector<std::size_t> first_batch;  // per tile, plus the chunk's total
    std::size_t batches() const { return first_batch.empty() ? 0 : first_batch.back(); }
    // Where written (a GPU; empty where mapped):
    std::vector<float, UninitializedAllocator<float>> xyz_host;                  // float storage: 3 kBatch per batch
    std::vector<std::uint16_t, UninitializedAllocator<std::uint16_t>> half_host;  // half storage: the same as half bits
    std::vector<int> leaf_host;                                                  // per batch
    std::vector<float, UninitializedAllocator<float>> values;                    // the kernel's sums, kBatch per batch
    cl::Buffer frag, leaf, out;
    std::size_t capacity = 0;  // batches the arrays and buffers hold
    cl::Event kernel_done;     // set while the chunk's kernel is in flight
    bool in_flight = false;
  };
  // A frame's host phases (wall clock, summed over chunks) and the device's kernel times.
  struct FramePhases {
    double traversal_ms = 0, upload_ms = 0, wait_ms = 0, results_ms = 0;
    double kernel_ms = 0;                        // sum of the kernels' execution times
    cl_ulong first_start = 0, last_end = 0;      // device clock: the first kernel's start, the last one's end
    double kernel_span_ms() const { return last_end > first_start ? 1e-6 * double(last_end - first_start) : 0; }
  };

  std::string name() const { return half_ ? "octree-opencl-half" : "octree-opencl"; }
  bool half_;
  int threads_ = 0;
  std::string code_path_;        // "opencl: <platform> / <device>"
  std::string fallback_reason_;  // non-empty: rendering with fallback_, and why
  LoadedRbfScene scene_;
  std::unique_ptr<Octree> octree_;
  std::unique_ptr<OctreeCpu> fallback_;
  cl::Device device_;
  cl::Context context_;
  cl::CommandQueue queue_;     // kernels (in order, profiled)
  cl::CommandQueue io_queue_;  // the chunks' uploads, read-backs and maps: an upload does not wait behind a running kernel
  cl::Program program_;
  cl::Kernel reconstruct_, gradient_;
  cl::Buffer leaf_rbfs_, cx_, cy_, cz_, a_, w_;
  std::array<Chunk, 2> chunks_;
  bool gpu_ = false;
  bool mapped_ = false;             // a CPU device: chunks' buffers mapped, not written and read (launch)
  std::size_t local_ = kCpuLocal;   // work-group size of "reconstruct"
  std::size_t env_chunk_tiles_ = 0;  // FCV_OPENCL_CHUNK_TILES (0: unset)

  // Tiles per chunk of a frame of `tiles` tiles: the test hook, else FCV_OPENCL_CHUNK_TILES, else
  // kGpuChunks chunks on a GPU (each still tens of thousands of work-items at 400²) and one on any
  // other device: on a CPU device the kernel and the host share the cores, and overlapping them
  // was no faster (neghip 400², 2 cores, PoCL). At least 1, at most the frame.
  std::size_t tiles_per_chunk(std::size_t tiles) const {
    tiles = std::max<std::size_t>(tiles, 1);
    std::size_t n = gpu_ ? (tiles + kGpuChunks - 1) / kGpuChunks : tiles;
    if (env_chunk_tiles_ > 0) n = env_chunk_tiles_;
    if (opencl_test_hooks().chunk_tiles > 0) n = opencl_test_hooks().chunk_tiles;
    return std::min(n, tiles);
  }
  // FCV_OPENCL_CHUNK_TILES=N (N ≥ 1; N ≥ the frame's tiles: one chunk, no overlap); 0 when unset.
  static std::size_t chunk_tiles_from_environment() {
    const char* env = std::getenv("FCV_OPENCL_CHUNK_TILES");
    if (!env || !*env) return 0;
    char* end = nullptr;
    const unsigned long long n = std::strtoull(env, &end, 10);
    if (*end != '\0' || n == 0 || env[0] == '-')
      fail_input("FCV_OPENCL_CHUNK_TILES", std::string("expected a positive number of tiles per chunk, got \"") + env + "\"");
    return std::size_t(n);
  }

  // The batches of tiles [begin, end) into `chunk` (its previous kernel is finished), their work into `work`.
  void build(const CellTraversal& traversal, std::size_t begin, std::size_t end, Chunk& chunk, OctreeWork& work,
             FramePhases& phases) {
    const auto start = Clock::now();
    chunk.tiles.resize(end - begin);
    std::vector<OctreeWork> tile_work(end - begin);
    parallel_for(begin, end, threads_, [&](std::size_t t) {
      chunk.tiles[t - begin] = traversal.tile(t);
      tile_work[t - begin] = traversal.work(chunk.tiles[t - begin]);
    });
    chunk.first_batch.assign(chunk.tiles.size() + 1, 0);
    for (std::size_t t = 0; t < chunk.tiles.size(); ++t) {
      chunk.first_batch[t + 1] = chunk.first_batch[t] + chunk.tiles[t].size();
      work.add(tile_work[t]);
    }
    phases.traversal_ms += ms_since(start);
  }

  // Packs the chunk's batches (the tiles' batches one after another) and enqueues their upload and
  // its kernel, neither waited for: the host goes on with the next chunk. On a GPU they are packed
  // into host arrays and written (a map is a command too, and would wait behind the running kernel);
  // on a CPU device, one chunk a frame, straight into the mapped buffers (no copy).
  void launch(Chunk& chunk, FramePhases& phases) {
    const std::size_t batches = chunk.batches();
    if (batches == 0) return;
    const auto start = Clock::now();
    reserve(chunk, batches);
    const std::size_t frag_bytes = batches * 3 * kBatch * (half_ ? sizeof(std::uint16_t) : sizeof(float));
    void* frag = half_ ? static_cast<void*>(chunk.half_host.data()) : static_cast<void*>(chunk.xyz_host.data());
    int* leaf = chunk.leaf_host.data();
    if (mapped_) {
      frag = io_queue_.enqueueMapBuffer(chunk.frag, CL_TRUE, CL_MAP_WRITE_INVALIDATE_REGION, 0, frag_bytes);
      leaf = static_cast<int*>(io_queue_.enqueueMapBuffer(chunk.leaf, CL_TRUE, CL_MAP_WRITE_INVALIDATE_REGION, 0, batches * sizeof(int)));
    }
    parallel_for(0, chunk.tiles.size(), threads_, [&](std::size_t t) {
      const FragmentBatches& tile = chunk.tiles[t];
      std::copy(tile.leaf.begin(), tile.leaf.end(), leaf + chunk.first_batch[t]);
      const std::size_t o = chunk.first_batch[t] * 3 * kBatch;
      if (half_) {
        std::uint16_t* h = static_cast<std::uint16_t*>(frag) + o;
        for (std::size_t i = 0; i < tile.xyz.size(); ++i) h[i] = to_half(tile.xyz[i]);
      } else {
        std::copy(tile.xyz.begin(), tile.xyz.end(), static_cast<float*>(frag) + o);
      }
    });
    std::vector<cl::Event> ready(2);
    if (mapped_) {
      io_queue_.enqueueUnmapMemObject(chunk.frag, frag, nullptr, &ready[0]);
      io_queue_.enqueueUnmapMemObject(chunk.leaf, leaf, nullptr, &ready[1]);
    } else {
      io_queue_.enqueueWriteBuffer(chunk.frag, CL_FALSE, 0, frag_bytes, frag, nullptr, &ready[0]);
      io_queue_.enqueueWriteBuffer(chunk.leaf, CL_FALSE, 0, batches * sizeof(int), leaf, nullptr, &ready[1]);
    }
    io_queue_.flush();
    int arg = 0;
    for (const cl::Buffer* b : {&chunk.frag, &chunk.leaf, &leaf_rbfs_, &cx_, &cy_, &cz_, &a_, &w_}) reconstruct_.setArg(arg++, *b);
    reconstruct_.setArg(arg++, cl_uint(std::min<std::uint32_t>(octree_->pass_size(), 1u << 30)));
    reconstruct_.setArg(arg++, cl_uint(batches));
    reconstruct_.setArg(arg++, chunk.out);
    const std::size_t global = (batches + local_ - 1) / local_ * local_;
    queue_.enqueueNDRangeKernel(reconstruct_, cl::NullRange, cl::NDRange(global), cl::NDRange(local_), &ready, &chunk.kernel_done);
    queue_.flush();
    chunk.in_flight = true;
    phases.upload_ms += ms_since(start);
  }

  // Waits for the chunk's kernel, reads its values and writes them, plus bias and corner error, into `field`.
  void finish(const CellTraversal& traversal, Chunk& chunk, std::vector<double>& field, FramePhases& phases) {
    if (!chunk.in_flight) return;
    auto start = Clock::now();
    const std::vector<cl::Event> done = {chunk.kernel_done};
    const std::size_t out_bytes = chunk.batches() * kBatch * sizeof(float);
    const float* values = chunk.values.data();
    if (mapped_)
      values = static_cast<const float*>(io_queue_.enqueueMapBuffer(chunk.out, CL_TRUE, CL_MAP_READ, 0, out_bytes, &done));
    else
      io_queue_.enqueueReadBuffer(chunk.out, CL_TRUE, 0, out_bytes, chunk.values.data(), &done);
    chunk.in_flight = false;
    phases.wait_ms += ms_since(start);
    start = Clock::now();
    const cl_ulong kernel_start = chunk.kernel_done.getProfilingInfo<CL_PROFILING_COMMAND_START>();
    const cl_ulong kernel_end = chunk.kernel_done.getProfilingInfo<CL_PROFILING_COMMAND_END>();
    phases.kernel_ms += 1e-6 * double(kernel_end - kernel_start);
    if (phases.first_start == 0 || kernel_start < phases.first_start) phases.first_start = kernel_start;
    phases.last_end = std::max(phases.last_end, kernel_end);
    parallel_for(0, chunk.tiles.size(), threads_, [&](std::size_t t) {
      const FragmentBatches& tile = chunk.tiles[t];
      for (std::size_t b = 0; b < tile.size(); ++b)
        for (int p = 0; p < tile.lanes[b]; ++p) {  // Fig. 5: "add bias and interpolated error"
          const float v = values[(chunk.first_batch[t] + b) * kBatch + std::size_t(p)];
          field[tile.field_index[b * kBatch + std::size_t(p)]] = double(v + traversal.offset(tile, b, p));
        }
    });
    if (mapped_) {
      io_queue_.enqueueUnmapMemObject(chunk.out, const_cast<float*>(values));
      io_queue_.finish();
    }
    phases.results_ms += ms_since(start);
  }

  // Grows the chunk's device buffers (host-visible where mapped) and host arrays (where written) to hold `batches`.
  void reserve(Chunk& chunk, std::size_t batches) {
    if (batches <= chunk.capacity) return;
    chunk.capacity = std::max(batches, chunk.capacity + chunk.capacity / 2);
    const std::size_t elem = half_ ? sizeof(std::uint16_t) : sizeof(float);
    const cl_mem_flags host = mapped_ ? CL_MEM_ALLOC_HOST_PTR : 0;
    chunk.frag = cl::Buffer(context_, CL_MEM_READ_ONLY | host, chunk.capacity * 3 * kBatch * elem);
    chunk.leaf = cl::Buffer(context_, CL_MEM_READ_ONLY | host, chunk.capacity * sizeof(int));
    chunk.out = cl::Buffer(context_, CL_MEM_WRITE_ONLY | host, chunk.capacity * kBatch * sizeof(float));
    if (mapped_) return;
    if (half_)
      chunk.half_host.resize(chunk.capacity * 3 * kBatch);
    else
      chunk.xyz_host.resize(chunk.capacity * 3 * kBatch);
    chunk.leaf_host.resize(chunk.capacity);
    chunk.values.resize(chunk.capacity * kBatch);
  }

  // Floats as the variant stores them: float, or half bits.
  cl::Buffer store(const std::vector<float>& v) {
    if (v.empty()) return cl::Buffer(context_, CL_MEM_READ_ONLY, 16);
    if (!half_) return cl::Buffer(context_, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, v.size() * sizeof(float), const_cast<float*>(v.data()));
    std::vector<std::uint16_t> h(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) h[i] = to_half(v[i]);
    return cl::Buffer(context_, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, h.size() * sizeof(std::uint16_t), h.data());
  }

  // The leaves' lists (§6.2: one texture set for all cells), centres relative to their leaf's origin.
  void upload_octree() {
    const auto& cells = octree_->cells();
    const RbfArrays& r = octree_->rbfs();
    std::vector<cl_uint2> ranges(cells.size(), cl_uint2{{0, 0}});
    for (std::size_t c = 0; c < cells.size(); ++c)
      if (cells[c].leaf()) ranges[c] = cl_uint2{{cells[c].offset, cells[c].padded}};
    leaf_rbfs_ = cl::Buffer(context_, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, ranges.size() * sizeof(cl_uint2), ranges.data());
    cx_ = store(r.cx);
    cy_ = store(r.cy);
    cz_ = store(r.cz);
    auto floats = [&](const std::vector<float>& v) {
      return v.empty() ? cl::Buffer(context_, CL_MEM_READ_ONLY, 16)
                       : cl::Buffer(context_, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, v.size() * sizeof(float), const_cast<float*>(v.data()));
    };
    a_ = floats(r.a);
    w_ = floats(r.w);
  }

  // Gradients at every pixel's isosurface hit, by the "gradient" kernel; returns its milliseconds.
  double iso_gradients(const std::vector<double>& field, std::vector<Eigen::Vector3d>& gradients) {
    const RenderFrame& frame = *scene_.frame;
    gradients.assign(std::size_t(frame.width()) * std::size_t(frame.height()), Eigen::Vector3d::Zero());
    std::vector<cl_float4> points;
    std::vector<int> leaves;
    std::vector<std::size_t> pixels;
    for (int y = 0; y < frame.height(); ++y)
      for (int x = 0; x < frame.width(); ++x)
        if (const int k = iso_hit(frame, scene_.rbf, field, x, y); k >= 0) {
          const Eigen::Vector3d p = frame.fragment(x, y, k);
          const int leaf = octree_->leaf_of(p);
          const Eigen::Vector3d local = p - octree_->cells()[std::size_t(leaf)].origin;
          points.push_back(cl_float4{{float(local.x()), float(local.y()), float(local.z()), 0.0f}});
          leaves.push_back(leaf);
          pixels.push_back(std::size_t(y) * std::size_t(frame.width()) + std::size_t(x));
        }
    if (points.empty()) return 0;
    cl::Buffer bp(context_, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, points.size() * sizeof(cl_float4), points.data());
    cl::Buffer bl(context_, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, leaves.size() * sizeof(int), leaves.data());
    cl::Buffer bo(context_, CL_MEM_WRITE_ONLY, points.size() * sizeof(cl_float4));
    int arg = 0;
    for (const cl::Buffer* b : {&bp, &bl, &leaf_rbfs_, &cx_, &cy_, &cz_, &a_, &w_, &bo}) gradient_.setArg(arg++, *b);
    cl::Event done;
    queue_.enqueueNDRangeKernel(gradient_, cl::NullRange, cl::NDRange(points.size()), cl::NullRange, nullptr, &done);
    std::vector<cl_float4> g(points.size());
    queue_.enqueueReadBuffer(bo, CL_TRUE, 0, g.size() * sizeof(cl_float4), g.data());
    for (std::size_t i = 0; i < g.size(); ++i) gradients[pixels[i]] = Eigen::Vector3d(g[i].s[0], g[i].s[1], g[i].s[2]);
    return 1e-6 * double(done.getProfilingInfo<CL_PROFILING_COMMAND_END>() - done.getProfilingInfo<CL_PROFILING_COMMAND_START>());
  }
};

}  // namespace

FCV_REGISTER_VARIANT_FOR_MODES(rbf_octree_opencl, "rbf", "octree-opencl",
                     "octree cell-wise reconstruction in OpenCL float16 kernels (slices, plane, isosurface gradient); "
                     "without an OpenCL device renders with octree-cpu and reports the fallback",
                     false, kRbfRenderModes, [] { return std::make_unique<OctreeOpenCl>(false); });
FCV_REGISTER_VARIANT_FOR_MODES(rbf_octree_opencl_half, "rbf", "octree-opencl-half",
                     "octree-opencl with centres and fragment positions stored as half floats (cell-local), float arithmetic",
                     false, kRbfRenderModes, [] { return std::make_unique<OctreeOpenCl>(true); });

}  // namespace fcv::rbf
#else  // !FCV_RBF_OPENCL: the same variant names, rendering with octree-cpu and saying so.
namespace fcv::rbf {

const std::string& opencl_kernel_source() {
  static const std::string none;
  return none;
}

namespace {

class OctreeOpenClFallback : public Variant {
 public:
  explicit OctreeOpenClFallback(const char* name) : name_(name) {}
  void prepare(const Scene& scene, const RenderSettings& settings) override {
    say_fallback(name_, kReason);
    cpu_.prepare(scene, settings);
  }
  RenderOutput render() override {
    RenderOutput out = cpu_.render();
    out.fallback = kReason;
    out.counters["opencl_fallback"] = 1;
    return out;
  }
  std::size_t model_bytes() const override { return cpu_.model_bytes(); }

 private:
  static constexpr const char* kReason = "this build has no OpenCL (FCV_WITH_OPENCL=OFF)";
  std::string name_;
  OctreeCpu cpu_;
};

}  // namespace

FCV_REGISTER_VARIANT_FOR_MODES(rbf_octree_opencl, "rbf", "octree-opencl",
                     "octree-opencl (this build has no OpenCL: renders with octree-cpu and reports the fallback)", false,
                     kRbfRenderModes, [] { return std::make_unique<OctreeOpenClFallback>("octree-opencl"); });
FCV_REGISTER_VARIANT_FOR_MODES(rbf_octree_opencl_half, "rbf", "octree-opencl-half",
                     "octree-opencl-half (this build has no OpenCL: renders with octree-cpu and reports the fallback)", false,
                     kRbfRenderModes, [] { return std::make_unique<OctreeOpenClFallback>("octree-opencl-half"); });

}  // namespace fcv::rbf
#endif  // FCV_RBF_OPENCL
