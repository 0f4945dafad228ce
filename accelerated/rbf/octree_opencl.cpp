// Variants "octree-opencl" and "octree-opencl-half" of technique "rbf": the octree's cell-wise
// reconstruction (octree_fragments.h) with the per-fragment sums of Fig. 5 in OpenCL kernels —
// slice and cutting-plane fragments ("reconstruct") and the analytic gradient for isosurface
// shading (§6.3, Eq. 4: "gradient"). Written for any OpenCL 2+ device; run on PoCL here.
//
// A work-item evaluates one batch of 16 fragments of one leaf as float16 vectors (explicit
// vectors are what PoCL vectorizes well, TOOLCHAIN.md; on a GPU they are 16 independent lanes).
// Coordinates are local to the leaf's centre, so that the half variant, which stores centres and
// fragment positions as half floats (vload_half: the paper's 16-bit registers, §7), keeps its
// 11-bit mantissa for the short distances inside a cell; its arithmetic stays float where the
// device has no cl_khr_fp16 (PoCL).
//
// Without an OpenCL platform or device at run time the variant renders with octree-cpu and says
// so once on stderr; its output then carries the counter "opencl_fallback" = 1.
#if FCV_RBF_OPENCL
#include "accelerated/rbf/octree_cpu.h"
#include "accelerated/rbf/octree_fragments.h"
#include "core/error.h"
#include "core/parallel.h"

#define CL_HPP_ENABLE_EXCEPTIONS
#include <CL/opencl.hpp>

#include <cmath>
#include <cstring>
#include <iostream>
#include <limits>
#include <mutex>
#include <optional>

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

// One batch: 16 fragments of one leaf, the leaf's RBFs in passes of at most pass_size (Fig. 3),
// the running sum in registers between passes. Terms w 2^(-a |x - mu|^2), a = log2(e) / (2 sigma^2).
kernel void reconstruct(global const store_t* fx, global const store_t* fy, global const store_t* fz,
                        global const int* batch_leaf, global const uint2* leaf_rbfs,
                        global const store_t* cx, global const store_t* cy, global const store_t* cz,
                        global const float* a, global const float* w, uint pass_size, global float* out) {
  const size_t b = get_global_id(0);
  const float16 px = LOAD16(b, fx), py = LOAD16(b, fy), pz = LOAD16(b, fz);
  const uint2 r = leaf_rbfs[batch_leaf[b]];  // offset, padded count
  float16 acc = 0.0f;
  for (uint first = 0; first < r.y; first += pass_size) {
    const uint end = r.x + min(r.y, first + pass_size);
    for (uint j = r.x + first; j < end; ++j) {
      const float16 dx = px - LOAD1(j, cx), dy = py - LOAD1(j, cy), dz = pz - LOAD1(j, cz);
      acc = mad((float16)w[j], exp2(-a[j] * mad(dx, dx, mad(dy, dy, dz * dz))), acc);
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
    g -= (2.0f * M_LN2_F * a[j] * w[j] * exp2(-a[j] * dot(d, d))) * d;
  }
  out[i] = (float4)(g, 0.0f);
}
)CLC";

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

class OctreeOpenCl : public Variant {
 public:
  explicit OctreeOpenCl(bool half) : half_(half) {}

  void prepare(const Scene& scene, const RenderSettings& settings) override {
    threads_ = settings.threads;
    model_ = load_scene_model(scene, threads_);
    rbf_ = parse_rbf_scene(scene, *model_);
    frame_.emplace(scene, *model_, rbf_);
    octree_ = std::make_unique<Octree>(*model_, rbf_.octree);
    try {
      std::vector<cl::Platform> platforms;
      cl::Platform::get(&platforms);
      std::vector<cl::Device> devices;
      for (const auto& p : platforms) {  // a GPU first, else any device
        std::vector<cl::Device> d;
        try { p.getDevices(CL_DEVICE_TYPE_ALL, &d); } catch (const cl::Error&) { continue; }
        for (const auto& dev : d) {
          if (dev.getInfo<CL_DEVICE_TYPE>() & CL_DEVICE_TYPE_GPU)
            devices.insert(devices.begin(), dev);
          else
            devices.push_back(dev);
        }
      }
      if (devices.empty()) throw std::runtime_error("no OpenCL platform or device");
      device_ = devices.front();
      context_ = cl::Context(device_);
      queue_ = cl::CommandQueue(context_, device_, CL_QUEUE_PROFILING_ENABLE);
      program_ = cl::Program(context_, kKernels);
      const std::string options = std::string("-cl-fast-relaxed-math") + (half_ ? " -DHALF_STORAGE" : "");
      try {
        program_.build(std::vector<cl::Device>{device_}, options.c_str());
      } catch (const cl::BuildError&) {
        throw std::runtime_error("OpenCL program build failed: " + program_.getBuildInfo<CL_PROGRAM_BUILD_LOG>(device_));
      }
      reconstruct_ = cl::Kernel(program_, "reconstruct");
      gradient_ = cl::Kernel(program_, "gradient");
      upload_octree();
    } catch (const std::exception& e) {
      static std::once_flag said;
      std::call_once(said, [&] {
        std::cerr << "fcv: rbf/" << (half_ ? "octree-opencl-half" : "octree-opencl") << ": OpenCL unavailable (" << e.what()
                  << "); rendering with octree-cpu\n";
      });
      fallback_ = std::make_unique<OctreeCpu>();
      fallback_->prepare(scene, settings);
    }
  }

