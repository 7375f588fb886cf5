// The U-Nets' GroupNorm + Mish passes of fused_ops.h (GroupNormMishForward and its backward).
#include <ATen/Parallel.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "worker/planner/fast/fused_ops.h"
#include "worker/planner/fast/profile_scope.h"
#include "worker/planner/fast/simd_math.h"

namespace stitchlab::planner::fast {
namespace {

// The buffers are time-major: a sequence is `length` rows of `channels` values, and a group is
// the same `per_group` consecutive channels of every row. Each kernel below runs along one row
// (channels wide), with per-channel vectors for what the groups fix: their mean and 1/std, and
// the gain and beta, so the loops vectorise over channels at every row.

// acc[c] += x[c].
STITCHLAB_ROW_KERNEL void AccumulateRow(const float* x, float* acc, int64_t c) {
#pragma omp simd
  for (int64_t i = 0; i < c; ++i) acc[i] += x[i];
}
// acc[c] += (x[c] − mean_at[c])².
STITCHLAB_ROW_KERNEL void AccumulateSquaredDeviationRow(const float* x, const float* mean_at,
                                                        float* acc, int64_t c) {
#pragma omp simd
  for (int64_t i = 0; i < c; ++i) acc[i] += (x[i] - mean_at[i]) * (x[i] - mean_at[i]);
}

// out = Mish((x − mean)·rstd·gain + beta)·scale + add.
STITCHLAB_ROW_KERNEL void GroupNormMishRow(const float* x, const float* mean_at,
                                           const float* rstd_at, const float* gain,
                                           const float* beta, const float* scale, const float* add,
                                           float* out, int64_t c) {
#pragma omp simd
  for (int64_t i = 0; i < c; ++i) {
    const float z = (x[i] - mean_at[i]) * rstd_at[i] * gain[i] + beta[i];
    out[i] = z * Mish(z).ratio * scale[i] + add[i];
  }
}

// The backward's first pass along a row: grad_xhat (into grad_x), and the per-channel sums of
// grad_z·xhat, grad_z (the parameters' gradients), grad_out (the addend's), grad_out·Mish (the
// scale's), grad_xhat and grad_xhat·xhat (the groups' means that the second pass subtracts).
struct ChannelSums {
  float *gain, *beta, *addend, *scale, *grad_xhat, *grad_xhat_xhat;
};
STITCHLAB_ROW_KERNEL void GroupNormMishBackwardRow(const float* grad_out, const float* x,
                                                   const float* mean_at, const float* rstd_at,
                                                   const float* gain, const float* beta,
                                                   const float* scale, float* grad_x,
                                                   ChannelSums sums, int64_t c) {
#pragma omp simd
  for (int64_t i = 0; i < c; ++i) {
    const float xhat = (x[i] - mean_at[i]) * rstd_at[i];
    const float z = xhat * gain[i] + beta[i];
    const MishTerms mish = Mish(z);
    const float gz = grad_out[i] * scale[i] * mish.slope;
    const float grad_xhat = gz * gain[i];
    grad_x[i] = grad_xhat;
    sums.gain[i] += gz * xhat;
    sums.beta[i] += gz;
    sums.addend[i] += grad_out[i];
    sums.scale[i] += grad_out[i] * z * mish.ratio;
    sums.grad_xhat[i] += grad_xhat;
    sums.grad_xhat_xhat[i] += grad_xhat * xhat;
  }
}

// Second pass: grad_x = rstd·(grad_xhat − m1 − xhat·m2), with the groups' means m1 and m2.
STITCHLAB_ROW_KERNEL void GroupNormFinishRow(const float* x, const float* mean_at,
                                             const float* rstd_at, const float* m1_at,
                                             const float* m2_at, float* grad_x, int64_t c) {
#pragma omp simd
  for (int64_t i = 0; i < c; ++i) {
    const float xhat = (x[i] - mean_at[i]) * rstd_at[i];
    grad_x[i] = rstd_at[i] * (grad_x[i] - m1_at[i] - xhat * m2_at[i]);
  }
}

// For each group, the mean of `per_channel` over its channels divided by `count`, written
// back to each of the group's channels of `at`.
void GroupMeans(const float* per_channel, int64_t channels, int64_t groups, float count,
                float* at) {
  const int64_t per_group = channels / groups;
  for (int64_t g = 0; g < groups; ++g) {
    float sum = 0;
    for (int64_t c = g * per_group; c < (g + 1) * per_group; ++c) sum += per_channel[c];
    for (int64_t c = g * per_group; c < (g + 1) * per_group; ++c) at[c] = sum / count;
  }
}

// One sequence's group statistics as per-channel vectors, into buffers of `channels` floats
// that a parallel task reuses for all its sequences (acc: scratch).
struct SequenceStats {
  explicit SequenceStats(int64_t channels) : mean_at(channels), rstd_at(channels), acc(channels) {}
  std::vector<float> mean_at, rstd_at, acc;

