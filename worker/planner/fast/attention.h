#pragma once

#include <cstdint>

#include "worker/planner/torch.h"

namespace stitchlab::planner::fast {

// Multi-head self-attention on the in-projection's output qkv [batch, L, 3·d] (queries, keys,
// values, each `heads` heads of d / heads features) → [batch, L, d]: softmax(q·kᵀ / √(d/heads))
// · v per head, the heads side by side as torch::nn::MultiheadAttention concatenates them
// before its out-projection. Each (sample, head) is three products (fast/dense.h's Sgemm)
// reading q, k, v and writing its output columns in place through strides, with its scores'
// softmax between them while they are in cache: no per-head copies, the score scale folded into
// the product. One autograd node (it keeps the softmax for the backward) when grad mode is on;
// the (sample, head) pairs spread over torch's threads. qkv is float32 (fast/dense.h's Linear
// returns float32 also under BF16 compute; attention's products are a few percent of a DiT's).
torch::Tensor SelfAttention(const torch::Tensor& qkv, int64_t heads);

}  // namespace stitchlab::planner::fast
