// The inner loop of the octree variants: a batch of fragments against a run of a cell's RBFs,
// the per-fragment sum of Fig. 5 (seed paper §6.3) in float:
//   acc[p] += Σ_j w_j · 2^(−a_j ‖x_p − μ_j‖²),   a_j = log2(e) / (2σ_j²)
// (base-2 exponential as in the paper, with the correction factor folded into a_j). Positions
// and centres are relative to the cell's origin (OctreeCell::origin), so that float keeps its
// precision for the short distances inside a cell.
//
// Each lane is one fragment with its own accumulator, so no sum is reassociated and no
// -ffast-math is needed; the result does not depend on the thread count. 2^x is the polynomial
// below, evaluated the same way in the OpenCL kernels (octree_opencl.cpp gets the coefficients from
// kExp2Poly through -D options). octree-cpu runs one of the ISA paths at the end of this file
// (intrinsics, chosen at run time); accumulate_gaussians below, on GCC/Clang vector types of kBatch
// floats, is the generic form the tests and the OpenCL comparison use. (GCC lowers those 64-byte
// vectors badly without AVX-512, through the stack: 0.36 G Gaussians/s against the AVX2 path's
// 2.0 G on one Zen 3 core, bench/kernels/rbf_bench.cpp.)
//
// Operations per Gaussian (one lane): 3 sub, 1 mul + 2 FMA (‖d‖²), 1 mul (·a), then 2^x:
// 1 max (clamp), 1 add + 2 sub (rounding), 5 FMA (polynomial), 1 integer shift + add (2^n), 1 mul,
// and 1 FMA (· w, accumulate): 25 flops counting an FMA as 2 (see bench/kernels/rbf_bench.cpp),
// of which 8 FMAs (kFmasPerGaussian: the part of the work a device's FMA peak measures).
#pragma once
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace fcv::rbf {

constexpr int kBatch = 16;     // fragments per batch of the OpenCL kernels and the generic Lanes below
constexpr int kMaxLanes = 64;  // the widest batch of any ISA path (GaussianPath::lanes)
// FMAs per Gaussian and lane (header comment: 2 for |d|², 5 for the polynomial, 1 for the sum).
constexpr double kFmasPerGaussian = 8;

// 2^f ≈ Σ kExp2Poly[k] f^k for f ∈ [−½, ½]: a degree-5 fit of relative error 1.6e-7 (2.4e-7 with float
// rounding); 2^x = 2^f · 2^n for x = n + f, n the nearest integer.
inline constexpr float kExp2Poly[6] = {1.0f, 6.931469440e-01f, 2.402211875e-01f, 5.550709367e-02f, 9.675553069e-03f,
                                       1.327777747e-03f};
// Rounding by adding 1.5 · 2^23: for |x| < 2^22 the sum's low mantissa bits are the nearest integer
// (needs IEEE adds: neither -ffast-math nor -cl-fast-relaxed-math may reassociate (x + M) − M).
inline constexpr float kRoundMagic = 12582912.0f;

using Lanes = float __attribute__((vector_size(kBatch * sizeof(float))));
using LaneBits = std::uint32_t __attribute__((vector_size(kBatch * sizeof(float))));

// (Lanes are passed by reference and returned through out-parameters: no 64-byte vector crosses a
// call by value, which GCC would warn about without AVX-512.)
inline void load_lanes(const float* p, Lanes& v) { std::memcpy(&v, p, sizeof v); }
inline void store_lanes(float* p, const Lanes& v) { std::memcpy(p, &v, sizeof v); }

// y = 2^x for x ≤ 0, clamped below at −126 (where the result is ~1e-38). Lane-wise.
inline void exp2_nonpositive(const Lanes& arg, Lanes& y) {
  const Lanes x = arg < -126.0f ? Lanes{} - 126.0f : arg;
  const Lanes t = x + kRoundMagic;
  const Lanes f = x - (t - kRoundMagic);
  Lanes p = f * kExp2Poly[5] + kExp2Poly[4];
  p = p * f + kExp2Poly[3];
  p = p * f + kExp2Poly[2];
  p = p * f + kExp2Poly[1];
  p = p * f + kExp2Poly[0];
  // 2^n: the exponent field n + 127; bits(t) = bits(M) + n and bits(M) << 23 wraps to 0.
  const LaneBits scale = (LaneBits(t) << 23) + (127u << 23);
  y = p * Lanes(scale);
}

// Scalar form of the same 2^x (tests and single points).
inline float exp2_nonpositive(float x) {
  Lanes v{}, y;
  v[0] = x;
  exp2_nonpositive(v, y);
  return y[0];
}

// acc += Σ_{j < count} w[j] 2^(−a[j] |x − c_j|²) for the kBatch fragments of `xyz`
// (x[kBatch], y[kBatch], z[kBatch], relative to the cell's origin, as the centres).
inline void accumulate_gaussians(const float* cx, const float* cy, const float* cz, const float* a, const float* w,
                                 unsigned count, const float* xyz, float* acc) {
  Lanes px, py, pz, sum, e;
  load_lanes(xyz, px);
  load_lanes(xyz + kBatch, py);
  load_lanes(xyz + 2 * kBatch, pz);
  load_lanes(acc, sum);
  for (unsigned j = 0; j < count; ++j) {
    const Lanes dx = px - cx[j], dy = py - cy[j], dz = pz - cz[j];
    exp2_nonpositive((dx * dx + dy * dy + dz * dz) * -a[j], e);
    sum += w[j] * e;
  }
  store_lanes(acc, sum);
}

// ---- ISA paths (gaussian_paths.cpp) -------------------------------------------------------
// The same batch sum, written per vector ISA and batch width, chosen at run time so that one
// binary (FCV_NATIVE=ON or OFF) runs the widest path the CPU has:
//   scalar    portable C++, one lane at a time (what the compiler makes of it for the build's -march);
//   avx2      AVX2 + FMA intrinsics, 8 lanes per ymm register;
//   avx512    AVX-512F intrinsics, 16 lanes per zmm register (compiled always, through
//             __attribute__((target)); selected only where the CPU and OS have it).
// Every path evaluates the same operations in the same order per lane (a lane's sum over j is
// sequential, as above); they differ only in FMA contraction (the scalar path contracts where
// the compiler does), so they agree to a few float roundings per term (tests/rbf/test_isa_paths.cpp).
// The environment variable FCV_ISA=scalar|avx2|avx512[:LANES] forces a path (and a batch width);
// the variant reports the path it ran in its record's code_path.
enum class Isa { scalar, avx2, avx512 };

// acc[p] += Σ_j w[j] 2^(−a[j] |x_p − c_j|²) for the `lanes` fragments of xyz (x[lanes], y[lanes], z[lanes]).
using GaussianBatchFn = void (*)(const float* cx, const float* cy, const float* cz, const float* a, const float* w,
                                 unsigned count, const float* xyz, float* acc);

struct GaussianPath {
  Isa isa = Isa::scalar;
  int lanes = kBatch;         // the batch width: fragments per batch (FragmentBatches::width)
  GaussianBatchFn fn = nullptr;
  const char* isa_name() const;                  // "scalar", "avx2", "avx512"
  std::string describe() const;                  // "avx2+fma, 16 lanes"
};

const char* isa_name(Isa isa);
// Whether this CPU (and OS) can run `isa`.
bool isa_supported(Isa isa);
// Every compiled path (each ISA at each batch width), whether or not this CPU runs it.
const std::vector<GaussianPath>& gaussian_paths();
// The path of `isa` at `lanes` (0: the ISA's default width, the fastest measured); InputError
// when none is compiled; does not check isa_supported.
GaussianPath gaussian_path(Isa isa, int lanes = 0);
// The widest ISA this CPU has, at its default width.
GaussianPath best_gaussian_path();
// The path a render uses: FCV_ISA when set (InputError when it names an unknown ISA or width, or
// an ISA this CPU lacks), else best_gaussian_path(). `forced` (optional) tells which.
GaussianPath selected_gaussian_path(bool* forced = nullptr);
// The same for a given FCV_ISA value ("" = not set).
GaussianPath parse_gaussian_path(const std::string& value);

}  // namespace fcv::rbf
