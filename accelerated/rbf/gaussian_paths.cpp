// The ISA paths of the Gaussian batch (gaussian_batch.h): scalar, AVX2+FMA and AVX-512F, each at
// a few batch widths, and the run-time choice between them. The vector paths are compiled with
// __attribute__((target(...))) whatever the build's -march, so a FCV_NATIVE=OFF build (x86-64
// baseline) still has them and picks the widest the CPU runs (__builtin_cpu_supports, which also
// checks that the OS saves the wider registers).
//
// Per lane and Gaussian j, in this order (gaussian_batch.h): d = x − c_j (3 sub), ‖d‖² (mul, 2 FMA),
// · (−a_j) (mul), clamp at −126 (max), rounding by the magic constant (add, 2 sub), the degree-5
// polynomial (5 FMA), 2^n from the rounded sum's low bits (integer shift and add), · 2^n (mul),
// sum += w_j · (…) (FMA).
#include "accelerated/rbf/gaussian_batch.h"

#include "core/error.h"

#include <algorithm>
#include <cstdlib>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define FCV_RBF_X86 1
#endif

namespace fcv::rbf {
namespace {

// ---- scalar: one lane at a time --------------------------------------------------------------
template <int W>
void accumulate_scalar(const float* cx, const float* cy, const float* cz, const float* a, const float* w,
                       unsigned count, const float* xyz, float* acc) {
  for (int p = 0; p < W; ++p) {
    const float px = xyz[p], py = xyz[W + p], pz = xyz[2 * W + p];
    float sum = acc[p];
    for (unsigned j = 0; j < count; ++j) {
      const float dx = px - cx[j], dy = py - cy[j], dz = pz - cz[j];
      float x = (dx * dx + dy * dy + dz * dz) * -a[j];
      x = x < -126.0f ? -126.0f : x;
      const float t = x + kRoundMagic;
      const float f = x - (t - kRoundMagic);
      float q = f * kExp2Poly[5] + kExp2Poly[4];
      q = q * f + kExp2Poly[3];
      q = q * f + kExp2Poly[2];
      q = q * f + kExp2Poly[1];
      q = q * f + kExp2Poly[0];
      const std::uint32_t scale = (std::bit_cast<std::uint32_t>(t) << 23) + (127u << 23);
      sum += w[j] * (q * std::bit_cast<float>(scale));
    }
    acc[p] = sum;
  }
}

#ifdef FCV_RBF_X86
// ---- AVX2 + FMA: R ymm registers of 8 lanes ---------------------------------------------------
template <int R>
__attribute__((target("avx2,fma"))) void accumulate_avx2(const float* cx, const float* cy, const float* cz,
                                                         const float* a, const float* w, unsigned count,
                                                         const float* xyz, float* acc) {
  constexpr int W = 8 * R;
  __m256 px[R], py[R], pz[R], sum[R];
  for (int r = 0; r < R; ++r) {
    px[r] = _mm256_loadu_ps(xyz + 8 * r);
    py[r] = _mm256_loadu_ps(xyz + W + 8 * r);
    pz[r] = _mm256_loadu_ps(xyz + 2 * W + 8 * r);
    sum[r] = _mm256_loadu_ps(acc + 8 * r);
  }
  const __m256 lo = _mm256_set1_ps(-126.0f), magic = _mm256_set1_ps(kRoundMagic);
  const __m256 c0 = _mm256_set1_ps(kExp2Poly[0]), c1 = _mm256_set1_ps(kExp2Poly[1]), c2 = _mm256_set1_ps(kExp2Poly[2]),
               c3 = _mm256_set1_ps(kExp2Poly[3]), c4 = _mm256_set1_ps(kExp2Poly[4]), c5 = _mm256_set1_ps(kExp2Poly[5]);
  const __m256i bias = _mm256_set1_epi32(127 << 23);
  const __m256 minus = _mm256_set1_ps(-0.0f);
  for (unsigned j = 0; j < count; ++j) {
    const __m256 x = _mm256_broadcast_ss(cx + j), y = _mm256_broadcast_ss(cy + j), z = _mm256_broadcast_ss(cz + j);
    const __m256 na = _mm256_xor_ps(_mm256_broadcast_ss(a + j), minus), wj = _mm256_broadcast_ss(w + j);
#pragma GCC unroll 8
    for (int r = 0; r < R; ++r) {
      const __m256 dx = _mm256_sub_ps(px[r], x), dy = _mm256_sub_ps(py[r], y), dz = _mm256_sub_ps(pz[r], z);
      __m256 d2 = _mm256_mul_ps(dx, dx);
      d2 = _mm256_fmadd_ps(dy, dy, d2);
      d2 = _mm256_fmadd_ps(dz, dz, d2);
      const __m256 e = _mm256_max_ps(_mm256_mul_ps(d2, na), lo);
      const __m256 t = _mm256_add_ps(e, magic);
      const __m256 f = _mm256_sub_ps(e, _mm256_sub_ps(t, magic));
      __m256 q = _mm256_fmadd_ps(f, c5, c4);
      q = _mm256_fmadd_ps(q, f, c3);
      q = _mm256_fmadd_ps(q, f, c2);
      q = _mm256_fmadd_ps(q, f, c1);
      q = _mm256_fmadd_ps(q, f, c0);
      const __m256 scale = _mm256_castsi256_ps(_mm256_add_epi32(_mm256_slli_epi32(_mm256_castps_si256(t), 23), bias));
      sum[r] = _mm256_fmadd_ps(wj, _mm256_mul_ps(q, scale), sum[r]);
    }
  }
  for (int r = 0; r < R; ++r) _mm256_storeu_ps(acc + 8 * r, sum[r]);
}

// ---- AVX-512F: R zmm registers of 16 lanes ----------------------------------------------------
template <int R>
__attribute__((target("avx512f"))) void accumulate_avx512(const float* cx, const float* cy, const float* cz,
                                                          const float* a, const float* w, unsigned count,
                                                          const float* xyz, float* acc) {
  constexpr int W = 16 * R;
  __m512 px[R], py[R], pz[R], sum[R];
  for (int r = 0; r < R; ++r) {
    px[r] = _mm512_loadu_ps(xyz + 16 * r);
    py[r] = _mm512_loadu_ps(xyz + W + 16 * r);
    pz[r] = _mm512_loadu_ps(xyz + 2 * W + 16 * r);
    sum[r] = _mm512_loadu_ps(acc + 16 * r);
  }
  const __m512 lo = _mm512_set1_ps(-126.0f), magic = _mm512_set1_ps(kRoundMagic);
  const __m512 c0 = _mm512_set1_ps(kExp2Poly[0]), c1 = _mm512_set1_ps(kExp2Poly[1]), c2 = _mm512_set1_ps(kExp2Poly[2]),
               c3 = _mm512_set1_ps(kExp2Poly[3]), c4 = _mm512_set1_ps(kExp2Poly[4]), c5 = _mm512_set1_ps(kExp2Poly[5]);
  const __m512i bias = _mm512_set1_epi32(127 << 23);
  const __mmask16 all = 0xFFFF;
  for (unsigned j = 0; j < count; ++j) {
    const __m512 x = _mm512_set1_ps(cx[j]), y = _mm512_set1_ps(cy[j]), z = _mm512_set1_ps(cz[j]);
    const __m512 na = _mm512_set1_ps(-a[j]), wj = _mm512_set1_ps(w[j]);
#pragma GCC unroll 8
    for (int r = 0; r < R; ++r) {
      const __m512 dx = _mm512_sub_ps(px[r], x), dy = _mm512_sub_ps(py[r], y), dz = _mm512_sub_ps(pz[r], z);
      __m512 d2 = _mm512_mul_ps(dx, dx);
      d2 = _mm512_fmadd_ps(dy, dy, d2);
      d2 = _mm512_fmadd_ps(dz, dz, d2);
      // (the maskz forms with a full mask: the unmasked ones start from _mm512_undefined_*, which GCC 12
      // warns about under -Wmaybe-uninitialized)
      const __m512 e = _mm512_maskz_max_ps(all, _mm512_mul_ps(d2, na), lo);
      const __m512 t = _mm512_add_ps(e, magic);
      const __m512 f = _mm512_sub_ps(e, _mm512_sub_ps(t, magic));
      __m512 q = _mm512_fmadd_ps(f, c5, c4);
      q = _mm512_fmadd_ps(q, f, c3);
      q = _mm512_fmadd_ps(q, f, c2);
      q = _mm512_fmadd_ps(q, f, c1);
      q = _mm512_fmadd_ps(q, f, c0);
      const __m512 scale = _mm512_castsi512_ps(_mm512_add_epi32(_mm512_maskz_slli_epi32(all, _mm512_castps_si512(t), 23), bias));
      sum[r] = _mm512_fmadd_ps(wj, _mm512_mul_ps(q, scale), sum[r]);
    }
  }
  for (int r = 0; r < R; ++r) _mm512_storeu_ps(acc + 16 * r, sum[r]);
}
#endif

// Default widths per ISA, from bench/kernels/rbf_bench.cpp (rbf/batch-<isa>/<lanes>/<L>) and the
// frame rate of neghip-rbf-slices-400 (wider batches leave more lanes idle in small leaves).
constexpr int kScalarLanes = 16;
constexpr int kAvx2Lanes = 16;
constexpr int kAvx512Lanes = 32;

std::string cpu_lacks(Isa isa) {
  return std::string("this CPU (or its OS) lacks ") + (isa == Isa::avx2 ? "AVX2 and FMA" : "AVX-512F");
}

}  // namespace

const char* isa_name(Isa isa) {
  switch (isa) {
    case Isa::scalar: return "scalar";
    case Isa::avx2: return "avx2";
    case Isa::avx512: return "avx512";
  }
  return "?";
}

const char* GaussianPath::isa_name() const { return rbf::isa_name(isa); }

std::string GaussianPath::describe() const {
  const char* what = isa == Isa::avx2 ? "avx2+fma" : isa == Isa::avx512 ? "avx512f" : "scalar";
  return std::string(what) + ", " + std::to_string(lanes) + " lanes";
}

bool isa_supported(Isa isa) {
  switch (isa) {
    case Isa::scalar: return true;
#ifdef FCV_RBF_X86
    case Isa::avx2: return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case Isa::avx512: return __builtin_cpu_supports("avx512f");
#else
    default: return false;
#endif
  }
  return false;
}

const std::vector<GaussianPath>& gaussian_paths() {
  static const std::vector<GaussianPath> paths = {
      {Isa::scalar, 16, &accumulate_scalar<16>},
#ifdef FCV_RBF_X86
      {Isa::avx2, 8, &accumulate_avx2<1>},      {Isa::avx2, 16, &accumulate_avx2<2>},
      {Isa::avx2, 24, &accumulate_avx2<3>},     {Isa::avx2, 32, &accumulate_avx2<4>},
      {Isa::avx512, 16, &accumulate_avx512<1>}, {Isa::avx512, 32, &accumulate_avx512<2>},
      {Isa::avx512, 64, &accumulate_avx512<4>},
#endif
  };
  return paths;
}

GaussianPath gaussian_path(Isa isa, int lanes) {
  if (lanes == 0) lanes = isa == Isa::avx2 ? kAvx2Lanes : isa == Isa::avx512 ? kAvx512Lanes : kScalarLanes;
  for (const GaussianPath& p : gaussian_paths())
    if (p.isa == isa && p.lanes == lanes) return p;
  std::string widths;
  for (const GaussianPath& p : gaussian_paths())
    if (p.isa == isa) widths += (widths.empty() ? "" : ", ") + std::to_string(p.lanes);
  throw InputError(std::string("FCV_ISA: no ") + isa_name(isa) + " path of " + std::to_string(lanes) +
                   " lanes (compiled: " + (widths.empty() ? "none" : widths) + ")");
}

GaussianPath best_gaussian_path() {
  for (Isa isa : {Isa::avx512, Isa::avx2})
    if (isa_supported(isa)) return gaussian_path(isa);
  return gaussian_path(Isa::scalar);
}

GaussianPath parse_gaussian_path(const std::string& value) {
  if (value.empty() || value == "auto") return best_gaussian_path();
  const auto colon = value.find(':');
  const std::string name = value.substr(0, colon);
  int lanes = 0;
  if (colon != std::string::npos) {
    const std::string n = value.substr(colon + 1);
    char* end = nullptr;
    const long v = std::strtol(n.c_str(), &end, 10);
    if (n.empty() || *end != '\0' || v <= 0 || v > kMaxLanes)
      throw InputError("FCV_ISA=" + value + ": the width after ':' must be a lane count (e.g. avx2:16)");
    lanes = int(v);
  }
  Isa isa;
  if (name == "scalar") isa = Isa::scalar;
  else if (name == "avx2") isa = Isa::avx2;
  else if (name == "avx512") isa = Isa::avx512;
  else throw InputError("FCV_ISA=" + value + ": expected scalar, avx2 or avx512 (optionally :LANES), or auto");
  if (!isa_supported(isa)) throw InputError("FCV_ISA=" + value + ": " + cpu_lacks(isa));
  return gaussian_path(isa, lanes);
}

GaussianPath selected_gaussian_path(bool* forced) {
  const char* env = std::getenv("FCV_ISA");
  const std::string value = env ? env : "";
  if (forced) *forced = !value.empty() && value != "auto";
  return parse_gaussian_path(value);
}

}  // namespace fcv::rbf
