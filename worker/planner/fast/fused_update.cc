#include "worker/planner/fast/fused_update.h"

#include <ATen/Parallel.h>

#include "worker/planner/fast/profile_scope.h"

namespace stitchlab::planner::fast {
namespace {

// Compiled for AVX-512, AVX2 + FMA and baseline x86-64; the loader picks the running CPU's.
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void UpdateRange(
    float* __restrict param, const float* __restrict grad, float* __restrict exp_avg,
    float* __restrict exp_avg_sq, float* __restrict ema, int64_t begin, int64_t end,
    const AdamWEmaStep& s) {
#pragma omp simd
  for (int64_t i = begin; i < end; ++i) {
    const float g = grad[i];
    const float m = exp_avg[i] * s.beta1 + s.one_minus_beta1 * g;
    const float v = exp_avg_sq[i] * s.beta2 + s.one_minus_beta2 * (g * g);
    const float denom = __builtin_sqrtf(v) / s.sqrt_bias_correction2 + s.eps;
    const float p = param[i] * s.decay + s.minus_step_size * (m / denom);
    exp_avg[i] = m;
    exp_avg_sq[i] = v;
    param[i] = p;
    ema[i] = ema[i] * s.ema_rate + s.one_minus_ema_rate * p;
  }
}

}  // namespace

void AdamWEmaUpdate(float* param, const float* grad, float* exp_avg, float* exp_avg_sq, float* ema,
                    int64_t n, const AdamWEmaStep& step) {
  STITCHLAB_PROFILE_SCOPE("fast::adamw_ema_update");
  // A memory-bound pass: threads pay only on large tensors.
  constexpr int64_t kGrain = 1 << 16;
  at::parallel_for(0, n, kGrain, [&](int64_t begin, int64_t end) {
    UpdateRange(param, grad, exp_avg, exp_avg_sq, ema, begin, end, step);
  });
}

}  // namespace stitchlab::planner::fast
