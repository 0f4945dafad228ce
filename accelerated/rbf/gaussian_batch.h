// The inner loop of the CPU octree variant: a batch of fragments against a run of a cell's RBFs,
// the per-fragment sum of Fig. 5 (seed paper §6.3) in float:
//   acc[p] += Σ_j w_j · 2^(−a_j ‖x_p − μ_j‖²),   a_j = log2(e) / (2σ_j²)
// (base-2 exponential as in the paper, with the correction factor folded into a_j). The batch
// loop is innermost and branch-free so that the compiler vectorizes it across fragments (each
// lane its own accumulator: no reassociation, no -ffast-math needed); 2^x is a polynomial that
// vectorizes where std::exp2 would not.
#pragma once
#include <bit>
#include <cmath>
#include <cstdint>

namespace fcv::rbf {

constexpr int kBatch = 16;  // fragments per batch: one AVX-512 register of floats

// 2^x for x ≤ 0 (clamped below at −126, where the result is ~1e-38): 2^round(x) from the exponent
// bits times 2^f, f ∈ [−½, ½], by its degree-7 Taylor polynomial (relative error < 3e-9 + float rounding).
inline float exp2_nonpositive(float x) {
  x = x < -126.0f ? -126.0f : x;
  const float n = std::nearbyint(x);
  const float f = x - n;
  float p = 1.5252734e-5f;            // ln2^7 / 7!
  p = p * f + 1.5403530e-4f;          // ln2^6 / 6!
  p = p * f + 1.3333558e-3f;          // ln2^5 / 5!
  p = p * f + 9.6181291e-3f;          // ln2^4 / 4!
  p = p * f + 5.5504109e-2f;          // ln2^3 / 3!
  p = p * f + 2.4022651e-1f;          // ln2^2 / 2!
  p = p * f + 6.9314718e-1f;          // ln2
  p = p * f + 1.0f;
  const std::int32_t bits = (std::int32_t(n) + 127) << 23;
  return p * std::bit_cast<float>(bits);
}

// acc[p] += Σ_{j < count} w[j] 2^(−a[j] |x_p − c_j|²) for the kBatch fragments (px, py, pz).
inline void accumulate_gaussians(const float* cx, const float* cy, const float* cz, const float* a, const float* w,
                                 unsigned count, const float* px, const float* py, const float* pz, float* acc) {
  for (unsigned j = 0; j < count; ++j) {
    const float mx = cx[j], my = cy[j], mz = cz[j], aj = a[j], wj = w[j];
    for (int p = 0; p < kBatch; ++p) {
      const float dx = px[p] - mx, dy = py[p] - my, dz = pz[p] - mz;
      acc[p] += wj * exp2_nonpositive(-aj * (dx * dx + dy * dy + dz * dz));
    }
  }
}

}  // namespace fcv::rbf
