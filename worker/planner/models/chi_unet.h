#pragma once

#include <cstdint>
#include <vector>

#include "worker/planner/models/denoiser.h"
#include "worker/planner/torch.h"

namespace stitchlab::planner {

struct ChiUNetOptions {
  int64_t model_dim = 256;
  // Per-level width multipliers of model_dim, not cumulative, as UNetOptions::dim_mults
  // (CleanDiffuser's ChiUNet1d default dim_mult [1, 2, 2] is the cumulative notation of these).
  std::vector<int64_t> dim_mults = {1, 2, 4};
  int64_t kernel_size = 5;           // odd; of every residual block's convolutions.
  int64_t time_embedding_dim = 256;  // E (CleanDiffuser's emb_dim), even.
  int64_t fourier_features = 0;      // K > 0: the input also carries StateFourierFeatures(x, K).
  // Diffusion Policy's observation encoder: To > 0 stacked states [batch, To, state_dim] go
  // through Linear(To·state_dim, E) and are concatenated to the time embedding, which every
  // block's FiLM reads (CleanDiffuser's obs_as_global_cond). 0: no condition (plans are
  // conditioned by inpainting only).
  int64_t observation_states = 0;
  // The encoder also reads the plan's goal state, after the history: Linear((To + 1)·state_dim,
  // E) over [batch, To + 1, state_dim] (CleanDiffuser's global condition of observation and goal).
  bool goal_condition = false;
};

// Chi's conditional residual block on [batch, in, horizon] (CleanDiffuser's ChiResidualBlock
// with cond_predict_scale): conv(k) → GroupNorm → Mish, then FiLM scale · h + bias from
// Linear(Mish(emb)), then conv(k) → GroupNorm → Mish, plus a 1×1 convolution of x when in ≠ out.
class ChiResidualBlockImpl : public torch::nn::Module {
 public:
  ChiResidualBlockImpl(int64_t in, int64_t out, int64_t emb_dim, int64_t kernel);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& emb);

 private:
  int64_t out_;
  torch::nn::Sequential block1_{nullptr}, block2_{nullptr};
  torch::nn::Linear film_{nullptr};
  torch::nn::Conv1d residual_{nullptr};  // null when in == out.
};
TORCH_MODULE(ChiResidualBlock);

// Diffusion Policy's conditional 1D U-Net (CleanDiffuser's ChiUNet1d, Chi et al. 2023): widths
// model_dim·m per level; each level has two FiLM residual blocks, then a stride-2 convolution
// (k3) except the last; two middle blocks; the up path takes channel-concatenated skips of all
// but the first level with transposed-convolution (k4, stride 2) upsampling; a final conv (k)
// → GroupNorm → Mish → 1×1 conv to state_dim. Time embedding: positional(E) → Linear(E, 4E) →
// Mish → Linear(4E, E). Shapes: x [batch, horizon, state_dim], t [batch] (and the observation
// condition [batch, To (+ 1 with the goal), state_dim]) → [batch, horizon, state_dim]; horizon
// divisible by 2^(levels − 1). forward keeps no state; one thread at a time.
class ChiUNetImpl : public DenoiserImpl {
 public:
  ChiUNetImpl(const ChiUNetOptions& options, int64_t state_dim);
  // With an observation encoder, forward() leaves the condition's half of the embedding zero
  // (CleanDiffuser's missing condition); ConditionedForward() fills it.
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& t) override;
  torch::Tensor ConditionedForward(const torch::Tensor& x, const torch::Tensor& t,
                                   const torch::Tensor& observations) override;
  int64_t condition_states() const override { return options_.observation_states; }
  bool reads_goal() const override { return options_.goal_condition; }

 protected:
  // The network from the block embedding emb [batch, E or 2E] on: the levels and the final
  // block. The fast path (fast/fast_chi_unet.h) overrides it on the same modules.
  virtual torch::Tensor Run(const torch::Tensor& x, const torch::Tensor& emb);

  ChiUNetOptions options_;
  int64_t state_dim_;
  torch::nn::Linear time_first_{nullptr}, time_second_{nullptr};
  torch::nn::Linear observation_encoder_{nullptr};  // null without observation_states.
  std::vector<ChiResidualBlock> down_blocks_, mid_blocks_, up_blocks_;  // pairs per level.
  std::vector<torch::nn::Conv1d> downsamples_;
  std::vector<torch::nn::ConvTranspose1d> upsamples_;
  torch::nn::Sequential final_{nullptr};

 private:
  torch::Tensor TimeEmbedding(const torch::Tensor& t);
};
TORCH_MODULE(ChiUNet);

}  // namespace stitchlab::planner
