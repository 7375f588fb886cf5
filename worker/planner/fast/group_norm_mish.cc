// The U-Net's GroupNorm + Mish passes of fused_ops.h (GroupNormMishForward and its backward).
#include <ATen/Parallel.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "worker/planner/fast/fused_ops.h"
#include "worker/planner/fast/simd_math.h"

namespace stitchlab::planner::fast {
namespace {

// Σ x and Σ (x − mean)² over n values.
STITCHLAB_ROW_KERNEL float SumRow(const float* x, int64_t n) {
  float sum = 0;
#pragma omp simd reduction(+ : sum)
  for (int64_t i = 0; i < n; ++i) sum += x[i];
  return sum;
}
STITCHLAB_ROW_KERNEL float SquaredDeviationRow(const float* x, float mean, int64_t n) {
  float sum = 0;
#pragma omp simd reduction(+ : sum)
  for (int64_t i = 0; i < n; ++i) sum += (x[i] - mean) * (x[i] - mean);
  return sum;
}

// The U-Net's GroupNorm works on channel-major blocks: a group of `per_group` channels of a
// sequence is one contiguous block of n = per_group · length values, channel after channel.
// Its kernels run over the whole block, with the per-channel gain and beta given expanded to
// one value per element (`gain_at`, `beta_at`), so that a channel of 8 time steps is not a
// vector loop too short to run vectorised.

// out = Mish((x − mean)·rstd·gain + beta) over a group's block.
STITCHLAB_ROW_KERNEL void GroupNormMishBlock(const float* x, float mean, float rstd,
                                             const float* gain_at, const float* beta_at, float* out,
                                             int64_t n) {
#pragma omp simd
  for (int64_t i = 0; i < n; ++i) {
    const float z = (x[i] - mean) * rstd * gain_at[i] + beta_at[i];
    out[i] = z * Mish(z).ratio;
  }
}

// A group's backward, first pass: grad_xhat (into grad_x), grad_z and grad_z·xhat per element
// (for the channels' parameter sums), and the group's Σ grad_xhat and Σ grad_xhat·xhat.
struct GroupSums {
  float grad_xhat = 0, grad_xhat_xhat = 0;
};
STITCHLAB_ROW_KERNEL GroupSums GroupNormMishBackwardBlock(
    const float* grad_out, const float* x, float mean, float rstd, const float* gain_at,
    const float* beta_at, float* grad_x, float* grad_z, float* grad_z_xhat, int64_t n) {
  float gx = 0, gxx = 0;
#pragma omp simd reduction(+ : gx, gxx)
  for (int64_t i = 0; i < n; ++i) {
    const float xhat = (x[i] - mean) * rstd;
    const float gz = grad_out[i] * Mish(xhat * gain_at[i] + beta_at[i]).slope;
    grad_z[i] = gz;
    grad_z_xhat[i] = gz * xhat;
    const float grad_xhat = gz * gain_at[i];
    grad_x[i] = grad_xhat;
    gx += grad_xhat;
    gxx += grad_xhat * xhat;
  }
  return {gx, gxx};
}

// Second pass: grad_x = rstd·(grad_xhat − m1 − xhat·m2) with the group's means m1, m2.
STITCHLAB_ROW_KERNEL void GroupNormFinishBlock(const float* x, float mean, float rstd, float m1,
                                               float m2, float* grad_x, int64_t n) {
#pragma omp simd
  for (int64_t i = 0; i < n; ++i) {
    const float xhat = (x[i] - mean) * rstd;
    grad_x[i] = rstd * (grad_x[i] - m1 - xhat * m2);
  }
}

// values [channels] repeated `length` times each: [channels · length].
std::vector<float> Expanded(const float* values, int64_t channels, int64_t length) {
  std::vector<float> out(static_cast<size_t>(channels * length));
  for (int64_t c = 0; c < channels; ++c) {
    std::fill_n(out.begin() + c * length, length, values[c]);
  }
  return out;
}

}  // namespace

void GroupNormMishForward(const float* x, int64_t batch, int64_t channels, int64_t length,
                          int64_t groups, const float* gain, const float* beta, float eps,
                          const float* addend, float* out, float* mean, float* rstd) {
  const int64_t per_group = channels / groups, l = length, n = per_group * l;
  const std::vector<float> gain_at = Expanded(gain, channels, l),
                           beta_at = Expanded(beta, channels, l);
  at::parallel_for(0, batch * groups, 1, [&](int64_t begin, int64_t end) {
    for (int64_t bg = begin; bg < end; ++bg) {
      const int64_t b = bg / groups, c0 = (bg % groups) * per_group;
      const int64_t offset = (b * channels + c0) * l;
      const float m = SumRow(x + offset, n) / static_cast<float>(n);
      const float r = 1.0f / std::sqrt(SquaredDeviationRow(x + offset, m, n) / n + eps);
      GroupNormMishBlock(x + offset, m, r, gain_at.data() + c0 * l, beta_at.data() + c0 * l,
                         out + offset, n);
      if (addend != nullptr) {
        for (int64_t c = c0; c < c0 + per_group; ++c) {
          float* row = out + (b * channels + c) * l;
          const float add = addend[b * channels + c];
          for (int64_t h = 0; h < l; ++h) row[h] += add;
        }
      }
      mean[bg] = m;
      rstd[bg] = r;
    }
  });
}

void GroupNormMishBackward(const float* grad_out, const float* x, int64_t batch, int64_t channels,
                           int64_t length, int64_t groups, const float* mean, const float* rstd,
                           const float* gain, const float* beta, float* grad_x, float* grad_gain,
                           float* grad_beta, float* grad_addend) {
  const int64_t per_group = channels / groups, l = length, n = per_group * l;
  const std::vector<float> gain_at = Expanded(gain, channels, l),
                           beta_at = Expanded(beta, channels, l);
  const int threads = at::get_num_threads();
  // Per-thread partial sums of the parameter gradients, added in thread order (deterministic
  // for a given thread count).
  std::vector<float> partial(static_cast<size_t>(threads) * 2 * channels, 0.0f);
  at::parallel_for(0, batch * groups, 1, [&](int64_t begin, int64_t end) {
    float* gain_sum = partial.data() + at::get_thread_num() * 2 * channels;
    float* beta_sum = gain_sum + channels;
    std::vector<float> grad_z(n), grad_z_xhat(n);
    for (int64_t bg = begin; bg < end; ++bg) {
      const int64_t b = bg / groups, c0 = (bg % groups) * per_group;
      const int64_t offset = (b * channels + c0) * l;
      const GroupSums sums = GroupNormMishBackwardBlock(
          grad_out + offset, x + offset, mean[bg], rstd[bg], gain_at.data() + c0 * l,
          beta_at.data() + c0 * l, grad_x + offset, grad_z.data(), grad_z_xhat.data(), n);
      for (int64_t c = c0; c < c0 + per_group; ++c) {
        const int64_t k = (c - c0) * l;
        float gg = 0, gb = 0, go = 0;
        for (int64_t h = 0; h < l; ++h) {
          gg += grad_z_xhat[k + h];
          gb += grad_z[k + h];
          go += grad_out[offset + k + h];
        }
        gain_sum[c] += gg;
        beta_sum[c] += gb;
        if (grad_addend) grad_addend[b * channels + c] = go;
      }
      GroupNormFinishBlock(x + offset, mean[bg], rstd[bg], sums.grad_xhat / n,
                           sums.grad_xhat_xhat / n, grad_x + offset, n);
    }
  });
  std::memset(grad_gain, 0, channels * sizeof(float));
  std::memset(grad_beta, 0, channels * sizeof(float));
  for (int t = 0; t < threads; ++t) {
    for (int64_t c = 0; c < channels; ++c) {
      grad_gain[c] += partial[t * 2 * channels + c];
      grad_beta[c] += partial[t * 2 * channels + channels + c];
    }
  }
}

}  // namespace stitchlab::planner::fast
