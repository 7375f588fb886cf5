#pragma once

#include <cstdint>

// What the element-wise kernels of the fast path (fused_ops.cc, group_norm_mish.cc) share:
// their clone attribute and the vectorisable exp and Mish. Only those files include it: it
// needs their compile options (-O3, -fopenmp-simd).
namespace stitchlab::planner::fast {

// Each row function is compiled three times (AVX-512, AVX2 + FMA, baseline x86-64) and the
// loader picks the clone for the running CPU. The loops are written so that GCC vectorises
// them: no calls into libm, exp by a polynomial, reductions declared to `omp simd`.
#define STITCHLAB_ROW_KERNEL \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#define STITCHLAB_INLINE inline __attribute__((always_inline))

// exp(x) to about 2 ulp on [-87, 88] (Cephes' expf polynomial after a Cody–Waite reduction).
// Comparisons instead of fmin/fmax and a truncating conversion instead of floor: those vectorise
// without -ffast-math (libm's keep NaN and errno semantics, which make GCC call them).
STITCHLAB_INLINE float Min(float a, float b) { return a < b ? a : b; }
STITCHLAB_INLINE float Max(float a, float b) { return a > b ? a : b; }

STITCHLAB_INLINE float Exp(float x) {
  x = Min(Max(x, -87.0f), 88.0f);
  const float scaled = x * 1.44269504088896341f;
  // Round to nearest by adding and subtracting 1.5·2^23 (|scaled| < 2^22; without -ffast-math
  // the compiler keeps both): r then stays within ±ln2/2, and no select keeps the loop scalar.
  const float n = (scaled + 12582912.0f) - 12582912.0f;
  float r = x - n * 0.693359375f;
  r = r + n * 2.12194440e-4f;
  float p = 1.9875691500e-4f;
  p = p * r + 1.3981999507e-3f;
  p = p * r + 8.3334519073e-3f;
  p = p * r + 4.1665795894e-2f;
  p = p * r + 1.6666665459e-1f;
  p = p * r + 5.0000001201e-1f;
  p = p * r * r + r + 1.0f;
  const int32_t bits = (static_cast<int32_t>(n) + 127) << 23;
  return p * __builtin_bit_cast(float, bits);
}

// Mish(z) = z·tanh(softplus(z)) with tanh(log(1 + w)) = n / (n + 2), n = w(w + 2), w = e^z:
// one exp. Beyond z = 20 the ratio is 1 in float, and clamping keeps n finite.
struct MishTerms {
  float ratio;  // tanh(softplus(z))
  float slope;  // dMish/dz
};
STITCHLAB_INLINE MishTerms Mish(float z) {
  const float w = Exp(Min(z, 20.0f));
  const float n = w * (w + 2.0f);
  const float inv = 1.0f / (n + 2.0f);
  const float ratio = n * inv;
  return {ratio, ratio + 4.0f * z * w * (w + 1.0f) * inv * inv};
}

}  // namespace stitchlab::planner::fast