  void Compute(const float* seq, int64_t length, int64_t groups, float eps) {
    const int64_t channels = static_cast<int64_t>(acc.size());
    const float count = static_cast<float>(length * (channels / groups));
    std::fill(acc.begin(), acc.end(), 0.0f);
    for (int64_t h = 0; h < length; ++h) AccumulateRow(seq + h * channels, acc.data(), channels);
    GroupMeans(acc.data(), channels, groups, count, mean_at.data());
    std::fill(acc.begin(), acc.end(), 0.0f);
    for (int64_t h = 0; h < length; ++h) {
      AccumulateSquaredDeviationRow(seq + h * channels, mean_at.data(), acc.data(), channels);
    }
    GroupMeans(acc.data(), channels, groups, count, rstd_at.data());  // the variances, then
    for (float& v : rstd_at) v = 1.0f / std::sqrt(v + eps);
  }
};

}  // namespace

void GroupNormMishForward(const float* x, int64_t batch, int64_t length, int64_t channels,
                          int64_t groups, const float* gain, const float* beta, float eps,
                          const float* scale, const float* addend, float* out, float* mean,
                          float* rstd) {
  STITCHLAB_PROFILE_SCOPE("fast::group_norm_mish_forward");
  const int64_t per_group = channels / groups, n = length * channels;
  const std::vector<float> no_addend(channels, 0.0f), no_scale(channels, 1.0f);
  at::parallel_for(0, batch, 1, [&](int64_t begin, int64_t end) {
    SequenceStats s(channels);
    for (int64_t b = begin; b < end; ++b) {
      s.Compute(x + b * n, length, groups, eps);
      const float* add = addend != nullptr ? addend + b * channels : no_addend.data();
      const float* times = scale != nullptr ? scale + b * channels : no_scale.data();
      for (int64_t h = 0; h < length; ++h) {
        const int64_t row = b * n + h * channels;
        GroupNormMishRow(x + row, s.mean_at.data(), s.rstd_at.data(), gain, beta, times, add,
                         out + row, channels);
      }
      for (int64_t g = 0; g < groups; ++g) {
        mean[b * groups + g] = s.mean_at[g * per_group];
        rstd[b * groups + g] = s.rstd_at[g * per_group];
      }
    }
  });
}

void GroupNormMishBackward(const float* grad_out, const float* x, int64_t batch, int64_t length,
                           int64_t channels, int64_t groups, const float* mean, const float* rstd,
                           const float* gain, const float* beta, const float* scale, float* grad_x,
                           float* grad_gain, float* grad_beta, float* grad_scale,
                           float* grad_addend) {
  STITCHLAB_PROFILE_SCOPE("fast::group_norm_mish_backward");
  const int64_t per_group = channels / groups, n = length * channels;
  const float count = static_cast<float>(length * per_group);
  // Each sequence's parameter-gradient sums, added in sequence order afterwards: the result
  // does not depend on how the sequences were split over threads.
  std::vector<float> partial(static_cast<size_t>(batch) * 2 * channels, 0.0f);
  const std::vector<float> no_scale(channels, 1.0f);
  at::parallel_for(0, batch, 1, [&](int64_t begin, int64_t end) {
    std::vector<float> mean_at(channels), rstd_at(channels), addend_sum(channels),
        scale_sum(channels), grad_xhat(channels), grad_xhat_xhat(channels), m1_at(channels),
        m2_at(channels);
    for (int64_t b = begin; b < end; ++b) {
      for (int64_t c = 0; c < channels; ++c) {
        mean_at[c] = mean[b * groups + c / per_group];
        rstd_at[c] = rstd[b * groups + c / per_group];
      }
      std::fill(addend_sum.begin(), addend_sum.end(), 0.0f);
      std::fill(scale_sum.begin(), scale_sum.end(), 0.0f);
      std::fill(grad_xhat.begin(), grad_xhat.end(), 0.0f);
      std::fill(grad_xhat_xhat.begin(), grad_xhat_xhat.end(), 0.0f);
      const ChannelSums sums{partial.data() + b * 2 * channels,
                             partial.data() + b * 2 * channels + channels,
                             addend_sum.data(),
                             scale_sum.data(),
                             grad_xhat.data(),
                             grad_xhat_xhat.data()};
      const float* times = scale != nullptr ? scale + b * channels : no_scale.data();
      for (int64_t h = 0; h < length; ++h) {
        const int64_t row = b * n + h * channels;
        GroupNormMishBackwardRow(grad_out + row, x + row, mean_at.data(), rstd_at.data(), gain,
                                 beta, times, grad_x + row, sums, channels);
      }
      GroupMeans(grad_xhat.data(), channels, groups, count, m1_at.data());
      GroupMeans(grad_xhat_xhat.data(), channels, groups, count, m2_at.data());
      for (int64_t h = 0; h < length; ++h) {
        const int64_t row = b * n + h * channels;
        GroupNormFinishRow(x + row, mean_at.data(), rstd_at.data(), m1_at.data(), m2_at.data(),
                           grad_x + row, channels);
      }
      if (grad_addend != nullptr) {
        std::copy(addend_sum.begin(), addend_sum.end(), grad_addend + b * channels);
      }
      if (grad_scale != nullptr) {
        std::copy(scale_sum.begin(), scale_sum.end(), grad_scale + b * channels);
      }
    }
  });
  std::fill_n(grad_gain, channels, 0.0f);
  std::fill_n(grad_beta, channels, 0.0f);
  for (int64_t b = 0; b < batch; ++b) {
    for (int64_t c = 0; c < channels; ++c) {
      grad_gain[c] += partial[b * 2 * channels + c];
      grad_beta[c] += partial[b * 2 * channels + channels + c];
    }
  }
}

}  // namespace stitchlab::planner::fast