  RenderOutput render() override {
    if (fallback_) {
      RenderOutput out = fallback_->render();
      out.counters["opencl_fallback"] = 1;
      return out;
    }
    const RenderFrame& frame = *frame_;
    const CellTraversal traversal(*octree_, frame);
    std::vector<FragmentBatches> tiles(traversal.tiles());
    std::vector<OctreeWork> tile_work(tiles.size());
    parallel_for(0, tiles.size(), threads_, [&](std::size_t t) {
      tiles[t] = traversal.tile(t);
      tile_work[t] = traversal.work(tiles[t]);
    });
    // The tiles' batches one after another: batch offsets per tile, then a parallel fill.
    std::vector<std::size_t> first_batch(tiles.size() + 1, 0);
    OctreeWork work;
    for (std::size_t t = 0; t < tiles.size(); ++t) {
      first_batch[t + 1] = first_batch[t] + tiles[t].size();
      work.add(tile_work[t]);
    }
    const std::size_t batches = first_batch.back(), n = batches * kBatch;
    std::vector<int> batch_leaf(batches);
    std::vector<float> fx(n), fy(n), fz(n);
    parallel_for(0, tiles.size(), threads_, [&](std::size_t t) {
      const FragmentBatches& tile = tiles[t];
      for (std::size_t b = 0; b < tile.size(); ++b) {
        batch_leaf[first_batch[t] + b] = tile.leaf[b];
        const Eigen::Vector3d& centre = leaf_centre_[std::size_t(tile.leaf[b])];
        for (std::size_t p = 0; p < std::size_t(kBatch); ++p) {
          const std::size_t i = (first_batch[t] + b) * kBatch + p;
          const Eigen::Vector3d local = tile.position[b * kBatch + p] - centre;
          fx[i] = float(local.x());
          fy[i] = float(local.y());
          fz[i] = float(local.z());
        }
      }
    });
    RenderOutput out;
    out.field.resize(frame.fragment_count());
    double kernel_ms = 0;
    if (batches > 0) {
      cl::Buffer bx = store(fx), by = store(fy), bz = store(fz);
      cl::Buffer leaves(context_, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, batches * sizeof(int), batch_leaf.data());
      cl::Buffer result(context_, CL_MEM_WRITE_ONLY, n * sizeof(float));
      int arg = 0;
      for (const cl::Buffer* b : {&bx, &by, &bz, &leaves, &leaf_rbfs_, &cx_, &cy_, &cz_, &a_, &w_}) reconstruct_.setArg(arg++, *b);
      reconstruct_.setArg(arg++, cl_uint(std::min<std::uint32_t>(octree_->pass_size(), 1u << 30)));
      reconstruct_.setArg(arg++, result);
      cl::Event done;
      queue_.enqueueNDRangeKernel(reconstruct_, cl::NullRange, cl::NDRange(batches), cl::NullRange, nullptr, &done);
      std::vector<float> values(n);
      queue_.enqueueReadBuffer(result, CL_TRUE, 0, n * sizeof(float), values.data());
      kernel_ms += 1e-6 * double(done.getProfilingInfo<CL_PROFILING_COMMAND_END>() - done.getProfilingInfo<CL_PROFILING_COMMAND_START>());
      const float bias = float(model_->bias);
      parallel_for(0, tiles.size(), threads_, [&](std::size_t t) {
        const FragmentBatches& tile = tiles[t];
        for (std::size_t b = 0; b < tile.size(); ++b)
          for (std::size_t p = 0; p < std::size_t(tile.lanes[b]); ++p) {  // Fig. 5: "add bias and interpolated error"
            const float v = values[(first_batch[t] + b) * kBatch + p];
            out.field[tile.field_index[b * kBatch + p]] =
                double(v + bias + float(octree_->corner_error(tile.leaf[b], tile.position[b * kBatch + p])));
          }
      });
    }
    std::vector<Eigen::Vector3d> gradients;
    if (rbf_.mode == RenderMode::Iso) kernel_ms += iso_gradients(out.field, gradients);
    std::size_t hits = 0;
    out.image = compose_image(frame, rbf_, out.field,
                              [&](int x, int y, const Eigen::Vector3d&) { return gradients[std::size_t(y) * std::size_t(frame.width()) + std::size_t(x)]; },
                              threads_, &hits);
    out.counters["fragments"] = double(frame.fragment_count());
    out.counters["gaussians_evaluated"] = work.gaussians;
    out.counters["gaussians_padding"] = work.padding;
    out.counters["fragment_passes"] = work.passes;
    out.counters["gradients"] = double(hits);
    out.counters["kernel_ms"] = kernel_ms;
    add_octree_counters(*octree_, out);
    return out;
  }

