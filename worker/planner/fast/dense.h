#pragma once

#include <cstdint>

#include "worker/planner/torch.h"

namespace stitchlab::planner::fast {

// One row-major product C [m, n] = alpha · op(A) · op(B) + beta · C through oneDNN's sgemm,
// op transposing where the flag is set; lda, ldb, ldc as stored. Runs on the calling thread's
// OpenMP threads (one, when called inside a parallel region).
void Sgemm(bool transpose_a, bool transpose_b, int64_t m, int64_t n, int64_t k, float alpha,
           const float* a, int64_t lda, const float* b, int64_t ldb, float beta, float* c,
           int64_t ldc);

// torch::linear's x [..., in] · weightᵀ [out, in] + bias [out] → [..., out], float32, with every
// matrix product of the forward and the backward (dL/dx, dL/dweight) through Sgemm, which runs
// at about twice OpenBLAS's rate (LibTorch's float32 route) at the DiT's shapes on this CPU
// (docs/fast-path.md, "The DiT on the fast path"). Under BF16 compute (precision.h) the
// products read bfloat16 (x and the weight converted per call) and accumulate and write float32
// (oneDNN's matmul), where LibTorch's autocast returns bfloat16; the gradients are float32.
// One autograd node when grad mode is on; threads may call it side by side. `bias` must be
// defined (every linear layer of the DiT has one).
torch::Tensor Linear(const torch::Tensor& x, const torch::Tensor& weight,
                     const torch::Tensor& bias);

}  // namespace stitchlab::planner::fast
