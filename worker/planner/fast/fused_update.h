#pragma once

#include <cstdint>

namespace stitchlab::planner::fast {

// The scalars of one AdamW step of one parameter tensor, as torch::optim::AdamW computes them
// (in double, then used as float by its float kernels), and of the EMA update that follows it.
struct AdamWEmaStep {
  float decay;  // 1 − lr · weight_decay
  float beta1, one_minus_beta1;
  float beta2, one_minus_beta2;
  float sqrt_bias_correction2;  // √(1 − β2^step)
  float eps;
  float minus_step_size;  // −lr / (1 − β1^step)
  float ema_rate, one_minus_ema_rate;
};

// torch::optim::AdamW's update of one tensor (decoupled weight decay, then m and v, then
// p −= step_size · m / (√v / √bc2 + eps)) and the trainer's EMA update after it
// (ema = rate · ema + (1 − rate) · p), element by element in one pass over the five arrays of n
// float32 values, in parallel on torch's intra-op threads. Equal to the op-by-op update up to
// float rounding (fused multiply-adds).
void AdamWEmaUpdate(float* param, const float* grad, float* exp_avg, float* exp_avg_sq, float* ema,
                    int64_t n, const AdamWEmaStep& step);

}  // namespace stitchlab::planner::fast
