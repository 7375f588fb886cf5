#pragma once

#include <cstdint>

#include "worker/planner/models/layers.h"

// The element-wise passes of the fast Eq-Net block, one pass over memory each, on time-major
// buffers: a "padded" buffer holds `batch` sequences of length + 2·pad rows of `channels`
// floats (or bfloat16 bits), its interior at rows [pad, pad + length) of each sequence. All run
// in parallel over sequences on torch's intra-op threads, with AVX-512 or AVX2 code chosen at run
// time. They compute what the reference layers compute (ChannelLayerNorm, Mish, the edge modes
// of SamePaddedConv1d) up to float rounding.
namespace stitchlab::planner::fast {

using Bf16 = uint16_t;  // bfloat16 bits, as oneDNN reads them (round to nearest even).

// A padded buffer's geometry.
struct Rows {
  int64_t batch = 0, length = 0, pad = 0, channels = 0;
  int64_t sequence_stride() const { return (length + 2 * pad) * channels; }
  int64_t interior(int64_t b, int64_t h) const {
    return b * sequence_stride() + (pad + h) * channels;
  }
};

// A tensor added to every row: element (b, h, c) at data[b·batch_stride + h·time_stride + c].
// A time embedding [B, C] has time_stride 0, a positional encoding [L, C] batch_stride 0.
struct Addend {
  const float* data = nullptr;
  int64_t batch_stride = 0, time_stride = 0;
};

// Writes each sequence's edge rows from its interior, as `mode` extends a sequence.
void FillEdges(float* buffer, const Rows& rows, Padding mode);
void FillEdges(Bf16* buffer, const Rows& rows, Padding mode);
// The adjoint of FillEdges on a gradient: adds each edge row into the interior row it copies
// (replicate: the end rows; circular: the rows at the other end); zero edges add nothing.
void FoldEdges(float* gradient, const Rows& rows, Padding mode);

// dst (same geometry) = src in bfloat16, edges included.
void ToBf16(const float* src, Bf16* dst, const Rows& rows);

// For each row of y [B, L, C] (contiguous): mean and 1/sqrt(var + eps) over channels, then
// out = Mish((y − mean)·rstd·gain + beta) + addend, written into the interior of `out` (geometry
// `out_rows`, same B, L, C) with the edges filled by `mode`. mean and rstd are [B·L]; slope, when
// not null, gets Mish'(z) [B, L, C], which the backward reads instead of computing Mish again.
void NormMishForward(const float* y, const float* gain, const float* beta, float eps,
                     const Addend& addend, float* mean, float* rstd, float* slope, float* out,
                     const Rows& out_rows, Padding mode);
void NormMishForward(const float* y, const float* gain, const float* beta, float eps,
                     const Addend& addend, float* mean, float* rstd, float* slope, Bf16* out,
                     const Rows& out_rows, Padding mode);

// The backward of NormMishForward given the gradient of its output in the interior of
// `grad_out` (geometry `grad_rows`, edges already folded) and the forward's mean, rstd and
// slope: grad_y [B, L, C] contiguous (overwritten), grad_gain and grad_beta [C] (overwritten),
// and when grad_row_sum is not null, the gradient of a time-embedding addend, Σ_h grad_out
// [B, C] (overwritten).
void NormMishBackward(const float* grad_out, const Rows& grad_rows, const float* y,
                      const float* mean, const float* rstd, const float* slope, const float* gain,
                      float* grad_y, float* grad_gain, float* grad_beta, float* grad_row_sum);
void NormMishBackward(const float* grad_out, const Rows& grad_rows, const float* y,
                      const float* mean, const float* rstd, const float* slope, const float* gain,
                      Bf16* grad_y, float* grad_gain, float* grad_beta, float* grad_row_sum);

// out interior = y [B, L, C] + addend, edges filled by `mode` (the final block's first half).
void AddForward(const float* y, const Addend& addend, float* out, const Rows& out_rows,
                Padding mode);
void AddForward(const float* y, const Addend& addend, Bf16* out, const Rows& out_rows,
                Padding mode);
// dst [B, L, C] contiguous = the interior of src (geometry `src_rows`); row_sum [B, C] =
// Σ_h (when not null).
void CompactInterior(const float* src, const Rows& src_rows, float* dst, float* row_sum);
void CompactInterior(const float* src, const Rows& src_rows, Bf16* dst, float* row_sum);

// dst interior (geometry dst_rows) += src interior (geometry src_rows); same B, L, C.
void AddInterior(const float* src, const Rows& src_rows, float* dst, const Rows& dst_rows);

// out = y·scale + bias over n elements; the backward: grad_y = grad·scale, and the two sums
// Σ grad·y, Σ grad.
void ScaleBiasForward(const float* y, float scale, float bias, float* out, int64_t n);
void ScaleBiasBackward(const float* grad, const float* y, float scale, float* grad_y, int64_t n,
                       double* grad_scale, double* grad_bias);
void ScaleBiasBackward(const float* grad, const float* y, float scale, Bf16* grad_y, int64_t n,
                       double* grad_scale, double* grad_bias);

// GELU in its tanh form, 0.5·x·(1 + tanh(√(2/π)·(x + 0.044715·x³))), as torch::gelu(x, "tanh"),
// over n contiguous elements; the backward writes grad_x = grad · GELU'(x).
void GeluTanhForward(const float* x, float* out, int64_t n);
void GeluTanhBackward(const float* grad, const float* x, float* grad_x, int64_t n);

// Row softmax in place over a row-major [rows, cols] block (one thread: attention calls it per
// head); the backward turns dp = dL/dp, in place, into dL/ds = p ⊙ (dp − Σ_cols dp ⊙ p).
void SoftmaxRows(float* s, int64_t rows, int64_t cols);
void SoftmaxBackwardRows(const float* p, float* dp, int64_t rows, int64_t cols);

// GroupNorm over `groups` groups of consecutive channels, then Mish, then (when scale is not
// null) × a per-(sequence, channel) scale [B, C], then (when addend is not null) + a
// per-(sequence, channel) addend [B, C]: the U-Net's conv block with its time-embedding bias,
// or Chi's with its FiLM, on x [B, L, C] time-major, contiguous. mean and rstd are [B·groups]
// (biased variance, eps inside the square root, as torch::nn::GroupNorm).
void GroupNormMishForward(const float* x, int64_t batch, int64_t length, int64_t channels,
                          int64_t groups, const float* gain, const float* beta, float eps,
                          const float* scale, const float* addend, float* out, float* mean,
                          float* rstd);
// Its backward: grad_x [B, L, C], grad_gain and grad_beta [C], when grad_addend is not null
// Σ_l grad_out [B, C], and when scale is not null Σ_l grad_out·Mish [B, C] into grad_scale;
// all overwritten. The parameter sums are added in sequence order, whatever the thread count.
void GroupNormMishBackward(const float* grad_out, const float* x, int64_t batch, int64_t length,
                           int64_t channels, int64_t groups, const float* mean, const float* rstd,
                           const float* gain, const float* beta, const float* scale, float* grad_x,
                           float* grad_gain, float* grad_beta, float* grad_scale,
                           float* grad_addend);

}  // namespace stitchlab::planner::fast