  std::size_t model_bytes() const override {
    if (fallback_) return fallback_->model_bytes();
    return octree_ ? octree_->bytes() - (half_ ? 3 * sizeof(std::uint16_t) * octree_->rbfs().size() : 0) : 0;
  }

 private:
  bool half_;
  int threads_ = 0;
  std::shared_ptr<const Model> model_;
  RbfScene rbf_;
  std::optional<RenderFrame> frame_;
  std::unique_ptr<Octree> octree_;
  std::unique_ptr<OctreeCpu> fallback_;
  cl::Device device_;
  cl::Context context_;
  cl::CommandQueue queue_;
  cl::Program program_;
  cl::Kernel reconstruct_, gradient_;
  cl::Buffer leaf_rbfs_, cx_, cy_, cz_, a_, w_;
  std::vector<Eigen::Vector3d> leaf_centre_;  // per cell (leaves only used)

  // Floats as the variant stores them: float, or half bits.
  cl::Buffer store(const std::vector<float>& v) {
    if (v.empty()) return cl::Buffer(context_, CL_MEM_READ_ONLY, 16);
    if (!half_) return cl::Buffer(context_, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, v.size() * sizeof(float), const_cast<float*>(v.data()));
    std::vector<std::uint16_t> h(v.size());
    parallel_for(0, (v.size() + 4095) / 4096, threads_, [&](std::size_t c) {
      for (std::size_t i = c * 4096; i < std::min(v.size(), (c + 1) * 4096); ++i) h[i] = to_half(v[i]);
    });
    return cl::Buffer(context_, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, h.size() * sizeof(std::uint16_t), h.data());
  }

  // The leaves' lists, centres local to their leaf (§6.2: one texture set for all cells).
  void upload_octree() {
    const auto& cells = octree_->cells();
    const RbfArrays& r = octree_->rbfs();
    leaf_centre_.resize(cells.size());
    std::vector<cl_uint2> ranges(cells.size(), cl_uint2{{0, 0}});
    std::vector<float> cx(r.size()), cy(r.size()), cz(r.size());
    for (std::size_t c = 0; c < cells.size(); ++c) {
      leaf_centre_[c] = 0.5 * (cells[c].lo + cells[c].hi);
      if (!cells[c].leaf()) continue;
      ranges[c] = cl_uint2{{cells[c].offset, cells[c].padded}};
      for (std::uint32_t j = cells[c].offset; j < cells[c].offset + cells[c].padded; ++j) {
        const bool real = r.index[j] != std::numeric_limits<std::uint32_t>::max();
        const Eigen::Vector3d m = real ? model_->centers[r.index[j]] : leaf_centre_[c];
        cx[j] = float(m.x() - leaf_centre_[c].x());
        cy[j] = float(m.y() - leaf_centre_[c].y());
        cz[j] = float(m.z() - leaf_centre_[c].z());
      }
    }
    leaf_rbfs_ = cl::Buffer(context_, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, ranges.size() * sizeof(cl_uint2), ranges.data());
    cx_ = store(cx);
    cy_ = store(cy);
    cz_ = store(cz);
    auto floats = [&](const std::vector<float>& v) {
      return v.empty() ? cl::Buffer(context_, CL_MEM_READ_ONLY, 16)
                       : cl::Buffer(context_, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, v.size() * sizeof(float), const_cast<float*>(v.data()));
    };
    a_ = floats(r.a);
    w_ = floats(r.w);
  }

  // Gradients at every pixel's isosurface hit, by the "gradient" kernel; returns its milliseconds.
  double iso_gradients(const std::vector<double>& field, std::vector<Eigen::Vector3d>& gradients) {
    const RenderFrame& frame = *frame_;
    gradients.assign(std::size_t(frame.width()) * std::size_t(frame.height()), Eigen::Vector3d::Zero());
    std::vector<cl_float4> points;
    std::vector<int> leaves;
    std::vector<std::size_t> pixels;
    for (int y = 0; y < frame.height(); ++y)
      for (int x = 0; x < frame.width(); ++x)
        if (const int k = iso_hit(frame, rbf_, field, x, y); k >= 0) {
          const Eigen::Vector3d p = frame.fragment(x, y, k);
          const int leaf = octree_->leaf_of(p);
          const Eigen::Vector3d local = p - leaf_centre_[std::size_t(leaf)];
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

FCV_REGISTER_VARIANT(rbf_octree_opencl, "rbf", "octree-opencl",
                     "octree cell-wise reconstruction in OpenCL float16 kernels (slices, plane, isosurface gradient); "
                     "falls back to octree-cpu without an OpenCL device",
                     false, [] { return std::make_unique<OctreeOpenCl>(false); });
FCV_REGISTER_VARIANT(rbf_octree_opencl_half, "rbf", "octree-opencl-half",
                     "octree-opencl with centres and fragment positions stored as half floats (cell-local), float arithmetic",
                     false, [] { return std::make_unique<OctreeOpenCl>(true); });

}  // namespace fcv::rbf
#endif  // FCV_RBF_OPENCL
