#pragma once

#include <cstdint>
#include <vector>

#include "worker/planner/models/denoiser.h"
#include "worker/planner/torch.h"

namespace stitchlab::planner {

struct DiTOptions {
  int64_t d_model = 256;
  int64_t depth = 8;
  int64_t heads = 4;                    // must divide d_model; changes no parameter count.
  int64_t time_embedding_dim = 128;     // E of the sinusoidal embedding, even.
  bool integer_time_embedding = false;  // the reference's defect (docs/spec.md §4).
  int64_t fourier_features = 0;         // K > 0: each token also reads StateFourierFeatures(x, K).
};

// One adaLN-Zero transformer block on a batch-first stream x [batch, horizon, d] with a
// conditioning vector c [batch, d]: SiLU → Linear(d, 6d) gives shift, scale, gate for attention
// and for the MLP; x + gate·Attn(modulate(LN(x))), then x + gate·MLP(modulate(LN(x))), LN without
// affine (eps 1e-6), MLP d → 4d (GELU, tanh form) → d. The modulation is zero-initialised.
//
// This is the standard DiT residual. CleanDiffuser's DiT1d block instead overwrites the stream
// with the modulated input first (x = modulate(LN(x)); x = x + gate·Attn(x)), so its attention
// residual carries the normalised-and-modulated stream, not the raw one.
class DiTBlockImpl : public torch::nn::Module {
 public:
  DiTBlockImpl(int64_t d_model, int64_t heads);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& c);

 private:
  friend class FastDiTImpl;  // fast/fast_dit.h computes the same block from these parameters.

  // Self-attention of h [batch, horizon, d] with attention_'s parameters.
  torch::Tensor Attend(const torch::Tensor& h);

  int64_t d_model_;
  int64_t heads_;
  torch::nn::MultiheadAttention attention_{nullptr};
  torch::nn::Linear mlp_in_{nullptr}, mlp_out_{nullptr}, modulation_{nullptr};
};
TORCH_MODULE(DiTBlock);

// DiT-1D (CleanDiffuser DiT1d): one token per time step (Linear(state_dim, d), or with Fourier
// features Linear(state_dim·(1 + 2K), d) of the state and its features) plus a fixed
// sinusoidal position embedding over the horizon; time embedding sinusoidal(E) → Linear(E, d) →
// Mish → Linear(d, d) → Mish; `depth` DiT blocks; final layer: non-affine LN modulated by
// SiLU → Linear(d, 2d), then Linear(d, state_dim). Initialisation as CleanDiffuser: Xavier-
// uniform linear weights with zero biases, time-MLP weights N(0, 0.02²), modulation and output
// layers zero (so a fresh model outputs zeros).
// Shapes: x [batch, horizon, state_dim], t [batch] → [batch, horizon, state_dim]. The position
// embedding is precomputed for `horizon` and recomputed per call for other lengths.
// forward keeps no state; one thread at a time, as any torch module.
class DiTImpl : public DenoiserImpl {
 public:
  DiTImpl(const DiTOptions& options, int64_t state_dim, int64_t horizon);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& t) override;

 protected:  // read by FastDiTImpl (fast/fast_dit.h), which computes the same network.
  // The position embedding [horizon, d] of x's length (the buffer, or computed for another).
  torch::Tensor PositionFor(const torch::Tensor& x) const;

  DiTOptions options_;
  torch::nn::Linear x_proj_{nullptr}, time_first_{nullptr}, time_second_{nullptr};
  torch::nn::Linear final_modulation_{nullptr}, head_{nullptr};
  std::vector<DiTBlock> blocks_;
  torch::Tensor position_;  // buffer [horizon, d].
};
TORCH_MODULE(DiT);

}  // namespace stitchlab::planner
