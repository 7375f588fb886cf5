#include "worker/planner/fast/fused_ops.h"

#include <ATen/Parallel.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "worker/planner/fast/profile_scope.h"
#include "worker/planner/fast/simd_math.h"

namespace stitchlab::planner::fast {
namespace {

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

// The row kernels' bodies for a channel count fixed at compile time (kC > 0: the loops unroll
// into whole vectors, with no remainder) or given at run time (kC = 0).
template <int64_t kC, bool kSlope>
STITCHLAB_INLINE void NormMishRowOf(const float* y, const float* gain, const float* beta, float eps,
                                    const float* add, float* out, float* mean_out, float* rstd_out,
                                    float* slope, int64_t runtime_c) {
  const int64_t c = kC > 0 ? kC : runtime_c;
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
    const MishTerms mish = Mish(z);
    out[i] = z * mish.ratio;
    if constexpr (kSlope) slope[i] = mish.slope;
  }
  // A separate loop: a load under a condition inside the loop above would keep it scalar.
  if (add != nullptr) {
#pragma omp simd
    for (int64_t i = 0; i < c; ++i) out[i] += add[i];
  }
  *mean_out = mean;
  *rstd_out = rstd;
}

template <int64_t kC>
STITCHLAB_INLINE void NormMishBackwardRowOf(const float* grad_out, const float* slope,
                                            const float* y, float mean, float rstd,
                                            const float* gain, float* grad_y, float* grad_gain,
                                            float* grad_beta, int64_t runtime_c) {
  const int64_t c = kC > 0 ? kC : runtime_c;
  float sum_gx = 0, sum_gx_xhat = 0;
#pragma omp simd reduction(+ : sum_gx, sum_gx_xhat)
  for (int64_t i = 0; i < c; ++i) {
    const float xhat = (y[i] - mean) * rstd;
    const float grad_z = grad_out[i] * slope[i];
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

// The channel counts of the Eq-Nets the study trains (64: the demo's and the Fourier ones;
// 128: the grounding network; 256: the reference size) get unrolled rows; others run the
// general loop. Measured alone at 64 channels, the unrolled forward row takes about 10 % less.
#define STITCHLAB_BY_CHANNELS(c, BODY) \
  switch (c) {                         \
    case 64: {                         \
      constexpr int64_t kC = 64;       \
      BODY;                            \
      break;                           \
    }                                  \
    case 128: {                        \
      constexpr int64_t kC = 128;      \
      BODY;                            \
      break;                           \
    }                                  \
    case 256: {                        \
      constexpr int64_t kC = 256;      \
      BODY;                            \
      break;                           \
    }                                  \
    default: {                         \
      constexpr int64_t kC = 0;        \
      BODY;                            \
      break;                           \
    }                                  \
  }

// out = Mish((y − mean)·rstd·gain + beta) + add (add may be null); slope = Mish'(z) when not null.
STITCHLAB_ROW_KERNEL void NormMishRow(const float* y, const float* gain, const float* beta,
                                      float eps, const float* add, float* out, float* mean_out,
                                      float* rstd_out, float* slope, int64_t c) {
  if (slope != nullptr) {
    STITCHLAB_BY_CHANNELS(
        c, (NormMishRowOf<kC, true>(y, gain, beta, eps, add, out, mean_out, rstd_out, slope, c)));
  } else {
    STITCHLAB_BY_CHANNELS(c, (NormMishRowOf<kC, false>(y, gain, beta, eps, add, out, mean_out,
                                                       rstd_out, nullptr, c)));
  }
}

// grad_y = LayerNorm backward of grad_z = grad_out·slope (Mish'(z), kept by the forward);
// accumulates the gain and beta gradients into grad_gain, grad_beta.
STITCHLAB_ROW_KERNEL void NormMishBackwardRow(const float* grad_out, const float* slope,
                                              const float* y, float mean, float rstd,
                                              const float* gain, float* grad_y, float* grad_gain,
                                              float* grad_beta, int64_t c) {
  STITCHLAB_BY_CHANNELS(c, (NormMishBackwardRowOf<kC>(grad_out, slope, y, mean, rstd, gain, grad_y,
                                                      grad_gain, grad_beta, c)));
}

#undef STITCHLAB_BY_CHANNELS

STITCHLAB_ROW_KERNEL void AccumulateRow(const float* a, float* out, int64_t n) {
#pragma omp simd
  for (int64_t i = 0; i < n; ++i) out[i] += a[i];
}

STITCHLAB_ROW_KERNEL void AddRow(const float* a, const float* b, float* out, int64_t n) {
  if (b == nullptr) {
    std::memcpy(out, a, n * sizeof(float));
    return;
  }
#pragma omp simd
  for (int64_t i = 0; i < n; ++i) out[i] = a[i] + b[i];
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
                       const Addend& addend, float* mean, float* rstd, float* slope, T* out,
                       const Rows& out_rows, Padding mode) {
  STITCHLAB_PROFILE_SCOPE("fast::norm_mish_forward");
  const int64_t c = out_rows.channels, l = out_rows.length;
  at::parallel_for(0, out_rows.batch, 1, [&](int64_t begin, int64_t end) {
    std::vector<float> row(c);
    for (int64_t b = begin; b < end; ++b) {
      for (int64_t h = 0; h < l; ++h) {
        const int64_t r = b * l + h;
        NormMishRow(y + r * c, gain, beta, eps, AddendRow(addend, b, h), row.data(), mean + r,
                    rstd + r, slope ? slope + r * c : nullptr, c);
        StoreRow(row.data(), out + out_rows.interior(b, h), c);
      }
    }
  });
  FillEdgesOf(out, out_rows, mode);
}

template <typename T>
void NormMishBackwardTo(const float* grad_out, const Rows& grad_rows, const float* y,
                        const float* mean, const float* rstd, const float* slope, const float* gain,
                        T* grad_y, float* grad_gain, float* grad_beta, float* grad_row_sum) {
  STITCHLAB_PROFILE_SCOPE("fast::norm_mish_backward");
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
        NormMishBackwardRow(g, slope + r * c, y + r * c, mean[r], rstd[r], gain, row.data(),
                            gain_sum, beta_sum, c);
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
  STITCHLAB_PROFILE_SCOPE("fast::add_forward");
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
  STITCHLAB_PROFILE_SCOPE("fast::compact_interior");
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

constexpr float kGeluScale = 0.7978845608028654f;  // √(2/π)
constexpr float kGeluCubic = 0.044715f;

// tanh(√(2/π)·(x + 0.044715·x³)) as 1 − 2 / (1 + e^{2u}): one exp, exact at both saturations.
STITCHLAB_INLINE float GeluTanhTerm(float x) {
  const float u = kGeluScale * (x + kGeluCubic * x * x * x);
  return 1.0f - 2.0f / (1.0f + Exp(2.0f * u));
}

STITCHLAB_ROW_KERNEL void GeluTanhForwardRow(const float* x, float* out, int64_t n) {
#pragma omp simd
  for (int64_t i = 0; i < n; ++i) out[i] = 0.5f * x[i] * (1.0f + GeluTanhTerm(x[i]));
}

STITCHLAB_ROW_KERNEL void GeluTanhBackwardRow(const float* grad, const float* x, float* grad_x,
                                              int64_t n) {
#pragma omp simd
  for (int64_t i = 0; i < n; ++i) {
    const float v = x[i], th = GeluTanhTerm(v);
    const float du = kGeluScale * (1.0f + 3.0f * kGeluCubic * v * v);
    grad_x[i] = grad[i] * (0.5f * (1.0f + th) + 0.5f * v * (1.0f - th * th) * du);
  }
}

constexpr int64_t kElementGrain = 1 << 14;  // elements per parallel task

STITCHLAB_ROW_KERNEL void SoftmaxRow(float* s, int64_t n) {
  float top = s[0];
#pragma omp simd reduction(max : top)
  for (int64_t i = 0; i < n; ++i) top = Max(top, s[i]);
  float sum = 0;
#pragma omp simd reduction(+ : sum)
  for (int64_t i = 0; i < n; ++i) {
    s[i] = Exp(s[i] - top);
    sum += s[i];
  }
  const float inv = 1.0f / sum;
#pragma omp simd
  for (int64_t i = 0; i < n; ++i) s[i] *= inv;
}

STITCHLAB_ROW_KERNEL void SoftmaxBackwardRow(const float* p, float* dp, int64_t n) {
  float dot = 0;
#pragma omp simd reduction(+ : dot)
  for (int64_t i = 0; i < n; ++i) dot += dp[i] * p[i];
#pragma omp simd
  for (int64_t i = 0; i < n; ++i) dp[i] = p[i] * (dp[i] - dot);
}

}  // namespace

void GeluTanhForward(const float* x, float* out, int64_t n) {
  at::parallel_for(0, n, kElementGrain, [&](int64_t begin, int64_t end) {
    GeluTanhForwardRow(x + begin, out + begin, end - begin);
  });
}

void GeluTanhBackward(const float* grad, const float* x, float* grad_x, int64_t n) {
  at::parallel_for(0, n, kElementGrain, [&](int64_t begin, int64_t end) {
    GeluTanhBackwardRow(grad + begin, x + begin, grad_x + begin, end - begin);
  });
}

void SoftmaxRows(float* s, int64_t rows, int64_t cols) {
  for (int64_t r = 0; r < rows; ++r) SoftmaxRow(s + r * cols, cols);
}

void SoftmaxBackwardRows(const float* p, float* dp, int64_t rows, int64_t cols) {
  for (int64_t r = 0; r < rows; ++r) SoftmaxBackwardRow(p + r * cols, dp + r * cols, cols);
}

void FillEdges(float* buffer, const Rows& rows, Padding mode) { FillEdgesOf(buffer, rows, mode); }
void FillEdges(Bf16* buffer, const Rows& rows, Padding mode) { FillEdgesOf(buffer, rows, mode); }

void FoldEdges(float* gradient, const Rows& rows, Padding mode) {
  STITCHLAB_PROFILE_SCOPE("fast::fold_edges");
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
  STITCHLAB_PROFILE_SCOPE("fast::to_bf16");
  const int64_t n = rows.sequence_stride();
  at::parallel_for(0, rows.batch, 1, [&](int64_t begin, int64_t end) {
    for (int64_t b = begin; b < end; ++b) StoreRow(src + b * n, dst + b * n, n);
  });
}

void NormMishForward(const float* y, const float* gain, const float* beta, float eps,
                     const Addend& addend, float* mean, float* rstd, float* slope, float* out,
                     const Rows& out_rows, Padding mode) {
  NormMishForwardTo(y, gain, beta, eps, addend, mean, rstd, slope, out, out_rows, mode);
}
void NormMishForward(const float* y, const float* gain, const float* beta, float eps,
                     const Addend& addend, float* mean, float* rstd, float* slope, Bf16* out,
                     const Rows& out_rows, Padding mode) {
  NormMishForwardTo(y, gain, beta, eps, addend, mean, rstd, slope, out, out_rows, mode);
}

void NormMishBackward(const float* grad_out, const Rows& grad_rows, const float* y,
                      const float* mean, const float* rstd, const float* slope, const float* gain,
                      float* grad_y, float* grad_gain, float* grad_beta, float* grad_row_sum) {
  NormMishBackwardTo(grad_out, grad_rows, y, mean, rstd, slope, gain, grad_y, grad_gain, grad_beta,
                     grad_row_sum);
}
void NormMishBackward(const float* grad_out, const Rows& grad_rows, const float* y,
                      const float* mean, const float* rstd, const float* slope, const float* gain,
                      Bf16* grad_y, float* grad_gain, float* grad_beta, float* grad_row_sum) {
  NormMishBackwardTo(grad_out, grad_rows, y, mean, rstd, slope, gain, grad_y, grad_gain, grad_beta,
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
  STITCHLAB_PROFILE_SCOPE("fast::add_interior");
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

}  // namespace stitchlab::planner::fast
