#include "worker/planner/fast/fused_ops.h"

#include <ATen/Parallel.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

// Each row function is compiled three times (AVX-512, AVX2 + FMA, baseline x86-64) and the
// loader picks the clone for the running CPU. The loops are written so that GCC vectorises
// them: no calls into libm, exp by a polynomial, reductions declared to `omp simd`.
#define STITCHLAB_ROW_KERNEL \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#define STITCHLAB_INLINE inline __attribute__((always_inline))

namespace stitchlab::planner::fast {
namespace {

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

STITCHLAB_INLINE Bf16 ToBf16Bits(float x) {
  const uint32_t bits = __builtin_bit_cast(uint32_t, x);
  return static_cast<Bf16>((bits + 0x7fffu + ((bits >> 16) & 1u)) >> 16);
}

STITCHLAB_ROW_KERNEL void StoreRow(const float* src, float* dst, int64_t n) {
  std::memcpy(dst, src, n * sizeof(float));
}
STITCHLAB_ROW_KERNEL void StoreRow(const float* src, Bf16* dst, int64_t n) {
#pragma omp simd
  for (int64_t i = 0; i < n; ++i) dst[i] = ToBf16Bits(src[i]);
}

// out = Mish((y − mean)·rstd·gain + beta) + add (add may be null).
STITCHLAB_ROW_KERNEL void NormMishRow(const float* y, const float* gain, const float* beta,
                                      float eps, const float* add, float* out, float* mean_out,
                                      float* rstd_out, int64_t c) {
  float sum = 0;
#pragma omp simd reduction(+ : sum)
  for (int64_t i = 0; i < c; ++i) sum += y[i];
  const float mean = sum / static_cast<float>(c);
  float squares = 0;
#pragma omp simd reduction(+ : squares)
  for (int64_t i = 0; i < c; ++i) squares += (y[i] - mean) * (y[i] - mean);
  const float rstd = 1.0f / std::sqrt(squares / static_cast<float>(c) + eps);
#pragma omp simd
  for (int64_t i = 0; i < c; ++i) {
    const float z = (y[i] - mean) * rstd * gain[i] + beta[i];
    out[i] = z * Mish(z).ratio;
  }
  // A separate loop: a load under a condition inside the loop above would keep it scalar.
  if (add != nullptr) {
#pragma omp simd
    for (int64_t i = 0; i < c; ++i) out[i] += add[i];
  }
  *mean_out = mean;
  *rstd_out = rstd;
}

// grad_y = LayerNorm backward of grad_z = grad_out·Mish'(z); accumulates the gain and beta
// gradients into grad_gain, grad_beta.
STITCHLAB_ROW_KERNEL void NormMishBackwardRow(const float* grad_out, const float* y, float mean,
                                              float rstd, const float* gain, const float* beta,
                                              float* grad_y, float* grad_gain, float* grad_beta,
                                              int64_t c) {
  float sum_gx = 0, sum_gx_xhat = 0;
#pragma omp simd reduction(+ : sum_gx, sum_gx_xhat)
  for (int64_t i = 0; i < c; ++i) {
    const float xhat = (y[i] - mean) * rstd;
    const float z = xhat * gain[i] + beta[i];
    const float grad_z = grad_out[i] * Mish(z).slope;
    grad_gain[i] += grad_z * xhat;
    grad_beta[i] += grad_z;
    const float grad_xhat = grad_z * gain[i];
    grad_y[i] = grad_xhat;
    sum_gx += grad_xhat;
    sum_gx_xhat += grad_xhat * xhat;
  }
  const float mean_gx = sum_gx / static_cast<float>(c);
  const float mean_gx_xhat = sum_gx_xhat / static_cast<float>(c);
#pragma omp simd
  for (int64_t i = 0; i < c; ++i) {
    const float xhat = (y[i] - mean) * rstd;
    grad_y[i] = rstd * (grad_y[i] - mean_gx - xhat * mean_gx_xhat);
  }
}

STITCHLAB_ROW_KERNEL void AddRow(const float* a, const float* b, float* out, int64_t n) {
  if (b == nullptr) {
    std::memcpy(out, a, n * sizeof(float));
    return;
  }
#pragma omp simd
  for (int64_t i = 0; i < n; ++i) out[i] = a[i] + b[i];
}

STITCHLAB_ROW_KERNEL void AccumulateRow(const float* a, float* out, int64_t n) {
#pragma omp simd
  for (int64_t i = 0; i < n; ++i) out[i] += a[i];
}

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

const float* AddendRow(const Addend& addend, int64_t b, int64_t h) {
  return addend.data ? addend.data + b * addend.batch_stride + h * addend.time_stride : nullptr;
}

template <typename T>
void FillEdgesOf(T* buffer, const Rows& rows, Padding mode) {
  if (rows.pad == 0) return;
  const int64_t c = rows.channels, p = rows.pad, l = rows.length;
  at::parallel_for(0, rows.batch, 1, [&](int64_t begin, int64_t end) {
    for (int64_t b = begin; b < end; ++b) {
      T* seq = buffer + b * rows.sequence_stride();
      for (int64_t i = 0; i < p; ++i) {
        T* head = seq + i * c;            // row −p + i of the sequence
        T* tail = seq + (p + l + i) * c;  // row l + i
        switch (mode) {
          case Padding::kReplicate:
            std::memcpy(head, seq + p * c, c * sizeof(T));
            std::memcpy(tail, seq + (p + l - 1) * c, c * sizeof(T));
            break;
          case Padding::kCircular:
            std::memcpy(head, seq + (l + i) * c, c * sizeof(T));
            std::memcpy(tail, seq + (p + i) * c, c * sizeof(T));
            break;
          case Padding::kZeros:
            std::memset(head, 0, c * sizeof(T));
            std::memset(tail, 0, c * sizeof(T));
            break;
        }
      }
    }
  });
}

template <typename T>
void NormMishForwardTo(const float* y, const float* gain, const float* beta, float eps,
                       const Addend& addend, float* mean, float* rstd, T* out, const Rows& out_rows,
                       Padding mode) {
  const int64_t c = out_rows.channels, l = out_rows.length;
  at::parallel_for(0, out_rows.batch, 1, [&](int64_t begin, int64_t end) {
    std::vector<float> row(c);
    for (int64_t b = begin; b < end; ++b) {
      for (int64_t h = 0; h < l; ++h) {
        const int64_t r = b * l + h;
        NormMishRow(y + r * c, gain, beta, eps, AddendRow(addend, b, h), row.data(), mean + r,
                    rstd + r, c);
        StoreRow(row.data(), out + out_rows.interior(b, h), c);
      }
    }
  });
  FillEdgesOf(out, out_rows, mode);
}

template <typename T>
void NormMishBackwardTo(const float* grad_out, const Rows& grad_rows, const float* y,
                        const float* mean, const float* rstd, const float* gain, const float* beta,
                        T* grad_y, float* grad_gain, float* grad_beta, float* grad_row_sum) {
  const int64_t c = grad_rows.channels, l = grad_rows.length;
  // Per-thread partial sums of the gain and beta gradients, added in thread order: the result
  // is the same for a given thread count.
  const int threads = at::get_num_threads();
  std::vector<float> partial(static_cast<size_t>(threads) * 2 * c, 0.0f);
  at::parallel_for(0, grad_rows.batch, 1, [&](int64_t begin, int64_t end) {
    float* gain_sum = partial.data() + at::get_thread_num() * 2 * c;
    float* beta_sum = gain_sum + c;
    std::vector<float> row(c);
    for (int64_t b = begin; b < end; ++b) {
      float* row_sum = grad_row_sum ? grad_row_sum + b * c : nullptr;
      if (row_sum) std::memset(row_sum, 0, c * sizeof(float));
      for (int64_t h = 0; h < l; ++h) {
        const int64_t r = b * l + h;
        const float* g = grad_out + grad_rows.interior(b, h);
        NormMishBackwardRow(g, y + r * c, mean[r], rstd[r], gain, beta, row.data(), gain_sum,
                            beta_sum, c);
        StoreRow(row.data(), grad_y + r * c, c);
        if (row_sum) AccumulateRow(g, row_sum, c);
      }
    }
  });
  std::memset(grad_gain, 0, c * sizeof(float));
  std::memset(grad_beta, 0, c * sizeof(float));
  for (int t = 0; t < threads; ++t) {
    AccumulateRow(partial.data() + t * 2 * c, grad_gain, c);
    AccumulateRow(partial.data() + t * 2 * c + c, grad_beta, c);
  }
}

template <typename T>
void AddForwardTo(const float* y, const Addend& addend, T* out, const Rows& out_rows,
                  Padding mode) {
  const int64_t c = out_rows.channels, l = out_rows.length;
  at::parallel_for(0, out_rows.batch, 1, [&](int64_t begin, int64_t end) {
    std::vector<float> row(c);
    for (int64_t b = begin; b < end; ++b) {
      for (int64_t h = 0; h < l; ++h) {
        AddRow(y + (b * l + h) * c, AddendRow(addend, b, h), row.data(), c);
        StoreRow(row.data(), out + out_rows.interior(b, h), c);
      }
    }
  });
  FillEdgesOf(out, out_rows, mode);
}

template <typename T>
void CompactInteriorTo(const float* src, const Rows& src_rows, T* dst, float* row_sum) {
  const int64_t c = src_rows.channels, l = src_rows.length;
  at::parallel_for(0, src_rows.batch, 1, [&](int64_t begin, int64_t end) {
    for (int64_t b = begin; b < end; ++b) {
      float* sum = row_sum ? row_sum + b * c : nullptr;
      if (sum) std::memset(sum, 0, c * sizeof(float));
      for (int64_t h = 0; h < l; ++h) {
        const float* row = src + src_rows.interior(b, h);
        StoreRow(row, dst + (b * l + h) * c, c);
        if (sum) AccumulateRow(row, sum, c);
      }
    }
  });
}

template <typename T>
void ScaleBiasBackwardTo(const float* grad, const float* y, float scale, T* grad_y, int64_t n,
                         double* grad_scale, double* grad_bias) {
  std::vector<float> row(n);
  double sum_gy = 0, sum_g = 0;
  for (int64_t i = 0; i < n; ++i) {
    row[i] = grad[i] * scale;
    sum_gy += static_cast<double>(grad[i]) * y[i];
    sum_g += grad[i];
  }
  StoreRow(row.data(), grad_y, n);
  *grad_scale = sum_gy;
  *grad_bias = sum_g;
}

}  // namespace

void FillEdges(float* buffer, const Rows& rows, Padding mode) { FillEdgesOf(buffer, rows, mode); }
void FillEdges(Bf16* buffer, const Rows& rows, Padding mode) { FillEdgesOf(buffer, rows, mode); }

void FoldEdges(float* gradient, const Rows& rows, Padding mode) {
  if (rows.pad == 0 || mode == Padding::kZeros) return;
  const int64_t c = rows.channels, p = rows.pad, l = rows.length;
  at::parallel_for(0, rows.batch, 1, [&](int64_t begin, int64_t end) {
    for (int64_t b = begin; b < end; ++b) {
      float* seq = gradient + b * rows.sequence_stride();
      for (int64_t i = 0; i < p; ++i) {
        const float* head = seq + i * c;
        const float* tail = seq + (p + l + i) * c;
        if (mode == Padding::kReplicate) {
          AccumulateRow(head, seq + p * c, c);
          AccumulateRow(tail, seq + (p + l - 1) * c, c);
        } else {
          AccumulateRow(head, seq + (l + i) * c, c);
          AccumulateRow(tail, seq + (p + i) * c, c);
        }
      }
    }
  });
}

void ToBf16(const float* src, Bf16* dst, const Rows& rows) {
  const int64_t n = rows.sequence_stride();
  at::parallel_for(0, rows.batch, 1, [&](int64_t begin, int64_t end) {
    for (int64_t b = begin; b < end; ++b) StoreRow(src + b * n, dst + b * n, n);
  });
}

void NormMishForward(const float* y, const float* gain, const float* beta, float eps,
                     const Addend& addend, float* mean, float* rstd, float* out,
                     const Rows& out_rows, Padding mode) {
  NormMishForwardTo(y, gain, beta, eps, addend, mean, rstd, out, out_rows, mode);
}
void NormMishForward(const float* y, const float* gain, const float* beta, float eps,
                     const Addend& addend, float* mean, float* rstd, Bf16* out,
                     const Rows& out_rows, Padding mode) {
  NormMishForwardTo(y, gain, beta, eps, addend, mean, rstd, out, out_rows, mode);
}

void NormMishBackward(const float* grad_out, const Rows& grad_rows, const float* y,
                      const float* mean, const float* rstd, const float* gain, const float* beta,
                      float* grad_y, float* grad_gain, float* grad_beta, float* grad_row_sum) {
  NormMishBackwardTo(grad_out, grad_rows, y, mean, rstd, gain, beta, grad_y, grad_gain, grad_beta,
                     grad_row_sum);
}
void NormMishBackward(const float* grad_out, const Rows& grad_rows, const float* y,
                      const float* mean, const float* rstd, const float* gain, const float* beta,
                      Bf16* grad_y, float* grad_gain, float* grad_beta, float* grad_row_sum) {
  NormMishBackwardTo(grad_out, grad_rows, y, mean, rstd, gain, beta, grad_y, grad_gain, grad_beta,
                     grad_row_sum);
}

void AddForward(const float* y, const Addend& addend, float* out, const Rows& out_rows,
                Padding mode) {
  AddForwardTo(y, addend, out, out_rows, mode);
}
void AddForward(const float* y, const Addend& addend, Bf16* out, const Rows& out_rows,
                Padding mode) {
  AddForwardTo(y, addend, out, out_rows, mode);
}

void CompactInterior(const float* src, const Rows& src_rows, float* dst, float* row_sum) {
  CompactInteriorTo(src, src_rows, dst, row_sum);
}
void CompactInterior(const float* src, const Rows& src_rows, Bf16* dst, float* row_sum) {
  CompactInteriorTo(src, src_rows, dst, row_sum);
}

void AddInterior(const float* src, const Rows& src_rows, float* dst, const Rows& dst_rows) {
  const int64_t c = src_rows.channels;
  at::parallel_for(0, src_rows.batch, 1, [&](int64_t begin, int64_t end) {
    for (int64_t b = begin; b < end; ++b) {
      for (int64_t h = 0; h < src_rows.length; ++h) {
        AccumulateRow(src + src_rows.interior(b, h), dst + dst_rows.interior(b, h), c);
      }
    }
  });
}

void ScaleBiasForward(const float* y, float scale, float bias, float* out, int64_t n) {
  for (int64_t i = 0; i < n; ++i) out[i] = y[i] * scale + bias;
}

void ScaleBiasBackward(const float* grad, const float* y, float scale, float* grad_y, int64_t n,
                       double* grad_scale, double* grad_bias) {
  ScaleBiasBackwardTo(grad, y, scale, grad_y, n, grad_scale, grad_bias);
}
void ScaleBiasBackward(const float* grad, const float* y, float scale, Bf16* grad_y, int64_t n,
                       double* grad_scale, double* grad_bias) {
  ScaleBiasBackwardTo(grad, y, scale, grad_y, n, grad_scale, grad_bias);
}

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
    AccumulateRow(partial.data() + t * 2 * channels, grad_gain, channels);
    AccumulateRow(partial.data() + t * 2 * channels + channels, grad_beta, channels);
  }
}

}  // namespace stitchlab::planner::fast
